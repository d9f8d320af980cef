#include "skin.h"

#include <algorithm>
#include <utility>

#include "anthropometry.h"
#include "surface.h"

namespace headclone::head_builder {
namespace {

// Row heights, top to bottom: the skull cap, then 2.5 mm across eyes and nose, 3 mm across lips
// and chin, wider down the neck.
std::vector<double> MakeRows() {
  std::vector<double> rows;
  for (double a : {12.0, 25.0, 38.0, 50.0, 61.0, 71.0, 79.0, 85.5})  // skull cap
    rows.push_back(kCapY + (kVertexY - kCapY) * std::cos(Deg(a)));
  rows.push_back(38.5);
  for (double y = 35.0; y >= -30.0 - 1e-9; y -= 2.5) rows.push_back(y);   // eyes and nose
  for (double y = -33.0; y >= -96.0 - 1e-9; y -= 3.0) rows.push_back(y);  // lips and chin
  for (double y : {-99.5, -103.0, -107.0, -112.0, -121.0, -135.0, -154.0, kNeckBottomY})
    rows.push_back(y);
  return rows;
}

// Polar angles (radians) in increasing order over (-pi, pi], symmetric about 0.
std::vector<double> MakeColumns() {
  std::vector<double> half;                                      // (0, 180) degrees
  for (double a = 3; a <= 30 + 1e-9; a += 3) half.push_back(a);  // face
  for (double a : {34.0, 38.0, 42.5, 47.5, 54.0, 62.0, 70.0}) half.push_back(a);  // cheeks
  for (double a = 75; a <= 123 + 1e-9; a += 4) half.push_back(a);                 // ears
  for (double a : {134.0, 148.0, 164.0}) half.push_back(a);  // back of the head
  std::vector<double> cols;
  for (auto it = half.rbegin(); it != half.rend(); ++it) cols.push_back(-Deg(*it));
  cols.push_back(0.0);
  for (double a : half) cols.push_back(Deg(a));
  cols.push_back(kPi);
  return cols;
}

// Height of the lid opening at s in [0, 1] across the eye (0 = inner corner).
double UpperLidLift(double s) {
  return 3.9 * std::pow(std::max(0.0, std::sin(kPi * s)), 0.85) * (1.0 + 0.12 * (0.5 - s));
}
double LowerLidDrop(double s) {
  return 3.2 * std::max(0.0, std::sin(kPi * s)) * (1.0 + 0.15 * (s - 0.5));
}

// The pole, then every grid vertex on the base surface.
void MakeGrid(Skin* s) {
  s->rows = MakeRows();
  s->cols = MakeColumns();
  s->R = static_cast<int>(s->rows.size());
  s->C = static_cast<int>(s->cols.size());
  s->eye_row = s->RowAt(kEyeY);
  s->mouth_row = s->RowAt(kStomionY);
  s->V.push_back(VertexPole());
  s->row_of.push_back(-1);
  s->col_of.push_back(-1);
  s->lower_copy.push_back(0);
  s->pole = 0;
  s->grid.assign(s->R * s->C, -1);
  for (int r = 0; r < s->R; ++r) {
    for (int c = 0; c < s->C; ++c) {
      s->grid[r * s->C + c] = static_cast<int>(s->V.size());
      s->V.push_back(SurfacePoint(s->rows[r], s->cols[c]));
      s->row_of.push_back(r);
      s->col_of.push_back(c);
      s->lower_copy.push_back(0);
    }
  }
}

// Slit corner columns: nearest the anthropometric corner positions. Then the corners slide along
// their rows onto those positions (the columns are a few millimetres apart), on both sides.
void PlaceSlitCorners(Skin* s) {
  auto col_nearest_x = [&](int r, double x) {
    int best = -1;
    for (int c = 0; c < s->C; ++c) {
      if (s->cols[c] < 0 || s->cols[c] > Deg(80)) continue;
      if (best < 0 ||
          std::abs(s->V[s->Vid(r, c)].x() - x) < std::abs(s->V[s->Vid(r, best)].x() - x))
        best = c;
    }
    return best;
  };
  s->eye_cols_l = {col_nearest_x(s->eye_row, kEyeInnerX), col_nearest_x(s->eye_row, kEyeOuterX)};
  const int mouth_l = col_nearest_x(s->mouth_row, kMouthCornerX);
  s->mouth_cols = {s->MirrorCol(mouth_l), mouth_l};

  auto place_corner = [&](int r, int c, double x_target) {
    double lo = 0, hi = Deg(80);
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (SurfacePoint(s->rows[r], mid).x() < x_target ? lo : hi) = mid;
    }
    const double theta = 0.5 * (lo + hi);
    s->V[s->Vid(r, c)] = SurfacePoint(s->rows[r], theta);
    s->V[s->Vid(r, s->MirrorCol(c))] = SurfacePoint(s->rows[r], -theta);
  };
  place_corner(s->eye_row, s->eye_cols_l[0], kEyeInnerX);
  place_corner(s->eye_row, s->eye_cols_l[1], kEyeOuterX);
  place_corner(s->mouth_row, s->mouth_cols[1], kMouthCornerX);
}

// The corner columns of both eyes' slits, left then right, each in increasing column order.
std::array<std::pair<int, int>, 2> EyeSlits(const Skin& s) {
  const int el0 = s.eye_cols_l[0], el1 = s.eye_cols_l[1];
  return {std::pair{el0, el1}, std::pair{s.MirrorCol(el1), s.MirrorCol(el0)}};
}

// Cut a slit along row r between corner columns a < b: interior vertices get a lower copy.
void CutSlit(int r, int a, int b, Skin* s) {
  for (int c = a + 1; c < b; ++c) {
    const int v = s->Vid(r, c);
    s->lower[r * s->C + c] = static_cast<int>(s->V.size());
    s->V.push_back(s->V[v]);
    s->row_of.push_back(r);
    s->col_of.push_back(c);
    s->lower_copy.push_back(1);
  }
}

// Open the eyes: lift the upper lid rows, drop the lower ones, with a falloff over neighbours.
void OpenEyes(Skin* s) {
  const double up_w[] = {1.0, 0.8, 0.55, 0.3, 0.1};
  const double down_w[] = {1.0, 0.7, 0.4, 0.15};
  for (auto [a, b] : EyeSlits(*s)) {
    // u runs from the eye's inner corner (0) to its outer corner (1) on both sides.
    const double xa = std::abs(s->V[s->Vid(s->eye_row, a)].x()),
                 xb = std::abs(s->V[s->Vid(s->eye_row, b)].x());
    const double inner = std::min(xa, xb), outer = std::max(xa, xb);
    for (int c = a + 1; c < b; ++c) {
      const double u = (std::abs(s->V[s->Vid(s->eye_row, c)].x()) - inner) / (outer - inner);
      const double lift = UpperLidLift(u), drop = LowerLidDrop(u);
      for (int k = 0; k < 5; ++k) s->V[s->Vid(s->eye_row - k, c)].y() += lift * up_w[k];
      s->V[s->VidBelow(s->eye_row, c)].y() -= drop;
      for (int k = 1; k < 4; ++k) s->V[s->Vid(s->eye_row + k, c)].y() -= drop * down_w[k];
    }
  }
}

// Part the lips by a hair so that the two sides of the closed mouth do not touch.
void PartLips(Skin* s) {
  const double xa = s->V[s->Vid(s->mouth_row, s->mouth_cols[0])].x();
  const double xb = s->V[s->Vid(s->mouth_row, s->mouth_cols[1])].x();
  for (int c = s->mouth_cols[0] + 1; c < s->mouth_cols[1]; ++c) {
    const double u = (s->V[s->Vid(s->mouth_row, c)].x() - xa) / (xb - xa);
    s->V[s->Vid(s->mouth_row, c)].y() += 0.25 * std::sin(kPi * u);
    s->V[s->VidBelow(s->mouth_row, c)].y() -= 0.25 * std::sin(kPi * u);
  }
}

// Lids hug the eyeballs: inside each orbit the skin lies on the lid sphere.
void LayLidsOnSphere(Skin* s) {
  for (auto& p : s->V) {
    const double dx = std::abs(p.x()) - kEyeCenterX, dy = p.y() - kEyeY;
    const double rr = std::hypot(dx, dy) / kLidRadius;
    if (rr >= 1.0 || p.z() < 0) continue;
    const double w = Smoothstep(1.0, 0.7, rr);
    const double zs = kLidCenterZ + std::sqrt(kLidRadius * kLidRadius - dx * dx - dy * dy);
    p.z() += w * (zs - p.z());
  }
}

// Snap the hairline: in every column the row nearest the hairline moves onto it, so the hair
// region's border is a smooth curve instead of a staircase.
void SnapHairline(Skin* s) {
  for (int c = 0; c < s->C; ++c) {
    const double hy = HairlineY(s->cols[c] * 180 / kPi);
    const int r = s->RowAt(hy);
    if (r == s->eye_row || r == s->mouth_row || r == 0 || r + 1 >= s->R) continue;
    const double gap = std::min(s->rows[r - 1] - s->rows[r], s->rows[r] - s->rows[r + 1]);
    if (std::abs(s->rows[r] - hy) > 0.45 * gap) continue;
    const Eigen::Vector3d moved = SurfacePoint(hy, s->cols[c]);
    s->V[s->Vid(r, c)] = moved;
  }
}

}  // namespace

Skin BuildSkin() {
  Skin s;
  MakeGrid(&s);
  PlaceSlitCorners(&s);
  for (auto [a, b] : EyeSlits(s)) CutSlit(s.eye_row, a, b, &s);
  CutSlit(s.mouth_row, s.mouth_cols[0], s.mouth_cols[1], &s);
  OpenEyes(&s);
  PartLips(&s);
  LayLidsOnSphere(&s);
  SnapHairline(&s);
  return s;
}

}  // namespace headclone::head_builder
