#include "feature_points.h"

#include <cmath>
#include <string>

#include "anthropometry.h"
#include "head_math.h"
#include "lookup.h"
#include "relief.h"
#include "surface.h"

namespace headclone::head_builder {
namespace {

constexpr FeatureView F = FeatureView::kFront, S = FeatureView::kSide, B = FeatureView::kBoth;

// The list being built, with the vertex queries its points are bound with.
class PointList : public HeadLookup {
 public:
  explicit PointList(const Assembly& a) : HeadLookup(a) {}

  void Add(const std::string& name, const std::string& group, FeatureView view,
           const std::string& front, const std::string& side, const std::string& fdp, int vertex,
           const std::string& part = "skin") {
    FeaturePoint p;
    p.name = name;
    p.group = group;
    p.view = view;
    p.front_coords = front;
    p.side_coords = side;
    p.fdp = fdp;
    p.vertex = vertex;
    p.part = part;
    points.push_back(p);
  }
  // A left point (subject's left, +x) and its mirror on the right.
  void AddPair(const std::string& base, const std::string& group, FeatureView view,
               const std::string& front, const std::string& side, const std::string& fdp_l,
               const std::string& fdp_r, int vertex_l, const std::string& part_l = "skin",
               int vertex_r = -1, const std::string& part_r = "skin") {
    Add(base + "_l", group, view, front, side, fdp_l, vertex_l, part_l);
    points.back().mirror = base + "_r";
    Add(base + "_r", group, view, front, side, fdp_r,
        vertex_r >= 0 ? vertex_r : assembly().mirror[vertex_l], part_r);
    points.back().mirror = base + "_l";
  }
  // The vertex where column c meets the hairline.
  int HairlineVertex(int c) const {
    const Skin& s = skin();
    return s.Vid(s.RowAt(HairlineY(s.cols[c] * 180 / kPi)), c);
  }

