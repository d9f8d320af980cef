#include "animation/expressions.h"

namespace headclone {

const std::vector<NamedPose>& Expressions() {
  static const std::vector<NamedPose> kPoses = {
      {"neutral", {}},
      {"joy",
       {{"raise_cornerlip_l", 0.9},
        {"raise_cornerlip_r", 0.9},
        {"stretch_cornerlip_l", 0.5},
        {"stretch_cornerlip_r", 0.5},
        {"puff_cheek_l", 0.3},
        {"puff_cheek_r", 0.3},
        {"close_lower_lid_l", 0.3},
        {"close_lower_lid_r", 0.3},
        {"open_jaw", 0.1}}},
      {"sadness",
       {{"raise_inner_brow_l", 0.8},
        {"raise_inner_brow_r", 0.8},
        {"raise_outer_brow_l", -0.3},
        {"raise_outer_brow_r", -0.3},
        {"raise_cornerlip_l", -0.6},
        {"raise_cornerlip_r", -0.6},
        {"close_upper_lid_l", 0.35},
        {"close_upper_lid_r", 0.35},
        {"look_down", 0.3}}},
      {"anger",
       {{"squeeze_brows", 0.9},
        {"raise_inner_brow_l", -0.6},
        {"raise_inner_brow_r", -0.6},
        {"press_lips", 0.7},
        {"wrinkle_nose", 0.3},
        {"close_lower_lid_l", 0.3},
        {"close_lower_lid_r", 0.3},
        {"stretch_cornerlip_l", -0.2},
        {"stretch_cornerlip_r", -0.2}}},
      {"fear",
       {{"raise_inner_brow_l", 0.9},
        {"raise_inner_brow_r", 0.9},
        {"raise_outer_brow_l", 0.5},
        {"raise_outer_brow_r", 0.5},
        {"squeeze_brows", 0.4},
        {"stretch_cornerlip_l", 0.6},
        {"stretch_cornerlip_r", 0.6},
        {"open_jaw", 0.3},
        {"lower_lower_lip", 0.4}}},
      {"disgust",
       {{"wrinkle_nose", 0.9},
        {"raise_upper_lip", 0.7},
        {"raise_cornerlip_l", -0.3},
        {"raise_cornerlip_r", -0.3},
        {"squeeze_brows", 0.4},
        {"close_lower_lid_l", 0.4},
        {"close_lower_lid_r", 0.4}}},
      {"surprise",
       {{"raise_inner_brow_l", 1.0},
        {"raise_inner_brow_r", 1.0},
        {"raise_outer_brow_l", 1.0},
        {"raise_outer_brow_r", 1.0},
        {"open_jaw", 0.6},
        {"lower_lower_lip", 0.3}}},
  };
  return kPoses;
}

const std::vector<NamedPose>& Visemes() {
  static const std::vector<NamedPose> kPoses = {
      {"viseme_none", {}},
      {"viseme_pbm", {{"press_lips", 0.9}}},
      {"viseme_fv", {{"lower_lower_lip", -0.5}, {"raise_upper_lip", 0.3}, {"open_jaw", 0.05}}},
      {"viseme_th",
       {{"open_jaw", 0.2}, {"stretch_cornerlip_l", 0.2}, {"stretch_cornerlip_r", 0.2}}},
      {"viseme_td",
       {{"open_jaw", 0.15}, {"stretch_cornerlip_l", 0.2}, {"stretch_cornerlip_r", 0.2}}},
      {"viseme_kg", {{"open_jaw", 0.25}}},
      {"viseme_chjsh", {{"pucker_lips", 0.5}, {"open_jaw", 0.15}}},
      {"viseme_sz",
       {{"open_jaw", 0.08}, {"stretch_cornerlip_l", 0.35}, {"stretch_cornerlip_r", 0.35}}},
      {"viseme_nl", {{"open_jaw", 0.2}}},
      {"viseme_r", {{"pucker_lips", 0.4}, {"open_jaw", 0.15}}},
      {"viseme_aa", {{"open_jaw", 0.7}, {"lower_lower_lip", 0.3}}},
      {"viseme_e", {{"open_jaw", 0.4}, {"stretch_cornerlip_l", 0.4}, {"stretch_cornerlip_r", 0.4}}},
      {"viseme_i", {{"open_jaw", 0.2}, {"stretch_cornerlip_l", 0.6}, {"stretch_cornerlip_r", 0.6}}},
      {"viseme_o", {{"open_jaw", 0.5}, {"pucker_lips", 0.7}}},
      {"viseme_u", {{"pucker_lips", 0.9}, {"open_jaw", 0.2}}},
  };
  return kPoses;
}

bool PoseIntensities(const GenericHead& g, const std::string& name, Eigen::VectorXd* out) {
  for (const auto* table : {&Expressions(), &Visemes()}) {
    for (const NamedPose& p : *table) {
      if (p.name != name) continue;
      *out = Eigen::VectorXd::Zero(g.mpas.size());
      for (const auto& [mpa, w] : p.intensities) {
        for (size_t i = 0; i < g.mpas.size(); ++i)
          if (g.mpas[i].name == mpa) (*out)[i] += w;
      }
      return true;
    }
  }
  return false;
}

}  // namespace headclone
