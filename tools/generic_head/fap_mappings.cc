// The FAPU and the FAP -> MPA mapping of the generic head (MPEG-4 FBA, ISO/IEC 14496-2).

#include "animation.h"

namespace headclone::head_builder {

void BuildFapu(GenericHead* h) {
  auto p = [&](const char* n) { return h->PointPosition(h->FindPoint(n)); };
  h->fapu0["ES0"] = p("pupil_l").x() - p("pupil_r").x();
  h->fapu0["IRISD0"] = p("upper_lid_center_l").y() - p("lower_lid_center_l").y();
  h->fapu0["ENS0"] = p("pupil_l").y() - p("subnasale").y();
  h->fapu0["MNS0"] = p("subnasale").y() - p("lip_inner_upper_mid").y();
  h->fapu0["MW0"] = p("lip_corner_l").x() - p("lip_corner_r").x();
}

void BuildFapMappings(GenericHead* h) {
  auto add = [&](int fap, const char* name, const char* mpa, const char* point, const char* axis,
                 const char* fapu, double weight) {
    h->fap_mappings.push_back({fap, name, mpa, point, axis, fapu, weight});
  };
  add(3, "open_jaw", "open_jaw", "chin_bottom", "-y", "MNS", 1);
  // Inner (2.x) and outer (8.x) lip FAPs share the lip MPAs.
  const double third = 1.0 / 3;
  add(4, "lower_t_midlip", "raise_upper_lip", "lip_inner_upper_mid", "-y", "MNS", third);
  add(8, "lower_t_lip_lm", "raise_upper_lip", "lip_inner_upper_side_l", "-y", "MNS", third);
  add(9, "lower_t_lip_rm", "raise_upper_lip", "lip_inner_upper_side_r", "-y", "MNS", third);
  add(51, "lower_t_midlip_o", "raise_upper_lip", "lip_upper_mid", "-y", "MNS", third);
  add(55, "lower_t_lip_lm_o", "raise_upper_lip", "lip_upper_side_l", "-y", "MNS", third);
  add(56, "lower_t_lip_rm_o", "raise_upper_lip", "lip_upper_side_r", "-y", "MNS", third);
  add(5, "raise_b_midlip", "lower_lower_lip", "lip_inner_lower_mid", "y", "MNS", third);
  add(10, "raise_b_lip_lm", "lower_lower_lip", "lip_inner_lower_side_l", "y", "MNS", third);
  add(11, "raise_b_lip_rm", "lower_lower_lip", "lip_inner_lower_side_r", "y", "MNS", third);
  add(52, "raise_b_midlip_o", "lower_lower_lip", "lip_lower_mid", "y", "MNS", third);
  add(57, "raise_b_lip_lm_o", "lower_lower_lip", "lip_lower_side_l", "y", "MNS", third);
  add(58, "raise_b_lip_rm_o", "lower_lower_lip", "lip_lower_side_r", "y", "MNS", third);
  add(6, "stretch_l_cornerlip", "stretch_cornerlip_l", "lip_inner_corner_l", "x", "MW", 0.5);
  add(7, "stretch_r_cornerlip", "stretch_cornerlip_r", "lip_inner_corner_r", "-x", "MW", 0.5);
  add(53, "stretch_l_cornerlip_o", "stretch_cornerlip_l", "lip_corner_l", "x", "MW", 0.5);
  add(54, "stretch_r_cornerlip_o", "stretch_cornerlip_r", "lip_corner_r", "-x", "MW", 0.5);
  add(12, "raise_l_cornerlip", "raise_cornerlip_l", "lip_inner_corner_l", "y", "MNS", 0.5);
  add(13, "raise_r_cornerlip", "raise_cornerlip_r", "lip_inner_corner_r", "y", "MNS", 0.5);
  add(59, "raise_l_cornerlip_o", "raise_cornerlip_l", "lip_corner_l", "y", "MNS", 0.5);
  add(60, "raise_r_cornerlip_o", "raise_cornerlip_r", "lip_corner_r", "y", "MNS", 0.5);
  add(16, "push_b_lip", "pucker_lips", "lip_inner_lower_mid", "z", "MNS", 0.5);
  add(17, "push_t_lip", "pucker_lips", "lip_inner_upper_mid", "z", "MNS", 0.5);
  add(19, "close_t_l_eyelid", "close_upper_lid_l", "upper_lid_center_l", "-y", "IRISD", 1);
  add(20, "close_t_r_eyelid", "close_upper_lid_r", "upper_lid_center_r", "-y", "IRISD", 1);
  add(21, "close_b_l_eyelid", "close_lower_lid_l", "lower_lid_center_l", "y", "IRISD", 1);
  add(22, "close_b_r_eyelid", "close_lower_lid_r", "lower_lid_center_r", "y", "IRISD", 1);
  // Both eyes move together: the left eyeball's FAPs drive them (the right one's are ignored).
  add(23, "yaw_l_eyeball", "look_left", "pupil_l", "angle", "AU", 1);
  add(23, "yaw_l_eyeball", "look_right", "pupil_l", "angle", "AU", -1);
  add(25, "pitch_l_eyeball", "look_down", "pupil_l", "angle", "AU", 1);
  add(25, "pitch_l_eyeball", "look_up", "pupil_l", "angle", "AU", -1);
  add(31, "raise_l_i_eyebrow", "raise_inner_brow_l", "brow_inner_l", "y", "ENS", 1);
  add(32, "raise_r_i_eyebrow", "raise_inner_brow_r", "brow_inner_r", "y", "ENS", 1);
  add(33, "raise_l_m_eyebrow", "raise_inner_brow_l", "brow_top_l", "y", "ENS", 0.5);
  add(33, "raise_l_m_eyebrow", "raise_outer_brow_l", "brow_top_l", "y", "ENS", 0.5);
  add(34, "raise_r_m_eyebrow", "raise_inner_brow_r", "brow_top_r", "y", "ENS", 0.5);
  add(34, "raise_r_m_eyebrow", "raise_outer_brow_r", "brow_top_r", "y", "ENS", 0.5);
  add(35, "raise_l_o_eyebrow", "raise_outer_brow_l", "brow_outer_l", "y", "ENS", 1);
  add(36, "raise_r_o_eyebrow", "raise_outer_brow_r", "brow_outer_r", "y", "ENS", 1);
  add(37, "squeeze_l_eyebrow", "squeeze_brows", "brow_inner_l", "-x", "ES", 0.5);
  add(38, "squeeze_r_eyebrow", "squeeze_brows", "brow_inner_r", "x", "ES", 0.5);
  add(39, "puff_l_cheek", "puff_cheek_l", "cheek_center_l", "x", "ES", 1);
  add(40, "puff_r_cheek", "puff_cheek_r", "cheek_center_r", "-x", "ES", 1);
  add(63, "raise_nose", "wrinkle_nose", "nose_wing_l", "y", "ENS", 1);
}

}  // namespace headclone::head_builder
