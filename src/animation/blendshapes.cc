#include "animation/blendshapes.h"

#include <algorithm>

#include "animation/expressions.h"

namespace headclone {

bool ParseBlendshapeSet(const std::string& name, BlendshapeSet* set) {
  if (name == "mpa") return *set = BlendshapeSet::kMpa, true;
  if (name == "arkit") return *set = BlendshapeSet::kArkit, true;
  return false;
}

// The mandible's reach at weight 1 on the generic head (mm): forward (protrusion) and to either
// side (lateral excursion), within adults' ranges (about 8-10 mm both).
constexpr double kJawForwardMm = 6, kJawSideMm = 8;

const std::vector<BlendshapeRecipe>& ArkitRecipes() {
  using S = BlendshapeSide;
  // The left eye looks in (toward the nose) when both eyes turn to the subject's right.
  static const std::vector<BlendshapeRecipe> kRecipes = {
      {"eyeBlinkLeft", {{"close_upper_lid_l", 1}}, S::kBoth},
      {"eyeLookDownLeft", {{"look_down", 1}}, S::kLeft},
      {"eyeLookInLeft", {{"look_right", 1}}, S::kLeft},
      {"eyeLookOutLeft", {{"look_left", 1}}, S::kLeft},
      {"eyeLookUpLeft", {{"look_up", 1}}, S::kLeft},
      {"eyeSquintLeft", {{"close_lower_lid_l", 1}}, S::kBoth},
      {"eyeBlinkRight", {{"close_upper_lid_r", 1}}, S::kBoth},
      {"eyeLookDownRight", {{"look_down", 1}}, S::kRight},
      {"eyeLookInRight", {{"look_left", 1}}, S::kRight},
      {"eyeLookOutRight", {{"look_right", 1}}, S::kRight},
      {"eyeLookUpRight", {{"look_up", 1}}, S::kRight},
      {"eyeSquintRight", {{"close_lower_lid_r", 1}}, S::kBoth},
      {"jawForward", {}, S::kBoth, Eigen::Vector3d(0, 0, kJawForwardMm)},
      {"jawLeft", {}, S::kBoth, Eigen::Vector3d(kJawSideMm, 0, 0)},
      {"jawRight", {}, S::kBoth, Eigen::Vector3d(-kJawSideMm, 0, 0)},
      {"jawOpen", {{"open_jaw", 1}}, S::kBoth},
      {"mouthClose", {{"raise_upper_lip", -1}, {"lower_lower_lip", -1}}, S::kBoth},
      {"mouthPucker", {{"pucker_lips", 1}}, S::kBoth},
      {"mouthSmileLeft", {{"raise_cornerlip_l", 1}}, S::kBoth},
      {"mouthSmileRight", {{"raise_cornerlip_r", 1}}, S::kBoth},
      {"mouthFrownLeft", {{"raise_cornerlip_l", -1}}, S::kBoth},
      {"mouthFrownRight", {{"raise_cornerlip_r", -1}}, S::kBoth},
      {"mouthStretchLeft", {{"stretch_cornerlip_l", 1}}, S::kBoth},
      {"mouthStretchRight", {{"stretch_cornerlip_r", 1}}, S::kBoth},
      {"mouthPressLeft", {{"press_lips", 1}}, S::kLeft},
      {"mouthPressRight", {{"press_lips", 1}}, S::kRight},
      {"mouthLowerDownLeft", {{"lower_lower_lip", 1}}, S::kLeft},
      {"mouthLowerDownRight", {{"lower_lower_lip", 1}}, S::kRight},
      {"mouthUpperUpLeft", {{"raise_upper_lip", 1}}, S::kLeft},
      {"mouthUpperUpRight", {{"raise_upper_lip", 1}}, S::kRight},
      {"browDownLeft", {{"raise_inner_brow_l", -1}, {"raise_outer_brow_l", -1}}, S::kBoth},
      {"browDownRight", {{"raise_inner_brow_r", -1}, {"raise_outer_brow_r", -1}}, S::kBoth},
      {"browInnerUp", {{"raise_inner_brow_l", 1}, {"raise_inner_brow_r", 1}}, S::kBoth},
      {"browOuterUpLeft", {{"raise_outer_brow_l", 1}}, S::kBoth},
      {"browOuterUpRight", {{"raise_outer_brow_r", 1}}, S::kBoth},
      {"cheekPuff", {{"puff_cheek_l", 1}, {"puff_cheek_r", 1}}, S::kBoth},
      {"noseSneerLeft", {{"wrinkle_nose", 1}}, S::kLeft},
      {"noseSneerRight", {{"wrinkle_nose", 1}}, S::kRight},
  };
  return kRecipes;
}

const std::vector<std::pair<std::string, std::string>>& ArkitMissing() {
  static const std::string kLid =
      "close_upper_lid only closes the lid (0..1); no action raises it past the neutral";
  static const std::string kMouthSide = "no action moves both lips together sideways";
  static const std::string kDimple = "no action pulls the lip corner backward";
  static const std::string kRoll = "no action turns a lip inward (the lip regions move as a whole)";
  static const std::string kShrug = "no action pushes a lip outward";
  static const std::string kCheek =
      "no action raises the cheek under the eye (close_lower_lid moves the lid only)";
  static const std::vector<std::pair<std::string, std::string>> kMissing = {
      {"eyeWideLeft", kLid},
      {"eyeWideRight", kLid},
      {"mouthFunnel", "pucker_lips rounds the closed lips; no action opens them into a funnel"},
      {"mouthLeft", kMouthSide},
      {"mouthRight", kMouthSide},
      {"mouthDimpleLeft", kDimple},
      {"mouthDimpleRight", kDimple},
      {"mouthRollLower", kRoll},
      {"mouthRollUpper", kRoll},
      {"mouthShrugLower", kShrug},
      {"mouthShrugUpper", kShrug},
      {"cheekSquintLeft", kCheek},
      {"cheekSquintRight", kCheek},
      {"tongueOut", "the generic head has no tongue"},
  };
  return kMissing;
}

const std::vector<std::pair<std::string, std::string>>& OculusVisemes() {
  static const std::vector<std::pair<std::string, std::string>> kVisemes = {
      {"viseme_sil", "viseme_none"}, {"viseme_PP", "viseme_pbm"}, {"viseme_FF", "viseme_fv"},
      {"viseme_TH", "viseme_th"},    {"viseme_DD", "viseme_td"},  {"viseme_kk", "viseme_kg"},
      {"viseme_CH", "viseme_chjsh"}, {"viseme_SS", "viseme_sz"},  {"viseme_nn", "viseme_nl"},
      {"viseme_RR", "viseme_r"},     {"viseme_aa", "viseme_aa"},  {"viseme_E", "viseme_e"},
      {"viseme_I", "viseme_i"},      {"viseme_O", "viseme_o"},    {"viseme_U", "viseme_u"},
  };
  return kVisemes;
}

Eigen::VectorXd LeftSideWeights(const GenericHead& g, const Eigen::MatrixXd& V) {
  const Eigen::Vector3d pl = V.row(g.points[g.FindPoint("pupil_l")].vertex).transpose();
  const Eigen::Vector3d pr = V.row(g.points[g.FindPoint("pupil_r")].vertex).transpose();
  const Eigen::Vector3d mid = 0.5 * (pl + pr), axis = (pl - pr).normalized();
  const double half = 0.2 * (pl - pr).norm();  // the falloff's half width
  Eigen::VectorXd left(V.rows());
  for (int v = 0; v < V.rows(); ++v) {
    const double s = (V.row(v).transpose() - mid).dot(axis);
    const double t = std::clamp((s + half) / (2 * half), 0.0, 1.0);
    left[v] = t * t * (3 - 2 * t);
  }
  return left;
}

namespace {

// The mandible translated by `shift` (mm at the generic head's size): each vertex of open_jaw's
// rotations by its weight, scaled by the head's ES over ES0 (a head's actions scale with its
// FAPU).
Eigen::MatrixXd JawShift(const GenericHead& g, const MpaRig& rig, const Eigen::Vector3d& shift) {
  Mesh head;
  head.V = rig.neutral();
  const double scale = MeasureFapu(g, head).at("ES") / g.fapu0.at("ES0");
  Eigen::MatrixXd dV = Eigen::MatrixXd::Zero(head.V.rows(), 3);
  for (const Mpa& m : g.mpas) {
    if (m.name != "open_jaw") continue;
    for (const MpaRotation& rot : m.rotations)
      for (size_t k = 0; k < rot.vertices.size(); ++k)
        dV.row(rot.vertices[k]) += rot.weights[k] * scale * shift.transpose();
  }
  return dV;
}

}  // namespace

MorphTarget BlendshapeTarget(const GenericHead& g, const MpaRig& rig, const BlendshapeRecipe& r,
                             const Eigen::VectorXd& left) {
  if (!r.jaw_shift_mm.isZero()) return {r.name, JawShift(g, rig, r.jaw_shift_mm)};
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.num_mpas());
  for (const auto& [mpa, x] : r.pose)
    if (const int i = rig.FindMpa(mpa); i >= 0) w[i] += x;
  Eigen::MatrixXd V;
  rig.Evaluate(w, &V);
  MorphTarget t{r.name, V - rig.neutral()};
  if (r.side == BlendshapeSide::kLeft) t.dV.array().colwise() *= left.array();
  if (r.side == BlendshapeSide::kRight) t.dV.array().colwise() *= 1 - left.array();
  return t;
}

std::vector<MorphTarget> BlendshapeTargets(const GenericHead& g, const MpaRig& rig,
                                           BlendshapeSet set) {
  std::vector<MorphTarget> out = rig.MorphTargets();
  if (set == BlendshapeSet::kMpa) return out;
  const Eigen::VectorXd left = LeftSideWeights(g, rig.neutral());
  for (const BlendshapeRecipe& r : ArkitRecipes()) out.push_back(BlendshapeTarget(g, rig, r, left));
  for (const auto& viseme : OculusVisemes()) {  // (Oculus name, the script's viseme)
    const std::string& oculus = viseme.first;
    const auto pose = std::find_if(Visemes().begin(), Visemes().end(),
                                   [&](const NamedPose& p) { return p.name == viseme.second; });
    // viseme_sil, the neutral face, is a target of zeros (written as an accessor of zeros).
    out.push_back(
        BlendshapeTarget(g, rig, {oculus, pose->intensities, BlendshapeSide::kBoth}, left));
  }
  return out;
}

}  // namespace headclone
