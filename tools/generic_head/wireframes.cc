#include "wireframes.h"

#include <algorithm>
#include <string>
#include <vector>

namespace headclone::head_builder {
namespace {

using Names = std::vector<std::string>;

Names Side(const Names& names, const char* side) {
  Names out;
  for (const auto& n : names) out.push_back(n + side);
  return out;
}
Names Cat(Names a, const Names& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}
Names Reversed(Names a) {
  std::reverse(a.begin(), a.end());
  return a;
}

// The outline, hair silhouette and hairline: right side, midline point, left side reversed.
void AddFrontOutlines(Wireframe* f) {
  const Names outline = {"face_temple",     "face_cheekbone",   "face_midcheek",
                         "face_nose_level", "face_mouth_level", "jaw_angle",
                         "jaw_middle",      "chin_corner",      "under_jaw"};
  f->contours.push_back(
      {"face_outline", false,
       Cat(Cat(Side(outline, "_r"), {"chin_bottom"}), Reversed(Side(outline, "_l")))});
  Names hair;
  for (int i = 6; i >= 1; --i) hair.push_back("hair_silhouette_" + std::to_string(i) + "_r");
  hair.push_back("head_top");
  for (int i = 1; i <= 6; ++i) hair.push_back("hair_silhouette_" + std::to_string(i) + "_l");
  f->contours.push_back({"hair_silhouette", false, hair});
  const Names hl = {"sideburn_top", "hairline_temple", "hairline_corner", "hairline_middle",
                    "hairline_inner"};
  f->contours.push_back(
      {"hairline", false, Cat(Cat(Side(hl, "_r"), {"hairline_mid"}), Reversed(Side(hl, "_l")))});
}

// Brows, eyes, the ears' front view, neck and point groups, left then right.
void AddFrontSideContours(Wireframe* f) {
  for (const char* sd : {"_l", "_r"}) {
    f->contours.push_back({std::string("brow") + sd, true,
                           Side({"brow_inner", "brow_inner_top", "brow_top", "brow_outer_top",
                                 "brow_outer", "brow_lower_middle", "brow_lower_inner"},
                                sd)});
    f->contours.push_back(
        {std::string("eye") + sd, true,
         Side({"eye_inner_corner", "upper_lid_inner", "upper_lid_center", "upper_lid_outer",
               "eye_outer_corner", "lower_lid_outer", "lower_lid_center", "lower_lid_inner"},
              sd)});
    f->contours.push_back({std::string("ear_front") + sd, false,
                           Side({"ear_top", "ear_outermost", "ear_lobe_bottom"}, sd)});
    f->contours.push_back({std::string("neck") + sd, false, Side({"neck_top", "neck_bottom"}, sd)});
    f->contours.push_back(
        {std::string("eye_points") + sd, false, Side({"pupil", "upper_crease"}, sd)});
    f->contours.push_back(
        {std::string("cheek_points") + sd, false, Side({"cheek_center", "cheekbone"}, sd)});
  }
}

// Lips, nose and the midline points.
void AddFrontMidContours(Wireframe* f) {
  f->contours.push_back({"lips_outer",
                         true,
                         {"lip_corner_r", "lip_upper_side_r", "cupid_bow_r", "lip_upper_mid",
                          "cupid_bow_l", "lip_upper_side_l", "lip_corner_l", "lip_lower_side_l",
                          "lip_lower_mid", "lip_lower_side_r"}});
  f->contours.push_back({"lips_inner",
                         true,
                         {"lip_inner_corner_r", "lip_inner_upper_side_r", "lip_inner_upper_mid",
                          "lip_inner_upper_side_l", "lip_inner_corner_l", "lip_inner_lower_side_l",
                          "lip_inner_lower_mid", "lip_inner_lower_side_r"}});
  f->contours.push_back(
      {"nose",
       false,
       {"nose_bridge_upper_r", "nose_bridge_lower_r", "nose_wing_r", "alar_base_r",
        "nostril_bottom_r", "subnasale", "nostril_bottom_l", "alar_base_l", "nose_wing_l",
        "nose_bridge_lower_l", "nose_bridge_upper_l"}});
  f->contours.push_back({"midline_points", false, {"nasion", "nose_tip", "chin_boss"}});
}

void BuildSide(Wireframe* sd) {
  sd->view = "side";
  sd->contours.push_back(
      {"profile",
       false,
       {"head_top", "crown_front", "hairline_mid", "forehead_mid", "glabella", "nasion",
        "nose_bridge_middle", "nose_tip", "columella", "subnasale", "lip_upper_mid",
        "lip_inner_upper_mid", "lip_lower_mid", "labiomental_fold", "chin_boss", "chin_bottom",
        "submental", "chin_neck", "throat_base"}});
  sd->contours.push_back({"back_of_head",
                          false,
                          {"head_top", "crown_back", "back_upper", "back_middle", "back_of_skull",
                           "occiput_lower", "above_nape", "nape_top", "nape_bottom"}});
  // The side photo shows the subject's left: its contours use the "_l" points.
  sd->contours.push_back(
      {"ear", true,
       Side({"ear_top", "helix_upper_back", "ear_back", "helix_lower_back", "ear_lobe_bottom",
             "ear_attach_lower", "tragus", "ear_attach_upper"},
            "_l")});
  sd->contours.push_back({"ear_points", false, Side({"ear_canal", "ear_outermost"}, "_l")});
  sd->contours.push_back({"side_hairline", false,
                          Side({"side_hair_temple", "sideburn_bottom", "hair_above_ear",
                                "hair_behind_ear_upper", "hair_behind_ear_lower"},
                               "_l")});
  sd->contours.push_back({"face_points",
                          false,
                          {"brow_top_l", "brow_outer_l", "upper_lid_center_l", "eye_outer_corner_l",
                           "nose_wing_l", "lip_corner_l"}});
}

}  // namespace

void BuildWireframes(GenericHead* head) {
  head->front.view = "front";
  AddFrontOutlines(&head->front);
  AddFrontSideContours(&head->front);
  AddFrontMidContours(&head->front);
  BuildSide(&head->side);
}

}  // namespace headclone::head_builder