  std::vector<FeaturePoint> points;
};

// Head outline and hair silhouette, hairline and face outline in the front view.
void AddOutlines(PointList* l) {
  const Skin& s = l->skin();
  l->Add("head_top", "outline", B, "xy", "z", "11.4", s.pole);
  const double hs[] = {122, 110, 96, 80, 64, 48};
  for (int i = 0; i < 6; ++i)
    l->AddPair("hair_silhouette_" + std::to_string(i + 1), "hair_silhouette", F, "xy", "", "", "",
               l->SilhouetteFront(hs[i], 120));
  l->Add("hairline_mid", "hairline", B, "xy", "z", "11.1", l->Midline(HairlineY(0)));
  const double hl_t[] = {10, 22, 34, 55, 70};
  const char* hl_n[] = {"hairline_inner", "hairline_middle", "hairline_corner", "hairline_temple",
                        "sideburn_top"};
  for (int i = 0; i < 5; ++i)
    l->AddPair(hl_n[i], "hairline", F, "xy", "", i == 2 ? "11.3" : "", i == 2 ? "11.2" : "",
               l->HairlineVertex(s.ColAt(Deg(hl_t[i]))));
  // Face outline (front silhouette in front of the ears).
  l->Add("chin_bottom", "outline", B, "xy", "z", "2.1", l->Midline(-100.0));
  const double fo_y[] = {40, 5, -12, -26, -51, -72, -84, -93, -98};
  const char* fo_n[] = {"face_temple",     "face_cheekbone",   "face_midcheek",
                        "face_nose_level", "face_mouth_level", "jaw_angle",
                        "jaw_middle",      "chin_corner",      "under_jaw"};
  for (int i = 0; i < 9; ++i) {
    const std::string fl = i == 5   ? "2.13"
                           : i == 7 ? "2.11"
                                    : "",
                      fr = i == 5   ? "2.14"
                           : i == 7 ? "2.12"
                                    : "";
    // Below the mouth the jaw's outline is what the front photo shows: search a narrower arc.
    const int v = fo_y[i] > -60 ? l->SilhouetteFront(fo_y[i], 72)
                                : l->NearestFront(i == 5   ? 52
                                                  : i == 6 ? 42
                                                  : i == 7 ? 28
                                                           : 16,
                                                  fo_y[i], 0, 90);
    l->AddPair(fo_n[i], "outline", F, "xy", "", fl, fr, v);
  }
}

void AddBrows(PointList* l) {
  struct Brow {
    const char* n;
    double x, y;
    const char* fl;
    const char* fr;
    FeatureView v;
  };
  const Brow brows[] = {
      {"brow_inner", 15, 30, "4.1", "4.2", F},   {"brow_inner_top", 22, 34.5, "", "", F},
      {"brow_top", 31, 37, "4.3", "4.4", B},     {"brow_outer_top", 41, 35.5, "", "", F},
      {"brow_outer", 50, 30, "4.5", "4.6", B},   {"brow_lower_inner", 20, 27.5, "", "", F},
      {"brow_lower_middle", 32, 29.5, "", "", F}};
  for (const auto& b : brows)
    l->AddPair(b.n, "brows", b.v, "xy", b.v == B ? "z" : "", b.fl, b.fr, l->NearestFront(b.x, b.y));
}

// Eyes: corners are the slit ends, lids the slit's two sides.
void AddEyes(PointList* l) {
  const Skin& s = l->skin();
  const Assembly& a = l->assembly();
  const int er = s.eye_row;
  l->AddPair("eye_outer_corner", "eyes", B, "xy", "z", "3.7", "3.12", s.Vid(er, s.eye_cols_l[1]));
  l->AddPair("eye_inner_corner", "eyes", F, "xy", "", "3.11", "3.8", s.Vid(er, s.eye_cols_l[0]));
  l->AddPair("upper_lid_center", "eyes", B, "xy", "z", "3.1", "3.2", s.Vid(er, l->EyeCol(0.5)));
  l->AddPair("upper_lid_inner", "eyes", F, "xy", "", "", "", s.Vid(er, l->EyeCol(1.0 / 3)));
  l->AddPair("upper_lid_outer", "eyes", F, "xy", "", "", "", s.Vid(er, l->EyeCol(2.0 / 3)));
  l->AddPair("lower_lid_center", "eyes", F, "xy", "", "3.3", "3.4", s.VidBelow(er, l->EyeCol(0.5)));
  l->AddPair("lower_lid_inner", "eyes", F, "xy", "", "", "", s.VidBelow(er, l->EyeCol(1.0 / 3)));
  l->AddPair("lower_lid_outer", "eyes", F, "xy", "", "3.9", "3.10",
             s.VidBelow(er, l->EyeCol(2.0 / 3)));
  l->AddPair("pupil", "eyes", F, "xy", "", "3.5", "3.6", a.eye_front[0], "eye_l", a.eye_front[1],
             "eye_r");
  l->AddPair("upper_crease", "eyes", F, "xy", "", "3.13", "3.14",
             l->NearestFront(kEyeCenterX, 20.5));
}

void AddNose(PointList* l) {
  const Skin& s = l->skin();
  l->Add("nasion", "nose", B, "xy", "z", "", l->Midline(24));
  int tip = l->Midline(-20);
  for (int r = s.RowAt(-10); r <= s.RowAt(-27); ++r)
    if (l->P(s.Vid(r, l->Col0())).z() > l->P(tip).z()) tip = s.Vid(r, l->Col0());
  l->Add("nose_tip", "nose", B, "xy", "z", "9.3", tip);
  l->Add("subnasale", "nose", B, "xy", "z", "9.15", l->Midline(-30));
  l->Add("nose_bridge_middle", "nose", S, "", "yz", "9.12", l->Midline(2));
  l->Add("columella", "nose", S, "", "yz", "", l->Midline(-27.5));
  l->AddPair("nose_wing", "nose", B, "xy", "z", "9.1", "9.2", l->NearestFront(17.5, -24.5));
  l->AddPair("nostril_bottom", "nose", F, "xy", "", "", "", l->NearestFront(7, -29.5));
  l->AddPair("alar_base", "nose", F, "xy", "", "9.5", "9.4", l->NearestFront(15, -29));
  l->AddPair("nose_bridge_lower", "nose", F, "xy", "", "9.13", "9.14", l->NearestFront(9.5, -10));
  l->AddPair("nose_bridge_upper", "nose", F, "xy", "", "9.7", "9.6", l->NearestFront(8.5, 12));
}

// Mouth, outer contour, then the inner contour (the mouth line).
void AddMouth(PointList* l) {
  const Skin& s = l->skin();
  const int mr = s.mouth_row;
  l->Add("lip_upper_mid", "mouth", B, "xy", "z", "8.1", l->Midline(-39));
  l->Add("lip_lower_mid", "mouth", B, "xy", "z", "8.2", l->Midline(-63));
  l->AddPair("lip_corner", "mouth", B, "xy", "z", "8.3", "8.4", s.Vid(mr, s.mouth_cols[1]));
  l->AddPair("cupid_bow", "mouth", F, "xy", "", "8.10", "8.9", l->NearestFront(6, -39.5));
  l->AddPair("lip_upper_side", "mouth", F, "xy", "", "8.5", "8.6", l->NearestFront(15, -42.5));
  l->AddPair("lip_lower_side", "mouth", F, "xy", "", "8.7", "8.8", l->NearestFront(14, -60));
  l->Add("lip_inner_upper_mid", "mouth", B, "xy", "z", "2.2", s.Vid(mr, l->Col0()));
  l->Add("lip_inner_lower_mid", "mouth", F, "xy", "", "2.3", s.VidBelow(mr, l->Col0()));
  // With the lips closed the inner contour's corner sits just inside the commissure.
  l->AddPair("lip_inner_corner", "mouth", F, "xy", "", "2.4", "2.5",
             s.Vid(mr, s.mouth_cols[1] - 1));
  l->AddPair("lip_inner_upper_side", "mouth", F, "xy", "", "2.6", "2.7",
             s.Vid(mr, l->MouthColX(13)));
  l->AddPair("lip_inner_lower_side", "mouth", F, "xy", "", "2.8", "2.9",
             s.VidBelow(mr, l->MouthColX(13)));
}

void AddChinAndCheeks(PointList* l) {
  l->Add("chin_boss", "chin", B, "xy", "z", "2.10", l->Midline(-85));
  l->Add("labiomental_fold", "chin", S, "", "yz", "", l->Midline(-72));
  l->AddPair("cheek_center", "cheeks", F, "xy", "", "5.1", "5.2", l->NearestFront(40, -30));
  l->AddPair("cheekbone", "cheeks", F, "xy", "", "5.3", "5.4", l->NearestFront(48, 0));
}

// Ears (the side photo shows the subject's left one; y comes from the side view).
void AddEars(PointList* l) {
  l->AddPair("ear_top", "ears", B, "x", "yz", "10.1", "10.2", l->EarVertex(95, 0.9));
  int outer = l->EarVertex(180, 0.8);
  for (int v = 0; v < l->assembly().skin_vertices; ++v) {
    const double t = l->Theta(v) * 180 / kPi;
    if (t > 70 && t < 130 && std::abs(l->P(v).y() - kEar.yc) < 25 && l->P(v).x() > l->P(outer).x())
      outer = v;
  }
  l->AddPair("ear_outermost", "ears", B, "x", "yz", "", "", outer);
  l->AddPair("ear_lobe_bottom", "ears", B, "x", "yz", "10.5", "10.6", l->EarVertex(265, 0.92));
  l->AddPair("ear_attach_upper", "ears", B, "x", "yz", "10.9", "10.10", l->EarVertex(55, 0.95));
  l->AddPair("ear_attach_lower", "ears", B, "x", "yz", "10.7", "10.8", l->EarVertex(-55, 0.95));
  l->AddPair("ear_back", "ears", S, "", "yz", "10.3", "10.4", l->EarVertex(180, 0.9));
  l->AddPair("tragus", "ears", S, "", "yz", "", "", l->EarVertex(0, 0.8));
  l->AddPair("helix_upper_back", "ears", S, "", "yz", "", "", l->EarVertex(140, 0.9));
  l->AddPair("helix_lower_back", "ears", S, "", "yz", "", "", l->EarVertex(220, 0.9));
  l->AddPair("ear_canal", "ears", S, "", "yz", "", "", l->EarVertex(-20, 0.15));
}

// The side silhouette (front profile, neck, back of the head) and the hairline seen from the side.
void AddSideOutlines(PointList* l) {
  // Profile (side silhouette, front).
  l->Add("forehead_mid", "profile", S, "", "yz", "", l->Midline(62));
  l->Add("glabella", "profile", S, "", "yz", "", l->Midline(38));
  l->Add("submental", "profile", S, "", "yz", "", l->Midline(-104));
  l->Add("chin_neck", "profile", S, "", "yz", "", l->Midline(-112));
  // Neck.
  l->AddPair("neck_top", "neck", F, "xy", "", "", "", l->SilhouetteFront(-120, 90));
  l->AddPair("neck_bottom", "neck", F, "xy", "", "", "", l->SilhouetteFront(kNeckBottomY, 90));
  l->Add("throat_base", "neck", S, "", "yz", "", l->Midline(kNeckBottomY));
  l->Add("nape_top", "neck", S, "", "yz", "", l->BackLine(-45));
  l->Add("nape_bottom", "neck", S, "", "yz", "", l->BackLine(kNeckBottomY));
  // Back of the head (side silhouette, back).
  l->Add("crown_front", "back", S, "", "yz", "", l->Midline(124));
  l->Add("crown_back", "back", S, "", "yz", "", l->BackLine(124));
  l->Add("back_upper", "back", S, "", "yz", "", l->BackLine(100));
  l->Add("back_middle", "back", S, "", "yz", "", l->BackLine(70));
  l->Add("back_of_skull", "back", S, "", "yz", "11.6", l->BackLine(40));
  l->Add("occiput_lower", "back", S, "", "yz", "", l->BackLine(0));
  l->Add("above_nape", "back", S, "", "yz", "", l->BackLine(-25));
  // Side hair (the hairline seen from the side).
  const double sh_t[] = {64, 78, 97, 112, 124};
  const char* sh_n[] = {"side_hair_temple", "sideburn_bottom", "hair_above_ear",
                        "hair_behind_ear_upper", "hair_behind_ear_lower"};
  for (int i = 0; i < 5; ++i)
    l->AddPair(sh_n[i], "side_hair", S, "", "yz", "", "",
               l->HairlineVertex(l->skin().ColAt(Deg(sh_t[i]))));
}

}  // namespace

std::vector<FeaturePoint> BuildFeaturePoints(const Assembly& a) {
  PointList l(a);
  AddOutlines(&l);
  AddBrows(&l);
  AddEyes(&l);
  AddNose(&l);
  AddMouth(&l);
  AddChinAndCheeks(&l);
  AddEars(&l);
  AddSideOutlines(&l);
  return l.points;
}

}  // namespace headclone::head_builder
