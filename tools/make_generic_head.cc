// make_generic_head: writes headclone's generic animatable head into generic_models/.
//
// The head is built from numbers, not from any scan: horizontal cross-sections (a polar
// superellipse per height, lofted from midline profile curves, as the sketch-based seeds build
// surfaces from profiles and sections) carry the skull, face, jaw and neck; local relief adds the
// brow ridge, eye sockets, nose, lips, cheeks, chin and ears; the eye openings and the mouth line
// are slits cut along grid rows. Landmark heights, depths and widths are adult means from
// anthropometry (docs/generic_head.md cites them). Everything is deterministic: running the tool
// twice writes the same bytes.
//
// Usage: make_generic_head OUTPUT_FOLDER

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/generic_head.h"
#include "core/mesh_io.h"

namespace headclone {
namespace {

constexpr double kPi = 3.14159265358979323846;
double Deg(double d) { return d * kPi / 180.0; }
double Smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}
double Bump(double u) {  // compact C1 bump on [-1, 1]
  const double a = 1 - u * u;
  return a > 0 ? a * a : 0.0;
}
double Gauss2(double x, double y, double cx, double cy, double sx, double sy) {
  const double dx = (x - cx) / sx, dy = (y - cy) / sy;
  return std::exp(-0.5 * (dx * dx + dy * dy));
}

// Monotone piecewise-cubic (PCHIP) interpolation through (y, v) keys; clamped outside.
class Profile {
 public:
  Profile(std::vector<double> y, std::vector<double> v) : y_(std::move(y)), v_(std::move(v)) {
    const size_t n = y_.size();
    std::vector<double> h(n - 1), d(n - 1);
    for (size_t i = 0; i + 1 < n; ++i) {
      h[i] = y_[i + 1] - y_[i];
      d[i] = (v_[i + 1] - v_[i]) / h[i];
    }
    m_.assign(n, 0.0);
    m_[0] = d[0];
    m_[n - 1] = d[n - 2];
    for (size_t i = 1; i + 1 < n; ++i) {
      if (d[i - 1] * d[i] <= 0) continue;
      const double w1 = 2 * h[i] + h[i - 1], w2 = h[i] + 2 * h[i - 1];
      m_[i] = (w1 + w2) / (w1 / d[i - 1] + w2 / d[i]);
    }
  }
  double operator()(double y) const {
    if (y <= y_.front()) return v_.front();
    if (y >= y_.back()) return v_.back();
    const size_t i = std::upper_bound(y_.begin(), y_.end(), y) - y_.begin() - 1;
    const double h = y_[i + 1] - y_[i], t = (y - y_[i]) / h;
    const double t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * v_[i] + (t3 - 2 * t2 + t) * h * m_[i] +
           (-2 * t3 + 3 * t2) * v_[i + 1] + (t3 - t2) * h * m_[i + 1];
  }

 private:
  std::vector<double> y_, v_, m_;
};

// ---------------------------------------------------------------------------------------------
// Anthropometry (mm; origin between the ears at tragion height, y up, +z out of the face, +x the
// subject's left). Midline heights after Farkas (1994) adult means; see docs/generic_head.md.
constexpr double kVertexY = 134;   // top of the head (vertex)
constexpr double kCapY = 42;       // where the skull cap starts
constexpr double kEyeY = 10;       // eye fissure line (endocanthion/exocanthion height)
constexpr double kStomionY = -51;  // mouth line
constexpr double kNeckBottomY = -175;
constexpr double kEyeCenterX = 31.5;  // pupil: interpupillary distance 63
constexpr double kEyeInnerX = 18.0;   // endocanthion: intercanthal width 36
constexpr double kEyeOuterX = 45.0;   // exocanthion: biocular width 90
constexpr double kEyeballRadius = 12.5;
constexpr double kCorneaZ = 81.0;
constexpr double kEyeballZ = kCorneaZ - kEyeballRadius;
constexpr double kLidRadius = 17.0;  // lid surface sphere: flatter than the eyeball
constexpr double kLidCenterZ = kCorneaZ + 1.3 - kLidRadius;
constexpr double kMouthCornerX = 26.5;  // cheilion: mouth width 53

// Midline profiles of the base surface (without nose, lips and chin relief).
const Profile kFrontZ({-175, -130, -112, -105, -100, -95, -85, -72, -62, -51, -40, -29, -20, -5, 10,
                       24, 38, 48, 60},
                      {44, 39, 40, 48, 64, 80, 90, 88, 93, 94.5, 97, 99.5, 97, 93, 89, 91, 97, 95,
                       88});
const Profile kBackZ({-175, -100, -70, -45, -20, 10, 40, 60},
                     {-62, -52, -54, -62, -78, -90, -95, -90});
const Profile kCenterZ({-175, -120, -80, -40, 0, 40, 60}, {-8, -5, 0, 5, 0, -5, 0});
const Profile kHalfWidth({-175, -150, -115, -100, -88, -70, -45, -20, 5, 20, 45, 60},
                         {66, 56, 52, 49, 48, 52, 60, 66, 70, 74, 76, 72});
const Profile kExponent({-175, -120, -90, -60, -20, 10, 40, 60},
                        {2.1, 2.1, 1.95, 1.95, 2.1, 2.25, 2.15, 2.1});

// Polar superellipse section at height y: the surface point at polar angle theta (0 = front,
// +90 degrees = the subject's left) in the horizontal plane, as (x, z).
Eigen::Vector2d Section(double y, double theta) {
  double s = 1.0;
  double yy = y;
  if (y > kCapY) {  // ellipsoidal skull cap
    const double u = (y - kCapY) / (kVertexY - kCapY);
    s = std::sqrt(std::max(0.0, 1 - u * u));
    yy = kCapY;
  }
  const double c = kCenterZ(yy);
  const double w = kHalfWidth(yy) * s;
  const double d = (std::cos(theta) >= 0 ? kFrontZ(yy) - c : c - kBackZ(yy)) * s;
  const double n = kExponent(yy);
  const double st = std::abs(std::sin(theta)), ct = std::abs(std::cos(theta));
  const double r =
      1.0 /
      std::pow(std::pow(st / std::max(w, 1e-9), n) + std::pow(ct / std::max(d, 1e-9), n), 1.0 / n);
  return {r * std::sin(theta), c + r * std::cos(theta)};
}

// Outward unit normal of the section curve in the horizontal plane, as (nx, nz).
Eigen::Vector2d SectionNormal(double y, double theta) {
  const double e = 1e-4;
  const Eigen::Vector2d t = Section(y, theta + e) - Section(y, theta - e);
  Eigen::Vector2d n(t.y(), -t.x());
  if (n.norm() < 1e-12) return {std::sin(theta), std::cos(theta)};
  n.normalize();
  if (n.dot(Eigen::Vector2d(std::sin(theta), std::cos(theta))) < 0) n = -n;
  return n;
}

// Nose profile: protrusion over the base surface at the midline, and half-width.
const Profile kNoseProtrusion({-31, -29.5, -27.5, -26, -23, -20, -17, -10, 2, 14, 24, 26},
                              {0, 0, 9, 16, 22, 23.5, 21.5, 16, 9.5, 4, 0.5, 0});
const Profile kNoseHalfWidth({-31, -29.5, -26, -22, -18, -12, 0, 14, 26},
                             {14, 16, 17, 15, 12.5, 10.5, 9, 8, 7});

double DistanceToSegment(double x, double y, double ax, double ay, double bx, double by) {
  const double vx = bx - ax, vy = by - ay;
  const double t = std::clamp(((x - ax) * vx + (y - ay) * vy) / (vx * vx + vy * vy), 0.0, 1.0);
  return std::hypot(x - ax - t * vx, y - ay - t * vy);
}

// Relief of the face in front view coordinates (x, y): displacement (mm) along the surface normal.
double FaceRelief(double x, double y) {
  const double ax = std::abs(x);
  double d = 0;
  // Nose: ridge, tip, alae and nostril hollows.
  const double hw = kNoseHalfWidth(y);
  double nose = kNoseProtrusion(y) * Bump(x / hw);
  nose += 5.0 * Gauss2(ax, y, 14.0, -25.0, 3.5, 3.0);  // alae
  nose -= 7.0 * Gauss2(ax, y, 6.5, -28.6, 2.6, 1.2);   // nostrils (from below)
  d += std::max(nose, 0.0);
  // Brow ridge, stronger above the eyes.
  const double brow_y = 32.0 + 3.0 * std::exp(-std::pow((ax - 30) / 14.0, 2)) - 0.002 * ax * ax;
  d += 2.8 * Bump((y - brow_y) / 9.0) * (0.5 + 0.5 * std::exp(-std::pow((ax - 28) / 16.0, 2))) *
       Smoothstep(62, 45, ax);
  // Eye sockets and the hollow under the eyes.
  d -= 6.0 * Gauss2(ax, y, kEyeCenterX, 11.0, 11.0, 10.0);
  d -= 1.5 * Gauss2(ax, y, 30.0, -6.0, 10.0, 4.0);
  // Cheekbones and cheeks.
  d += 4.0 * Gauss2(ax, y, 46.0, -2.0, 9.0, 8.0);
  d += 3.0 * Gauss2(ax, y, 38.0, -30.0, 14.0, 14.0);
  // Lips: upper and lower vermilion, the rolled-in mouth line, corner dimples.
  d += 6.5 * Bump((y + 45.5) / 7.0) * Bump(x / 28.0);
  d += 6.0 * Bump((y + 57.5) / 7.5) * Bump(x / 26.0);
  d -= 2.0 * Bump((y - kStomionY) / 2.5) * Bump(x / 28.0);
  d -= 3.0 * Gauss2(ax, y, kMouthCornerX, kStomionY, 3.0, 3.0);
  // Philtrum: a groove between two ridges on the upper lip.
  const double philtrum = Bump((y + 34.5) / 5.0);
  d += philtrum * (-0.8 * std::exp(-0.5 * std::pow(x / 1.8, 2)) +
                   0.6 * std::exp(-0.5 * std::pow((ax - 4.5) / 1.5, 2)));
  // Nasolabial folds from the alae toward the mouth corners.
  d -= 2.2 * std::exp(-0.5 * std::pow(DistanceToSegment(ax, y, 18.5, -27, 30, -57) / 2.5, 2)) *
       Smoothstep(-62, -55, y);
  // Mandible: below the jaw line (rising from the chin toward the gonion) the surface recedes.
  const double jaw_y = -99.0 + 0.0095 * ax * ax;
  d -= 9.0 * Smoothstep(jaw_y + 1.0, jaw_y - 9.0, y) * Smoothstep(8.0, 24.0, ax) *
       Smoothstep(jaw_y - 34.0, jaw_y - 16.0, y);
  // Chin boss and the Adam's apple.
  d += 3.0 * Gauss2(x, y, 0, -85, 14, 7);
  d += 3.0 * Gauss2(x, y, 0, -128, 8, 8);
  return d;
}

// The left ear as relief on the side of the head, in side coordinates (z, y); mirrored for the
// right one. Returns the outward displacement (mm).
struct EarFrame {
  double zc = -14, yc = 2;    // centre
  double az = 17, ay = 31.5;  // half-width and half-height
  double tilt = Deg(12);      // top leaning back
  // Local coordinates: p toward the face (+z), q up.
  Eigen::Vector2d Local(double z, double y) const {
    const double dz = z - zc, dy = y - yc;
    return {dz * std::cos(tilt) - dy * std::sin(tilt), dz * std::sin(tilt) + dy * std::cos(tilt)};
  }
  Eigen::Vector2d Global(double p, double q) const {
    return {zc + p * std::cos(tilt) + q * std::sin(tilt),
            yc - p * std::sin(tilt) + q * std::cos(tilt)};
  }
  Eigen::Vector2d AtAngle(double degrees, double rho) const {  // ear-local polar position
    return Global(rho * az * std::cos(Deg(degrees)), rho * ay * std::sin(Deg(degrees)));
  }
};
const EarFrame kEar;

double EarRelief(double z, double y) {
  const Eigen::Vector2d l = kEar.Local(z, y);
  const double p = l.x(), q = l.y();
  const double rho = std::hypot(p / kEar.az, q / kEar.ay);
  if (rho > 1.2) return 0.0;
  const double ang = std::atan2(q / kEar.ay, p / kEar.az) * 180 / kPi;  // 0 = front, 90 = top
  const double back = std::max(0.0, -p / kEar.az);
  // Helix: a rim from the front-top attachment over the top and down the back to the lobe.
  const double helix_span = Smoothstep(45, 75, ang) + Smoothstep(-70, -100, ang);
  double h =
      (2.5 + 4.0 * back) * std::exp(-std::pow((rho - 0.82) / 0.2, 2)) * std::min(1.0, helix_span);
  // The ear's body, falling off at the rim; more at the back, where the ear stands off the head.
  h += (3.0 + 7.0 * back) * Smoothstep(1.05, 0.75, rho);
  // Antihelix ridge inside the helix, concha bowl, lobe, tragus.
  h += 2.5 * std::exp(-std::pow((rho - 0.58) / 0.09, 2)) * Smoothstep(10, 60, ang) *
       Smoothstep(-80, -40, -std::abs(ang - 120) + 40);
  h -= 3.5 * Gauss2(p, q, 2.0, -3.0, 6.0, 8.0);
  h += 5.0 * Gauss2(p, q, -2.0, -24.0, 6.5, 5.5);
  h += 4.0 * Gauss2(p, q, 13.0, -2.0, 3.0, 5.0);
  return std::max(h, 0.0) * Smoothstep(1.2, 0.98, rho);
}

// Hairline height as a function of the polar angle (degrees, 0 = front): short hair above it.
double HairlineY(double theta_deg) {
  static const Profile h({0, 20, 35, 50, 62, 72, 80, 88, 97, 108, 120, 140, 180},
                         {84, 81, 74, 66, 55, 35, 12, 25, 37, 28, 10, -20, -42});
  return h(std::abs(theta_deg));
}

// ---------------------------------------------------------------------------------------------
// The grid of the skin surface.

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

struct Skin {
  std::vector<double> rows, cols;
  int R = 0, C = 0;
  std::vector<Eigen::Vector3d> V;   // all skin vertices
  std::vector<int> row_of, col_of;  // grid position of each vertex (-1 for the pole)
  std::vector<char> lower_copy;     // vertex is the lower-side copy of a slit vertex
  std::vector<int> grid;            // R*C -> vertex (upper / original)
  std::map<int, int> lower;         // grid index -> lower-side copy (slit interiors)
  int pole = -1;
  int eye_row = -1, mouth_row = -1;
  std::array<int, 2> eye_cols_l{}, mouth_cols{};  // corner columns (left eye; mouth left corner..)
  int Vid(int r, int c) const { return grid[r * C + c]; }
  int VidBelow(int r, int c) const {  // the vertex faces below row r use
    auto it = lower.find(r * C + c);
    return it == lower.end() ? Vid(r, c) : it->second;
  }
  int MirrorCol(int c) const {  // column at -theta
    const double t = cols[c];
    if (std::abs(t) < 1e-12 || std::abs(t - kPi) < 1e-12) return c;
    for (int k = 0; k < C; ++k)
      if (std::abs(cols[k] + t) < 1e-9) return k;
    return c;
  }
  int ColAt(double theta) const {
    int best = 0;
    for (int k = 1; k < C; ++k)
      if (std::abs(cols[k] - theta) < std::abs(cols[best] - theta)) best = k;
    return best;
  }
  int RowAt(double y) const {
    int best = 0;
    for (int k = 1; k < R; ++k)
      if (std::abs(rows[k] - y) < std::abs(rows[best] - y)) best = k;
    return best;
  }
};

Eigen::Vector3d SurfacePoint(double y, double theta) {
  const Eigen::Vector2d p = Section(y, theta);
  const Eigen::Vector2d n = SectionNormal(y, theta);
  double d = 0;
  const double front = Smoothstep(0.15, 0.45, std::cos(theta));
  if (front > 0) d += front * FaceRelief(p.x(), y);
  const double side = std::abs(std::sin(theta));
  if (side > 0.5 && std::cos(theta) < 0.35) d += EarRelief(p.y(), y);
  return {p.x() + d * n.x(), y, p.y() + d * n.y()};
}

// Height of the lid opening at s in [0, 1] across the eye (0 = inner corner).
double UpperLidLift(double s) {
  return 3.9 * std::pow(std::max(0.0, std::sin(kPi * s)), 0.85) * (1.0 + 0.12 * (0.5 - s));
}
double LowerLidDrop(double s) {
  return 3.2 * std::max(0.0, std::sin(kPi * s)) * (1.0 + 0.15 * (s - 0.5));
}

Skin BuildSkin() {
  Skin s;
  s.rows = MakeRows();
  s.cols = MakeColumns();
  s.R = static_cast<int>(s.rows.size());
  s.C = static_cast<int>(s.cols.size());
  s.eye_row = s.RowAt(kEyeY);
  s.mouth_row = s.RowAt(kStomionY);
  s.V.push_back({0, kVertexY, kCenterZ(kCapY)});
  s.row_of.push_back(-1);
  s.col_of.push_back(-1);
  s.lower_copy.push_back(0);
  s.pole = 0;
  s.grid.assign(s.R * s.C, -1);
  for (int r = 0; r < s.R; ++r) {
    for (int c = 0; c < s.C; ++c) {
      s.grid[r * s.C + c] = static_cast<int>(s.V.size());
      s.V.push_back(SurfacePoint(s.rows[r], s.cols[c]));
      s.row_of.push_back(r);
      s.col_of.push_back(c);
      s.lower_copy.push_back(0);
    }
  }
  // Slit corner columns: nearest the anthropometric corner positions.
  auto col_nearest_x = [&](int r, double x) {
    int best = -1;
    for (int c = 0; c < s.C; ++c) {
      if (s.cols[c] < 0 || s.cols[c] > Deg(80)) continue;
      if (best < 0 || std::abs(s.V[s.Vid(r, c)].x() - x) < std::abs(s.V[s.Vid(r, best)].x() - x))
        best = c;
    }
    return best;
  };
  s.eye_cols_l = {col_nearest_x(s.eye_row, kEyeInnerX), col_nearest_x(s.eye_row, kEyeOuterX)};
  const int mouth_l = col_nearest_x(s.mouth_row, kMouthCornerX);
  s.mouth_cols = {s.MirrorCol(mouth_l), mouth_l};

  // Slide the slit corners along their rows onto the anthropometric positions (the columns are
  // a few millimetres apart), on both sides.
  auto place_corner = [&](int r, int c, double x_target) {
    double lo = 0, hi = Deg(80);
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (SurfacePoint(s.rows[r], mid).x() < x_target ? lo : hi) = mid;
    }
    const double theta = 0.5 * (lo + hi);
    s.V[s.Vid(r, c)] = SurfacePoint(s.rows[r], theta);
    s.V[s.Vid(r, s.MirrorCol(c))] = SurfacePoint(s.rows[r], -theta);
  };
  place_corner(s.eye_row, s.eye_cols_l[0], kEyeInnerX);
  place_corner(s.eye_row, s.eye_cols_l[1], kEyeOuterX);
  place_corner(s.mouth_row, s.mouth_cols[1], kMouthCornerX);

  // Cut a slit along row r between corner columns a < b: interior vertices get a lower copy.
  auto cut = [&](int r, int a, int b) {
    for (int c = a + 1; c < b; ++c) {
      const int v = s.Vid(r, c);
      s.lower[r * s.C + c] = static_cast<int>(s.V.size());
      s.V.push_back(s.V[v]);
      s.row_of.push_back(r);
      s.col_of.push_back(c);
      s.lower_copy.push_back(1);
    }
  };
  const int el0 = s.eye_cols_l[0], el1 = s.eye_cols_l[1];
  const int er0 = s.MirrorCol(el1), er1 = s.MirrorCol(el0);
  cut(s.eye_row, el0, el1);
  cut(s.eye_row, er0, er1);
  cut(s.mouth_row, s.mouth_cols[0], s.mouth_cols[1]);

  // Open the eyes: lift the upper lid rows, drop the lower ones, with a falloff over neighbours.
  const double up_w[] = {1.0, 0.8, 0.55, 0.3, 0.1};
  const double down_w[] = {1.0, 0.7, 0.4, 0.15};
  for (auto [a, b] : {std::pair{el0, el1}, std::pair{er0, er1}}) {
    // u runs from the eye's inner corner (0) to its outer corner (1) on both sides.
    const double xa = std::abs(s.V[s.Vid(s.eye_row, a)].x()),
                 xb = std::abs(s.V[s.Vid(s.eye_row, b)].x());
    const double inner = std::min(xa, xb), outer = std::max(xa, xb);
    for (int c = a + 1; c < b; ++c) {
      const double u = (std::abs(s.V[s.Vid(s.eye_row, c)].x()) - inner) / (outer - inner);
      const double lift = UpperLidLift(u), drop = LowerLidDrop(u);
      for (int k = 0; k < 5; ++k) s.V[s.Vid(s.eye_row - k, c)].y() += lift * up_w[k];
      s.V[s.VidBelow(s.eye_row, c)].y() -= drop;
      for (int k = 1; k < 4; ++k) s.V[s.Vid(s.eye_row + k, c)].y() -= drop * down_w[k];
    }
  }
  // Part the lips by a hair so that the two sides of the closed mouth do not touch.
  {
    const double xa = s.V[s.Vid(s.mouth_row, s.mouth_cols[0])].x();
    const double xb = s.V[s.Vid(s.mouth_row, s.mouth_cols[1])].x();
    for (int c = s.mouth_cols[0] + 1; c < s.mouth_cols[1]; ++c) {
      const double u = (s.V[s.Vid(s.mouth_row, c)].x() - xa) / (xb - xa);
      s.V[s.Vid(s.mouth_row, c)].y() += 0.25 * std::sin(kPi * u);
      s.V[s.VidBelow(s.mouth_row, c)].y() -= 0.25 * std::sin(kPi * u);
    }
  }
  // Lids hug the eyeballs: inside each orbit the skin lies on the lid sphere.
  for (auto& p : s.V) {
    const double dx = std::abs(p.x()) - kEyeCenterX, dy = p.y() - kEyeY;
    const double rr = std::hypot(dx, dy) / kLidRadius;
    if (rr >= 1.0 || p.z() < 0) continue;
    const double w = Smoothstep(1.0, 0.7, rr);
    const double zs = kLidCenterZ + std::sqrt(kLidRadius * kLidRadius - dx * dx - dy * dy);
    p.z() += w * (zs - p.z());
  }
  // Snap the hairline: in every column the row nearest the hairline moves onto it, so the hair
  // region's border is a smooth curve instead of a staircase.
  for (int c = 0; c < s.C; ++c) {
    const double hy = HairlineY(s.cols[c] * 180 / kPi);
    const int r = s.RowAt(hy);
    if (r == s.eye_row || r == s.mouth_row || r == 0 || r + 1 >= s.R) continue;
    const double gap = std::min(s.rows[r - 1] - s.rows[r], s.rows[r] - s.rows[r + 1]);
    if (std::abs(s.rows[r] - hy) > 0.45 * gap) continue;
    const Eigen::Vector3d moved = SurfacePoint(hy, s.cols[c]);
    s.V[s.Vid(r, c)] = moved;
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// Assembly: skin faces and UVs, eyeballs, teeth, parts and materials.

struct Assembly {
  Mesh mesh;
  Skin skin;
  int skin_vertices = 0;
  std::array<int, 2> eye_first{}, eye_count{};      // eyeball vertex ranges (left, right)
  std::array<int, 2> eye_front{};                   // front pole (pupil) of each eyeball
  std::array<int, 2> teeth_first{}, teeth_count{};  // upper, lower
  std::vector<int> mirror;                          // vertex -> mirror vertex
};

// Texture coordinates of the skin: a front projection between the two feature lines at +-62
// degrees, continued by side projections around the back (docs/generic_head.md, "UV layout").
constexpr double kFeatureLineDeg = 62.0;
constexpr double kUvScaleU = 390.0, kUvScaleV = 340.0;
Eigen::Vector2d SkinUv(const Eigen::Vector3d& p, double theta, bool right_side_of_seam) {
  const double v = (p.y() - kNeckBottomY + 3.0) / kUvScaleV;
  const double t = std::abs(theta);
  if (t <= Deg(kFeatureLineDeg) + 1e-12 && !(right_side_of_seam && t > Deg(170))) {
    return {0.5 + p.x() / kUvScaleU, v};
  }
  const Eigen::Vector2d line = Section(p.y(), Deg(kFeatureLineDeg));  // (x, z) on the feature line
  const double side =
      (theta > 0 || (std::abs(theta - kPi) < 1e-9 && !right_side_of_seam)) ? 1.0 : -1.0;
  return {0.5 + side * (std::abs(line.x()) + (line.y() - p.z())) / kUvScaleU, v};
}

void AddSphere(const Eigen::Vector3d& center, double radius, const std::vector<double>& polar_deg,
               int segments, std::vector<Eigen::Vector3d>* V, std::vector<Eigen::Vector2d>* UV,
               std::vector<Eigen::Vector3i>* F) {
  // Pole along +z (the pupil). UV: azimuthal map, radius 0.5 * sqrt(polar / pi) around (0.5, 0.5).
  const int base = static_cast<int>(V->size());
  auto uv_of = [](double polar, double az) {
    const double rho = 0.5 * std::sqrt(polar / kPi);
    return Eigen::Vector2d(0.5 + rho * std::cos(az), 0.5 + rho * std::sin(az));
  };
  V->push_back(center + Eigen::Vector3d(0, 0, radius));
  UV->push_back({0.5, 0.5});
  const int rings = static_cast<int>(polar_deg.size());
  for (int r = 0; r < rings; ++r) {
    const double a = Deg(polar_deg[r]);
    for (int k = 0; k < segments; ++k) {
      const double az = 2 * kPi * k / segments;
      V->push_back(center + radius * Eigen::Vector3d(std::sin(a) * std::cos(az),
                                                     std::sin(a) * std::sin(az), std::cos(a)));
      UV->push_back(uv_of(a, az));
    }
  }
  V->push_back(center + Eigen::Vector3d(0, 0, -radius));
  UV->push_back({0.98, 0.5});
  const int back = static_cast<int>(V->size()) - 1;
  auto ring = [&](int r, int k) { return base + 1 + r * segments + (k % segments); };
  for (int k = 0; k < segments; ++k) F->emplace_back(base, ring(0, k), ring(0, k + 1));
  for (int r = 0; r + 1 < rings; ++r) {
    for (int k = 0; k < segments; ++k) {
      F->emplace_back(ring(r, k), ring(r + 1, k), ring(r + 1, k + 1));
      F->emplace_back(ring(r, k), ring(r + 1, k + 1), ring(r, k + 1));
    }
  }
  for (int k = 0; k < segments; ++k)
    F->emplace_back(back, ring(rings - 1, k + 1), ring(rings - 1, k));
}

// A tooth row: a rectangle swept along a parabolic arch, closed at both ends.
void AddTeethRow(double y_top, double y_bottom, double z_front, double depth, bool upper,
                 std::vector<Eigen::Vector3d>* V, std::vector<Eigen::Vector2d>* UV,
                 std::vector<Eigen::Vector3i>* F) {
  const int stations = 17;
  const double half_span = 25.0, bend = 0.028;
  const int base = static_cast<int>(V->size());
  // Arc length parameter so the texture's tooth boundaries sit where the teeth are.
  std::vector<double> s_len(stations, 0.0);
  auto arch = [&](double x) { return Eigen::Vector2d(x, z_front - bend * x * x); };
  for (int i = 1; i < stations; ++i) {
    const double x0 = -half_span + 2 * half_span * (i - 1) / (stations - 1);
    const double x1 = -half_span + 2 * half_span * i / (stations - 1);
    s_len[i] = s_len[i - 1] + (arch(x1) - arch(x0)).norm();
  }
  for (int i = 0; i < stations; ++i) {
    const double x = -half_span + 2 * half_span * i / (stations - 1);
    const Eigen::Vector2d c = arch(x);
    Eigen::Vector2d n(2 * bend * x, 1.0);  // outward normal of z = z_front - bend x^2
    n.normalize();
    const Eigen::Vector2d in = c - depth * n;
    const double u = s_len[i] / s_len.back();
    // Order: outer top, outer bottom, inner bottom, inner top.
    V->push_back({c.x(), y_top, c.y()});
    V->push_back({c.x(), y_bottom, c.y()});
    V->push_back({in.x(), y_bottom, in.y()});
    V->push_back({in.x(), y_top, in.y()});
    // Outer face in the upper half of the texture (where the tooth boundaries are), inner faces
    // in the plain lower half.
    UV->push_back({u, upper ? 1.0 : 0.5});
    UV->push_back({u, upper ? 0.5 : 1.0});
    UV->push_back({u, 0.02});
    UV->push_back({u, 0.3});
  }
  auto id = [&](int i, int k) { return base + 4 * i + k; };
  for (int i = 0; i + 1 < stations; ++i) {
    for (int k = 0; k < 4; ++k) {
      const int k1 = (k + 1) % 4;
      // Quad (i,k) (i,k1) (i+1,k1) (i+1,k) wound so that normals face out of the tube.
      F->emplace_back(id(i, k), id(i + 1, k1), id(i + 1, k));
      F->emplace_back(id(i, k), id(i, k1), id(i + 1, k1));
    }
  }
  F->emplace_back(id(0, 0), id(0, 2), id(0, 1));
  F->emplace_back(id(0, 0), id(0, 3), id(0, 2));
  const int e = stations - 1;
  F->emplace_back(id(e, 0), id(e, 1), id(e, 2));
  F->emplace_back(id(e, 0), id(e, 2), id(e, 3));
}

Image MakeEyeTexture() {
  const int n = 256;
  Image img(n, n, 3);
  const double iris = Deg(27.6), pupil = Deg(10.5);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const double u = (x + 0.5) / n - 0.5, v = 0.5 - (y + 0.5) / n;  // v up
      const double rho = std::hypot(u, v);
      const double polar = kPi * std::pow(2 * rho, 2);
      const double az = std::atan2(v, u);
      Eigen::Vector3d c;
      if (polar < pupil) {
        c = {0.03, 0.03, 0.035};
      } else if (polar < iris) {
        const double t = (polar - pupil) / (iris - pupil);
        const double streak = 0.5 + 0.5 * std::sin(37 * az) * std::sin(11 * az + 3 * t);
        const Eigen::Vector3d inner(0.42, 0.33, 0.20), outer(0.25, 0.38, 0.48);
        c = (1 - t) * inner + t * outer;
        c *= 0.85 + 0.25 * streak;
        if (t > 0.88) c *= 0.6;  // limbal ring
      } else {
        const double pink = Smoothstep(Deg(60), Deg(110), polar);
        c = Eigen::Vector3d(0.93, 0.91, 0.88) * (1 - pink) +
            Eigen::Vector3d(0.85, 0.62, 0.6) * pink;
      }
      for (int k = 0; k < 3; ++k) img.at(x, y, k) = static_cast<float>(std::clamp(c[k], 0.0, 1.0));
    }
  }
  return img;
}

Image MakeTeethTexture() {
  const int w = 512, h = 128;
  Image img(w, h, 3);
  // Tooth widths across the arch (mm): premolars, canine, lateral and central incisors, mirrored.
  const std::vector<double> widths = {7.0, 7.0, 7.5, 6.5, 8.5, 8.5, 6.5, 7.5, 7.0, 7.0};
  double total = 0;
  for (double d : widths) total += d;
  std::vector<double> edges = {0.0};
  for (double d : widths) edges.push_back(edges.back() + d / total);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double u = (x + 0.5) / w, v = 1.0 - (y + 0.5) / h;  // v up
      Eigen::Vector3d c(0.92, 0.89, 0.80);
      if (v > 0.5) {
        double gap = 1.0;
        for (double e : edges) gap = std::min(gap, std::abs(u - e));
        c *= 0.55 + 0.45 * Smoothstep(0.0, 0.006, gap);
      } else {
        c *= 0.8;
      }
      for (int k = 0; k < 3; ++k) img.at(x, y, k) = static_cast<float>(c[k]);
    }
  }
  return img;
}

Assembly Assemble() {
  Assembly a;
  a.skin = BuildSkin();
  const Skin& s = a.skin;
  std::vector<Eigen::Vector3d> V = s.V;
  std::vector<Eigen::Vector2d> UV;
  std::vector<Eigen::Vector3i> F, FUV;
  std::vector<int> face_part;
  enum { kSkinPart, kHairPart, kEyeL, kEyeR, kTeethUpper, kTeethLower };

  // Skin UVs: one per vertex, plus a second one for the back-midline column (the seam).
  const int nskin = static_cast<int>(V.size());
  for (int v = 0; v < nskin; ++v) {
    const double theta = s.col_of[v] < 0 ? 0.0 : s.cols[s.col_of[v]];
    UV.push_back(SkinUv(V[v], theta, false));
  }
  std::map<int, int> seam_uv;  // vertex on the back column -> its right-side UV
  const int back_col = s.C - 1;
  for (int r = 0; r < s.R; ++r) {
    const int v = s.Vid(r, back_col);
    seam_uv[v] = static_cast<int>(UV.size());
    UV.push_back(SkinUv(V[v], kPi, true));
  }
  auto hair_face = [&](const std::array<int, 3>& f) {
    Eigen::Vector3d c = (V[f[0]] + V[f[1]] + V[f[2]]) / 3.0;
    const double theta = std::atan2(c.x(), c.z()) * 180 / kPi;
    return c.y() > HairlineY(theta);
  };
  auto add_skin_face = [&](int a0, int a1, int a2, bool wrap) {
    auto uv = [&](int v) {
      if (wrap && seam_uv.count(v)) return seam_uv[v];
      return v;
    };
    F.emplace_back(a0, a1, a2);
    FUV.emplace_back(uv(a0), uv(a1), uv(a2));
    face_part.push_back(hair_face({a0, a1, a2}) ? kHairPart : kSkinPart);
  };
  // Pole fan, then quads between rows; the diagonal mirrors across the midline.
  for (int c = 0; c < s.C; ++c) {
    const int c1 = (c + 1) % s.C;
    const bool wrap = c1 == 0;
    add_skin_face(s.pole, s.Vid(0, c), s.Vid(0, c1), wrap);
  }
  for (int r = 0; r + 1 < s.R; ++r) {
    for (int c = 0; c < s.C; ++c) {
      const int c1 = (c + 1) % s.C;
      const bool wrap = c1 == 0;
      const int tl = s.VidBelow(r, c), tr = s.VidBelow(r, c1), bl = s.Vid(r + 1, c),
                br = s.Vid(r + 1, c1);
      const bool right_half = s.cols[c] >= 0 && !wrap;  // quad lies at theta >= 0
      if (right_half) {
        add_skin_face(tl, bl, br, wrap);
        add_skin_face(tl, br, tr, wrap);
      } else {
        add_skin_face(tl, bl, tr, wrap);
        add_skin_face(bl, br, tr, wrap);
      }
    }
  }
  a.skin_vertices = nskin;

  // Eyeballs and teeth.
  const std::vector<double> eye_rings = {10, 20, 27.6, 38, 54, 76, 104, 140};
  for (int e = 0; e < 2; ++e) {
    const double sx = e == 0 ? 1.0 : -1.0;
    std::vector<Eigen::Vector3i> EF;
    const int first = static_cast<int>(V.size());
    const int uv_first = static_cast<int>(UV.size());
    std::vector<Eigen::Vector2d> EUV;
    std::vector<Eigen::Vector3d> EV;
    AddSphere({sx * kEyeCenterX, kEyeY, kEyeballZ}, kEyeballRadius, eye_rings, 12, &EV, &EUV, &EF);
    for (auto& p : EV) V.push_back(p);
    for (auto& t : EUV) UV.push_back(t);
    for (auto& f : EF) {
      F.emplace_back(f.array() + first);
      FUV.emplace_back(f.array() + uv_first);
      face_part.push_back(e == 0 ? kEyeL : kEyeR);
    }
    a.eye_first[e] = first;
    a.eye_count[e] = static_cast<int>(EV.size());
    a.eye_front[e] = first;
  }
  for (int t = 0; t < 2; ++t) {
    std::vector<Eigen::Vector3i> TF;
    std::vector<Eigen::Vector2d> TUV;
    std::vector<Eigen::Vector3d> TV;
    if (t == 0)
      AddTeethRow(-41.5, -51.6, 91.0, 6.5, true, &TV, &TUV, &TF);
    else
      AddTeethRow(-51.9, -60.0, 89.0, 6.0, false, &TV, &TUV, &TF);
    const int first = static_cast<int>(V.size());
    const int uv_first = static_cast<int>(UV.size());
    for (auto& p : TV) V.push_back(p);
    for (auto& u : TUV) UV.push_back(u);
    for (auto& f : TF) {
      F.emplace_back(f.array() + first);
      FUV.emplace_back(f.array() + uv_first);
      face_part.push_back(t == 0 ? kTeethUpper : kTeethLower);
    }
    a.teeth_first[t] = first;
    a.teeth_count[t] = static_cast<int>(TV.size());
  }

  Mesh& m = a.mesh;
  m.V.resize(V.size(), 3);
  for (size_t i = 0; i < V.size(); ++i) m.V.row(i) = V[i].transpose();
  // Exact symmetry: snap midline vertices to x = 0 (they are there up to rounding).
  for (int i = 0; i < m.V.rows(); ++i)
    if (std::abs(m.V(i, 0)) < 1e-9) m.V(i, 0) = 0.0;
  m.F.resize(F.size(), 3);
  m.FUV.resize(FUV.size(), 3);
  for (size_t i = 0; i < F.size(); ++i) {
    m.F.row(i) = F[i].transpose();
    m.FUV.row(i) = FUV[i].transpose();
  }
  m.UV.resize(UV.size(), 2);
  for (size_t i = 0; i < UV.size(); ++i) m.UV.row(i) = UV[i].transpose();
  m.face_part = Eigen::Map<Eigen::VectorXi>(face_part.data(), face_part.size());

  Material skin_mat{"skin", {0.86f, 0.68f, 0.57f}, {}, ""};
  Material hair_mat{"hair", {0.24f, 0.17f, 0.12f}, {}, ""};
  Material eye_mat{"eye", {1, 1, 1}, MakeEyeTexture(), "eye.png"};
  Material teeth_mat{"teeth", {1, 1, 1}, MakeTeethTexture(), "teeth.png"};
  m.materials = {skin_mat, hair_mat, eye_mat, teeth_mat};
  m.parts = {{"skin", 0},  {"hair", 1},        {"eye_l", 2},
             {"eye_r", 2}, {"teeth_upper", 3}, {"teeth_lower", 3}};

  // Mirror map: grid (row, -theta), slit copies to slit copies, eyes and teeth by position.
  a.mirror.assign(m.V.rows(), -1);
  for (int v = 0; v < nskin; ++v) {
    if (s.row_of[v] < 0) {
      a.mirror[v] = v;
      continue;
    }
    const int mc = s.MirrorCol(s.col_of[v]);
    a.mirror[v] = s.lower_copy[v] ? s.VidBelow(s.row_of[v], mc) : s.Vid(s.row_of[v], mc);
  }
  for (int v = nskin; v < m.V.rows(); ++v) {
    Eigen::RowVector3d target = m.V.row(v);
    target.x() = -target.x();
    int best = -1;
    double bd = 1e300;
    for (int u = nskin; u < m.V.rows(); ++u) {
      const double d = (m.V.row(u) - target).squaredNorm();
      if (d < bd) bd = d, best = u;
    }
    a.mirror[v] = best;
  }
  return a;
}

// ---------------------------------------------------------------------------------------------
// Feature points, wireframes and the animation structure.

class Tables {
 public:
  explicit Tables(Assembly& a) : a_(a), s_(a.skin), m_(a.mesh) {}

  Eigen::Vector3d P(int v) const { return m_.V.row(v).transpose(); }
  double Theta(int v) const { return s_.col_of[v] < 0 ? 0.0 : s_.cols[s_.col_of[v]]; }
  int Col0() const { return s_.ColAt(0.0); }
  int ColBack() const { return s_.C - 1; }

  // Nearest skin vertex to (x, y) in the front view among columns with theta in [lo, hi] degrees.
  int NearestFront(double x, double y, double lo = 0, double hi = 80) const {
    int best = -1;
    double bd = 1e300;
    for (int v = 0; v < a_.skin_vertices; ++v) {
      const double t = Theta(v) * 180 / kPi;
      if (t < lo - 1e-9 || t > hi + 1e-9) continue;
      const double d = std::pow(P(v).x() - x, 2) + std::pow(P(v).y() - y, 2);
      if (d < bd) bd = d, best = v;
    }
    return best;
  }
  // Nearest skin vertex to (z, y) in the side view among columns with theta in [lo, hi] degrees.
  int NearestSide(double z, double y, double lo, double hi) const {
    int best = -1;
    double bd = 1e300;
    for (int v = 0; v < a_.skin_vertices; ++v) {
      const double t = Theta(v) * 180 / kPi;
      if (t < lo - 1e-9 || t > hi + 1e-9) continue;
      const double d = std::pow(P(v).z() - z, 2) + std::pow(P(v).y() - y, 2);
      if (d < bd) bd = d, best = v;
    }
    return best;
  }
  // Widest vertex (max x) of the row nearest y among columns with theta in (0, hi] degrees.
  int SilhouetteFront(double y, double hi) const {
    const int r = s_.RowAt(y);
    int best = -1;
    for (int c = 0; c < s_.C; ++c) {
      const double t = s_.cols[c] * 180 / kPi;
      if (t <= 0 || t > hi) continue;
      const int v = s_.Vid(r, c);
      if (best < 0 || P(v).x() > P(best).x()) best = v;
    }
    return best;
  }
  int Midline(double y) const { return s_.Vid(s_.RowAt(y), Col0()); }
  int BackLine(double y) const { return s_.Vid(s_.RowAt(y), ColBack()); }
  // Column inside the left eye at fraction u from the inner corner.
  int EyeCol(double u) const {
    const int a = s_.eye_cols_l[0], b = s_.eye_cols_l[1];
    const double xa = P(s_.Vid(s_.eye_row, a)).x(), xb = P(s_.Vid(s_.eye_row, b)).x();
    int best = a + 1;
    for (int c = a + 1; c < b; ++c) {
      const double uc = (P(s_.Vid(s_.eye_row, c)).x() - xa) / (xb - xa);
      const double ub = (P(s_.Vid(s_.eye_row, best)).x() - xa) / (xb - xa);
      if (std::abs(uc - u) < std::abs(ub - u)) best = c;
    }
    return best;
  }
  int MouthColX(double x) const {
    int best = Col0();
    for (int c = Col0(); c < s_.mouth_cols[1]; ++c)
      if (std::abs(P(s_.Vid(s_.mouth_row, c)).x() - x) <
          std::abs(P(s_.Vid(s_.mouth_row, best)).x() - x))
        best = c;
    return best;
  }
  int EarVertex(double ear_angle_deg, double rho) const {
    const Eigen::Vector2d zy = kEar.AtAngle(ear_angle_deg, rho);
    return NearestSide(zy.x(), zy.y(), 70, 130);
  }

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
    points_.push_back(p);
  }
  // A left point (subject's left, +x) and its mirror on the right.
  void AddPair(const std::string& base, const std::string& group, FeatureView view,
               const std::string& front, const std::string& side, const std::string& fdp_l,
               const std::string& fdp_r, int vertex_l, const std::string& part_l = "skin",
               int vertex_r = -1, const std::string& part_r = "skin") {
    Add(base + "_l", group, view, front, side, fdp_l, vertex_l, part_l);
    points_.back().mirror = base + "_r";
    Add(base + "_r", group, view, front, side, fdp_r,
        vertex_r >= 0 ? vertex_r : a_.mirror[vertex_l], part_r);
    points_.back().mirror = base + "_l";
  }

  void BuildPoints() {
    using FV = FeatureView;
    const auto F = FV::kFront, S = FV::kSide, B = FV::kBoth;
    // Head outline and hair silhouette in the front view.
    Add("head_top", "outline", B, "xy", "z", "11.4", s_.pole);
    const double hs[] = {122, 110, 96, 80, 64, 48};
    for (int i = 0; i < 6; ++i)
      AddPair("hair_silhouette_" + std::to_string(i + 1), "hair_silhouette", F, "xy", "", "", "",
              SilhouetteFront(hs[i], 120));
    // Hairline.
    Add("hairline_mid", "hairline", B, "xy", "z", "11.1", Midline(HairlineY(0)));
    const double hl_t[] = {10, 22, 34, 55, 70};
    const char* hl_n[] = {"hairline_inner", "hairline_middle", "hairline_corner", "hairline_temple",
                          "sideburn_top"};
    for (int i = 0; i < 5; ++i) {
      const int c = s_.ColAt(Deg(hl_t[i]));
      const int v = s_.Vid(s_.RowAt(HairlineY(s_.cols[c] * 180 / kPi)), c);
      AddPair(hl_n[i], "hairline", F, "xy", "", i == 2 ? "11.3" : "", i == 2 ? "11.2" : "", v);
    }
    // Face outline (front silhouette in front of the ears).
    Add("chin_bottom", "outline", B, "xy", "z", "2.1", Midline(-100.0));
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
      const int v = fo_y[i] > -60 ? SilhouetteFront(fo_y[i], 72)
                                  : NearestFront(i == 5   ? 52
                                                 : i == 6 ? 42
                                                 : i == 7 ? 28
                                                          : 16,
                                                 fo_y[i], 0, 90);
      AddPair(fo_n[i], "outline", F, "xy", "", fl, fr, v);
    }
    // Eyebrows.
    struct B2 {
      const char* n;
      double x, y;
      const char* fl;
      const char* fr;
      FeatureView v;
    };
    const B2 brows[] = {
        {"brow_inner", 15, 30, "4.1", "4.2", F},   {"brow_inner_top", 22, 34.5, "", "", F},
        {"brow_top", 31, 37, "4.3", "4.4", B},     {"brow_outer_top", 41, 35.5, "", "", F},
        {"brow_outer", 50, 30, "4.5", "4.6", B},   {"brow_lower_inner", 20, 27.5, "", "", F},
        {"brow_lower_middle", 32, 29.5, "", "", F}};
    for (const auto& b : brows)
      AddPair(b.n, "brows", b.v, "xy", b.v == B ? "z" : "", b.fl, b.fr, NearestFront(b.x, b.y));
    // Eyes: corners are the slit ends, lids the slit's two sides.
    const int er = s_.eye_row;
    AddPair("eye_outer_corner", "eyes", B, "xy", "z", "3.7", "3.12", s_.Vid(er, s_.eye_cols_l[1]));
    AddPair("eye_inner_corner", "eyes", F, "xy", "", "3.11", "3.8", s_.Vid(er, s_.eye_cols_l[0]));
    AddPair("upper_lid_center", "eyes", B, "xy", "z", "3.1", "3.2", s_.Vid(er, EyeCol(0.5)));
    AddPair("upper_lid_inner", "eyes", F, "xy", "", "", "", s_.Vid(er, EyeCol(1.0 / 3)));
    AddPair("upper_lid_outer", "eyes", F, "xy", "", "", "", s_.Vid(er, EyeCol(2.0 / 3)));
    AddPair("lower_lid_center", "eyes", F, "xy", "", "3.3", "3.4", s_.VidBelow(er, EyeCol(0.5)));
    AddPair("lower_lid_inner", "eyes", F, "xy", "", "", "", s_.VidBelow(er, EyeCol(1.0 / 3)));
    AddPair("lower_lid_outer", "eyes", F, "xy", "", "3.9", "3.10",
            s_.VidBelow(er, EyeCol(2.0 / 3)));
    AddPair("pupil", "eyes", F, "xy", "", "3.5", "3.6", a_.eye_front[0], "eye_l", a_.eye_front[1],
            "eye_r");
    AddPair("upper_crease", "eyes", F, "xy", "", "3.13", "3.14", NearestFront(kEyeCenterX, 20.5));
    // Nose.
    Add("nasion", "nose", B, "xy", "z", "", Midline(24));
    int tip = Midline(-20);
    for (int r = s_.RowAt(-10); r <= s_.RowAt(-27); ++r)
      if (P(s_.Vid(r, Col0())).z() > P(tip).z()) tip = s_.Vid(r, Col0());
    Add("nose_tip", "nose", B, "xy", "z", "9.3", tip);
    Add("subnasale", "nose", B, "xy", "z", "9.15", Midline(-30));
    Add("nose_bridge_middle", "nose", S, "", "yz", "9.12", Midline(2));
    Add("columella", "nose", S, "", "yz", "", Midline(-27.5));
    AddPair("nose_wing", "nose", B, "xy", "z", "9.1", "9.2", NearestFront(17.5, -24.5));
    AddPair("nostril_bottom", "nose", F, "xy", "", "", "", NearestFront(7, -29.5));
    AddPair("alar_base", "nose", F, "xy", "", "9.5", "9.4", NearestFront(15, -29));
    AddPair("nose_bridge_lower", "nose", F, "xy", "", "9.13", "9.14", NearestFront(9.5, -10));
    AddPair("nose_bridge_upper", "nose", F, "xy", "", "9.7", "9.6", NearestFront(8.5, 12));
    // Mouth, outer contour.
    const int mr = s_.mouth_row;
    Add("lip_upper_mid", "mouth", B, "xy", "z", "8.1", Midline(-39));
    Add("lip_lower_mid", "mouth", B, "xy", "z", "8.2", Midline(-63));
    AddPair("lip_corner", "mouth", B, "xy", "z", "8.3", "8.4", s_.Vid(mr, s_.mouth_cols[1]));
    AddPair("cupid_bow", "mouth", F, "xy", "", "8.10", "8.9", NearestFront(6, -39.5));
    AddPair("lip_upper_side", "mouth", F, "xy", "", "8.5", "8.6", NearestFront(15, -42.5));
    AddPair("lip_lower_side", "mouth", F, "xy", "", "8.7", "8.8", NearestFront(14, -60));
    // Mouth, inner contour (the mouth line).
    Add("lip_inner_upper_mid", "mouth", B, "xy", "z", "2.2", s_.Vid(mr, Col0()));
    Add("lip_inner_lower_mid", "mouth", F, "xy", "", "2.3", s_.VidBelow(mr, Col0()));
    // With the lips closed the inner contour's corner sits just inside the commissure.
    AddPair("lip_inner_corner", "mouth", F, "xy", "", "2.4", "2.5",
            s_.Vid(mr, s_.mouth_cols[1] - 1));
    AddPair("lip_inner_upper_side", "mouth", F, "xy", "", "2.6", "2.7", s_.Vid(mr, MouthColX(13)));
    AddPair("lip_inner_lower_side", "mouth", F, "xy", "", "2.8", "2.9",
            s_.VidBelow(mr, MouthColX(13)));
    // Chin and cheeks.
    Add("chin_boss", "chin", B, "xy", "z", "2.10", Midline(-85));
    Add("labiomental_fold", "chin", S, "", "yz", "", Midline(-72));
    AddPair("cheek_center", "cheeks", F, "xy", "", "5.1", "5.2", NearestFront(40, -30));
    AddPair("cheekbone", "cheeks", F, "xy", "", "5.3", "5.4", NearestFront(48, 0));
    // Ears (the side photo shows the subject's left one; y comes from the side view).
    AddPair("ear_top", "ears", B, "x", "yz", "10.1", "10.2", EarVertex(95, 0.9));
    {
      int outer = EarVertex(180, 0.8);
      for (int v = 0; v < a_.skin_vertices; ++v) {
        const double t = Theta(v) * 180 / kPi;
        if (t > 70 && t < 130 && std::abs(P(v).y() - kEar.yc) < 25 && P(v).x() > P(outer).x())
          outer = v;
      }
      AddPair("ear_outermost", "ears", B, "x", "yz", "", "", outer);
    }
    AddPair("ear_lobe_bottom", "ears", B, "x", "yz", "10.5", "10.6", EarVertex(265, 0.92));
    AddPair("ear_attach_upper", "ears", B, "x", "yz", "10.9", "10.10", EarVertex(55, 0.95));
    AddPair("ear_attach_lower", "ears", B, "x", "yz", "10.7", "10.8", EarVertex(-55, 0.95));
    AddPair("ear_back", "ears", S, "", "yz", "10.3", "10.4", EarVertex(180, 0.9));
    AddPair("tragus", "ears", S, "", "yz", "", "", EarVertex(0, 0.8));
    AddPair("helix_upper_back", "ears", S, "", "yz", "", "", EarVertex(140, 0.9));
    AddPair("helix_lower_back", "ears", S, "", "yz", "", "", EarVertex(220, 0.9));
    AddPair("ear_canal", "ears", S, "", "yz", "", "", EarVertex(-20, 0.15));
    // Profile (side silhouette, front).
    Add("forehead_mid", "profile", S, "", "yz", "", Midline(62));
    Add("glabella", "profile", S, "", "yz", "", Midline(38));
    Add("submental", "profile", S, "", "yz", "", Midline(-104));
    Add("chin_neck", "profile", S, "", "yz", "", Midline(-112));
    // Neck.
    AddPair("neck_top", "neck", F, "xy", "", "", "", SilhouetteFront(-120, 90));
    AddPair("neck_bottom", "neck", F, "xy", "", "", "", SilhouetteFront(kNeckBottomY, 90));
    Add("throat_base", "neck", S, "", "yz", "", Midline(kNeckBottomY));
    Add("nape_top", "neck", S, "", "yz", "", BackLine(-45));
    Add("nape_bottom", "neck", S, "", "yz", "", BackLine(kNeckBottomY));
    // Back of the head (side silhouette, back).
    Add("crown_front", "back", S, "", "yz", "", Midline(124));
    Add("crown_back", "back", S, "", "yz", "", BackLine(124));
    Add("back_upper", "back", S, "", "yz", "", BackLine(100));
    Add("back_middle", "back", S, "", "yz", "", BackLine(70));
    Add("back_of_skull", "back", S, "", "yz", "11.6", BackLine(40));
    Add("occiput_lower", "back", S, "", "yz", "", BackLine(0));
    Add("above_nape", "back", S, "", "yz", "", BackLine(-25));
    // Side hair (the hairline seen from the side).
    const double sh_t[] = {64, 78, 97, 112, 124};
    const char* sh_n[] = {"side_hair_temple", "sideburn_bottom", "hair_above_ear",
                          "hair_behind_ear_upper", "hair_behind_ear_lower"};
    for (int i = 0; i < 5; ++i) {
      const int c = s_.ColAt(Deg(sh_t[i]));
      AddPair(sh_n[i], "side_hair", S, "", "yz", "", "",
              s_.Vid(s_.RowAt(HairlineY(s_.cols[c] * 180 / kPi)), c));
    }
  }

  void BuildWireframes(GenericHead* h) const {
    auto lr = [](const std::vector<std::string>& names, const char* side) {
      std::vector<std::string> out;
      for (const auto& n : names) out.push_back(n + side);
      return out;
    };
    auto cat = [](std::vector<std::string> a, const std::vector<std::string>& b) {
      a.insert(a.end(), b.begin(), b.end());
      return a;
    };
    auto rev = [](std::vector<std::string> a) {
      std::reverse(a.begin(), a.end());
      return a;
    };
    Wireframe& f = h->front;
    f.view = "front";
    const std::vector<std::string> outline = {
        "face_temple", "face_cheekbone", "face_midcheek", "face_nose_level", "face_mouth_level",
        "jaw_angle",   "jaw_middle",     "chin_corner",   "under_jaw"};
    // Open contours run from the subject's right (image left) to the left.
    f.contours.push_back({"face_outline", false,
                          cat(cat(lr(outline, "_r"), {"chin_bottom"}), rev(lr(outline, "_l")))});
    std::vector<std::string> hair;
    for (int i = 6; i >= 1; --i) hair.push_back("hair_silhouette_" + std::to_string(i) + "_r");
    hair.push_back("head_top");
    for (int i = 1; i <= 6; ++i) hair.push_back("hair_silhouette_" + std::to_string(i) + "_l");
    f.contours.push_back({"hair_silhouette", false, hair});
    const std::vector<std::string> hl = {"sideburn_top", "hairline_temple", "hairline_corner",
                                         "hairline_middle", "hairline_inner"};
    f.contours.push_back(
        {"hairline", false, cat(cat(lr(hl, "_r"), {"hairline_mid"}), rev(lr(hl, "_l")))});
    for (const char* sd : {"_l", "_r"}) {
      f.contours.push_back({std::string("brow") + sd, true,
                            lr({"brow_inner", "brow_inner_top", "brow_top", "brow_outer_top",
                                "brow_outer", "brow_lower_middle", "brow_lower_inner"},
                               sd)});
      f.contours.push_back(
          {std::string("eye") + sd, true,
           lr({"eye_inner_corner", "upper_lid_inner", "upper_lid_center", "upper_lid_outer",
               "eye_outer_corner", "lower_lid_outer", "lower_lid_center", "lower_lid_inner"},
              sd)});
      f.contours.push_back({std::string("ear_front") + sd, false,
                            lr({"ear_top", "ear_outermost", "ear_lobe_bottom"}, sd)});
      f.contours.push_back({std::string("neck") + sd, false, lr({"neck_top", "neck_bottom"}, sd)});
      f.contours.push_back(
          {std::string("eye_points") + sd, false, lr({"pupil", "upper_crease"}, sd)});
      f.contours.push_back(
          {std::string("cheek_points") + sd, false, lr({"cheek_center", "cheekbone"}, sd)});
    }
    f.contours.push_back({"lips_outer",
                          true,
                          {"lip_corner_r", "lip_upper_side_r", "cupid_bow_r", "lip_upper_mid",
                           "cupid_bow_l", "lip_upper_side_l", "lip_corner_l", "lip_lower_side_l",
                           "lip_lower_mid", "lip_lower_side_r"}});
    f.contours.push_back({"lips_inner",
                          true,
                          {"lip_inner_corner_r", "lip_inner_upper_side_r", "lip_inner_upper_mid",
                           "lip_inner_upper_side_l", "lip_inner_corner_l", "lip_inner_lower_side_l",
                           "lip_inner_lower_mid", "lip_inner_lower_side_r"}});
    f.contours.push_back(
        {"nose",
         false,
         {"nose_bridge_upper_r", "nose_bridge_lower_r", "nose_wing_r", "alar_base_r",
          "nostril_bottom_r", "subnasale", "nostril_bottom_l", "alar_base_l", "nose_wing_l",
          "nose_bridge_lower_l", "nose_bridge_upper_l"}});
    f.contours.push_back({"midline_points", false, {"nasion", "nose_tip", "chin_boss"}});

    Wireframe& sd = h->side;
    sd.view = "side";
    sd.contours.push_back(
        {"profile",
         false,
         {"head_top", "crown_front", "hairline_mid", "forehead_mid", "glabella", "nasion",
          "nose_bridge_middle", "nose_tip", "columella", "subnasale", "lip_upper_mid",
          "lip_inner_upper_mid", "lip_lower_mid", "labiomental_fold", "chin_boss", "chin_bottom",
          "submental", "chin_neck", "throat_base"}});
    sd.contours.push_back({"back_of_head",
                           false,
                           {"head_top", "crown_back", "back_upper", "back_middle", "back_of_skull",
                            "occiput_lower", "above_nape", "nape_top", "nape_bottom"}});
    // The side photo shows the subject's left: its contours use the "_l" points.
    sd.contours.push_back({"ear", true,
                           lr({"ear_top", "helix_upper_back", "ear_back", "helix_lower_back",
                               "ear_lobe_bottom", "ear_attach_lower", "tragus", "ear_attach_upper"},
                              "_l")});
    sd.contours.push_back({"ear_points", false, lr({"ear_canal", "ear_outermost"}, "_l")});
    sd.contours.push_back({"side_hairline", false,
                           lr({"side_hair_temple", "sideburn_bottom", "hair_above_ear",
                               "hair_behind_ear_upper", "hair_behind_ear_lower"},
                              "_l")});
    sd.contours.push_back({"face_points",
                           false,
                           {"brow_top_l", "brow_outer_l", "upper_lid_center_l",
                            "eye_outer_corner_l", "nose_wing_l", "lip_corner_l"}});
  }

  // -------------------------------------------------------------------------------- MPAs
  bool LowerFace(int v) const {  // below the mouth line (lower lip side)
    const int r = s_.row_of[v];
    return r > s_.mouth_row || (r == s_.mouth_row && s_.lower_copy[v]);
  }
  bool UpperFace(int v) const {
    const int r = s_.row_of[v];
    return r >= 0 && (r < s_.mouth_row || (r == s_.mouth_row && !s_.lower_copy[v]));
  }
  bool MouthCorner(int v) const {
    return s_.row_of[v] == s_.mouth_row &&
           (s_.col_of[v] == s_.mouth_cols[0] || s_.col_of[v] == s_.mouth_cols[1]);
  }

  Mpa Displace(const std::string& name, const std::string& description, double lo, double hi,
               const std::string& driver, const std::function<Eigen::Vector3d(int)>& field) const {
    Mpa m;
    m.name = name;
    m.description = description;
    m.min = lo;
    m.max = hi;
    m.kind = "displace";
    m.driver = driver;
    for (int v = 0; v < a_.skin_vertices; ++v) {
      const Eigen::Vector3d d = field(v);
      if (d.norm() < 0.02) continue;
      m.vertices.push_back(v);
      m.displacements.push_back(d);
    }
    return m;
  }
  static double G(const Eigen::Vector3d& p, const Eigen::Vector3d& c, double sx, double sy,
                  double sz) {
    const Eigen::Vector3d d = (p - c).cwiseQuotient(Eigen::Vector3d(sx, sy, sz));
    return std::exp(-0.5 * d.squaredNorm());
  }
  Eigen::Vector3d At(const GenericHead& h, const std::string& name) const {
    return h.PointPosition(h.FindPoint(name));
  }

  void BuildMpas(GenericHead* h) const {
    const Eigen::MatrixXd N = ComputeVertexNormals(m_.V, m_.F);
    auto front = [&](int v) { return P(v).z() > 30.0; };
    std::vector<Mpa>& out = h->mpas;
    for (int sgn : {1, -1}) {
      const std::string sd = sgn > 0 ? "_l" : "_r";
      const Eigen::Vector3d corner = At(*h, "lip_corner" + sd);
      out.push_back(Displace("raise_cornerlip" + sd, "lip corner up (smile); negative lowers it",
                             -1, 1, "lip_corner" + sd, [&, corner, sgn](int v) -> Eigen::Vector3d {
                               if (!front(v)) return Eigen::Vector3d::Zero();
                               const double w = G(P(v), corner, 11, 11, 14);
                               return w * Eigen::Vector3d(1.5 * sgn, 7.0, -1.5);
                             }));
      out.push_back(Displace("stretch_cornerlip" + sd,
                             "lip corner outward (wider mouth); negative narrows", -1, 1,
                             "lip_corner" + sd, [&, corner, sgn](int v) -> Eigen::Vector3d {
                               if (!front(v)) return Eigen::Vector3d::Zero();
                               const double w = G(P(v), corner, 12, 10, 14);
                               return w * Eigen::Vector3d(7.0 * sgn, 0.5, -3.5);
                             }));
      const Eigen::Vector3d cheek = At(*h, "cheek_center" + sd);
      out.push_back(Displace("puff_cheek" + sd, "cheek blown out", 0, 1, "cheek_center" + sd,
                             [&, cheek, sgn](int v) -> Eigen::Vector3d {
                               if (!front(v) || P(v).x() * sgn < 8) return Eigen::Vector3d::Zero();
                               const double w = G(P(v), cheek, 15, 15, 20);
                               return 8.0 * w * N.row(v).transpose();
                             }));
      const Eigen::Vector3d inner = At(*h, "brow_inner" + sd), outer = At(*h, "brow_outer" + sd);
      out.push_back(Displace("raise_inner_brow" + sd, "inner eyebrow up; negative lowers it", -1, 1,
                             "brow_inner" + sd, [&, inner](int v) -> Eigen::Vector3d {
                               if (!front(v) || P(v).y() < kEyeY + 6)
                                 return Eigen::Vector3d::Zero();
                               const double up =
                                   P(v).y() > inner.y() ? 18.0 : 7.0;  // reaches into the forehead
                               return 6.0 * G(P(v), inner, 10, up, 20) * Eigen::Vector3d(0, 1, 0);
                             }));
      out.push_back(Displace("raise_outer_brow" + sd, "outer eyebrow up; negative lowers it", -1, 1,
                             "brow_outer" + sd, [&, outer](int v) -> Eigen::Vector3d {
                               if (!front(v) || P(v).y() < kEyeY + 6)
                                 return Eigen::Vector3d::Zero();
                               const double up = P(v).y() > outer.y() ? 18.0 : 7.0;
                               return 6.0 * G(P(v), outer, 10, up, 20) * Eigen::Vector3d(0, 1, 0);
                             }));
    }
    const Eigen::Vector3d mouth = At(*h, "lip_inner_upper_mid");
    out.push_back(Displace("pucker_lips", "lips pushed forward and rounded", 0, 1, "lip_upper_mid",
                           [&](int v) -> Eigen::Vector3d {
                             if (!front(v)) return Eigen::Vector3d::Zero();
                             const double w = G(P(v), mouth, 20, 12, 30);
                             return w * Eigen::Vector3d(-0.35 * P(v).x(), 0, 7.0);
                           }));
    out.push_back(Displace("press_lips", "lips pressed together and thinned", 0, 1,
                           "lip_inner_upper_mid", [&](int v) -> Eigen::Vector3d {
                             if (!front(v)) return Eigen::Vector3d::Zero();
                             const double w = G(P(v), mouth, 22, 6, 30);
                             const double dir = MouthCorner(v) ? 0.0 : UpperFace(v) ? -1.0 : 1.0;
                             return w * Eigen::Vector3d(0, 1.5 * dir, -1.0);
                           }));
    out.push_back(Displace("raise_upper_lip", "upper lip up (sneer); negative lowers it", -1, 1,
                           "lip_inner_upper_mid", [&](int v) -> Eigen::Vector3d {
                             if (!front(v) || !UpperFace(v) || MouthCorner(v))
                               return Eigen::Vector3d::Zero();
                             return G(P(v), Eigen::Vector3d(0, -46, 100), 20, 7, 30) *
                                    Eigen::Vector3d(0, 4.5, 0.5);
                           }));
    out.push_back(Displace("lower_lower_lip", "lower lip down; negative raises it", -1, 1,
                           "lip_inner_lower_mid", [&](int v) -> Eigen::Vector3d {
                             if (!front(v) || !LowerFace(v) || MouthCorner(v))
                               return Eigen::Vector3d::Zero();
                             return G(P(v), Eigen::Vector3d(0, -57, 100), 20, 7, 30) *
                                    Eigen::Vector3d(0, -4.5, 0.5);
                           }));
    out.push_back(Displace("squeeze_brows", "inner brows pulled together and down (frown)", 0, 1,
                           "brow_inner_l", [&](int v) -> Eigen::Vector3d {
                             if (!front(v) || P(v).y() < kEyeY + 6) return Eigen::Vector3d::Zero();
                             const double wl = G(P(v), At(*h, "brow_inner_l"), 9, 9, 20);
                             const double wr = G(P(v), At(*h, "brow_inner_r"), 9, 9, 20);
                             return wl * Eigen::Vector3d(-4, -1.5, 0.5) +
                                    wr * Eigen::Vector3d(4, -1.5, 0.5);
                           }));
    out.push_back(Displace("wrinkle_nose", "nose wrinkled: alae and nose sides up", 0, 1,
                           "nose_wing_l", [&](int v) -> Eigen::Vector3d {
                             if (!front(v)) return Eigen::Vector3d::Zero();
                             const double w = G(P(v), Eigen::Vector3d(12, -18, 100), 8, 9, 30) +
                                              G(P(v), Eigen::Vector3d(-12, -18, 100), 8, 9, 30);
                             return std::min(w, 1.0) * Eigen::Vector3d(0, 2.5, -0.5);
                           }));

    // Rotations: the jaw about the temporomandibular axis, lids and eyeballs about their centres.
    {
      Mpa m;
      m.name = "open_jaw";
      m.description = "jaw rotates down about the temporomandibular axis";
      m.min = 0;
      m.max = 1;
      m.kind = "rotate";
      m.driver = "chin_bottom";
      MpaRotation r;
      r.pivot = {0, -8, 8};
      r.axis = {1, 0, 0};
      r.angle_degrees = 18;
      for (int v = 0; v < a_.skin_vertices; ++v) {
        const Eigen::Vector3d p = P(v);
        if (p.z() < -5 || s_.row_of[v] < 0) continue;
        double wy;
        if (MouthCorner(v))
          wy = 0.5;
        else if (LowerFace(v))
          wy = 1.0;
        else
          wy = Smoothstep(kStomionY + 1, kStomionY - 8, p.y());
        const double theta = std::abs(Theta(v)) * 180 / kPi;
        const double w = wy * Smoothstep(85, 45, theta) * Smoothstep(-135, -108, p.y()) *
                         Smoothstep(-5, 25, p.z());
        if (w < 0.01) continue;
        r.vertices.push_back(v);
        r.weights.push_back(w);
      }
      for (int v = a_.teeth_first[1]; v < a_.teeth_first[1] + a_.teeth_count[1]; ++v) {
        r.vertices.push_back(v);
        r.weights.push_back(1.0);
      }
      m.rotations.push_back(r);
      out.push_back(m);
    }
    for (int e = 0; e < 2; ++e) {
      const double sx = e == 0 ? 1.0 : -1.0;
      const std::string sd = e == 0 ? "_l" : "_r";
      const int a = e == 0 ? s_.eye_cols_l[0] : s_.MirrorCol(s_.eye_cols_l[1]);
      const int b = e == 0 ? s_.eye_cols_l[1] : s_.MirrorCol(s_.eye_cols_l[0]);
      const double inner = std::abs(P(s_.Vid(s_.eye_row, e == 0 ? a : b)).x());
      const double outer = std::abs(P(s_.Vid(s_.eye_row, e == 0 ? b : a)).x());
      for (int lid = 0; lid < 2; ++lid) {
        Mpa m;
        m.name = std::string(lid == 0 ? "close_upper_lid" : "close_lower_lid") + sd;
        m.description =
            lid == 0 ? "upper eyelid down over the eye (1 = closed)" : "lower eyelid up";
        m.min = 0;
        m.max = 1;
        m.kind = "rotate";
        m.driver = (lid == 0 ? "upper_lid_center" : "lower_lid_center") + sd;
        MpaRotation r;
        r.pivot = {sx * kEyeCenterX, kEyeY, kLidCenterZ};
        r.axis = {1, 0, 0};
        r.angle_degrees = lid == 0 ? 22.0 : -6.0;
        const std::vector<double> rows_w = lid == 0
                                               ? std::vector<double>{1.0, 0.75, 0.45, 0.2, 0.05}
                                               : std::vector<double>{1.0, 0.6, 0.3, 0.1};
        for (int c = a + 1; c < b; ++c) {
          const double u = (std::abs(P(s_.Vid(s_.eye_row, c)).x()) - inner) / (outer - inner);
          const double wc = std::pow(std::max(0.0, std::sin(kPi * u)), 0.35);
          for (size_t k = 0; k < rows_w.size(); ++k) {
            const int v = lid == 0 ? s_.Vid(s_.eye_row - static_cast<int>(k), c)
                                   : (k == 0 ? s_.VidBelow(s_.eye_row, c)
                                             : s_.Vid(s_.eye_row + static_cast<int>(k), c));
            r.vertices.push_back(v);
            r.weights.push_back(wc * rows_w[k]);
          }
        }
        m.rotations.push_back(r);
        out.push_back(m);
      }
    }
    struct Look {
      const char* name;
      const char* desc;
      Eigen::Vector3d axis;
      double angle;
    };
    const Look looks[] = {{"look_left", "both eyes turn to the subject's left", {0, 1, 0}, 30},
                          {"look_right", "both eyes turn to the subject's right", {0, 1, 0}, -30},
                          {"look_up", "both eyes turn up", {1, 0, 0}, -22},
                          {"look_down", "both eyes turn down", {1, 0, 0}, 22}};
    for (const auto& l : looks) {
      Mpa m;
      m.name = l.name;
      m.description = l.desc;
      m.min = 0;
      m.max = 1;
      m.kind = "rotate";
      m.driver = "pupil_l";
      for (int e = 0; e < 2; ++e) {
        MpaRotation r;
        r.pivot = {(e == 0 ? 1.0 : -1.0) * kEyeCenterX, kEyeY, kEyeballZ};
        r.axis = l.axis;
        r.angle_degrees = l.angle;
        for (int v = a_.eye_first[e]; v < a_.eye_first[e] + a_.eye_count[e]; ++v) {
          r.vertices.push_back(v);
          r.weights.push_back(1.0);
        }
        m.rotations.push_back(r);
      }
      out.push_back(m);
    }
  }

  void BuildFapMappings(GenericHead* h) const {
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

  void Fapu(GenericHead* h) const {
    auto p = [&](const char* n) { return At(*h, n); };
    h->fapu0["ES0"] = p("pupil_l").x() - p("pupil_r").x();
    h->fapu0["IRISD0"] = p("upper_lid_center_l").y() - p("lower_lid_center_l").y();
    h->fapu0["ENS0"] = p("pupil_l").y() - p("subnasale").y();
    h->fapu0["MNS0"] = p("subnasale").y() - p("lip_inner_upper_mid").y();
    h->fapu0["MW0"] = p("lip_corner_l").x() - p("lip_corner_r").x();
  }

  std::vector<FeaturePoint> points_;

 private:
  Assembly& a_;
  const Skin& s_;
  const Mesh& m_;
};

}  // namespace
}  // namespace headclone

int main(int argc, char** argv) {
  using namespace headclone;
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_generic_head OUTPUT_FOLDER\n");
    return 2;
  }
  const std::string out = argv[1];
  std::filesystem::create_directories(out);
  Assembly a = Assemble();
  GenericHead head;
  head.mesh = a.mesh;
  Tables t(a);
  t.BuildPoints();
  head.points = t.points_;
  t.BuildWireframes(&head);
  t.Fapu(&head);
  t.BuildMpas(&head);
  t.BuildFapMappings(&head);
  MeshWriteOptions wo;
  wo.generator = "headclone make_generic_head (generated; do not edit by hand)";
  Status s = WriteMesh((std::filesystem::path(out) / kGenericMeshFile).string(), a.mesh, wo);
  if (s.ok()) s = WriteGenericHeadTables(out, head);
  if (!s.ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    return 5;
  }
  std::printf("generic head: %d vertices (%d skin), %d triangles, %zu feature points, %zu MPAs\n",
              a.mesh.num_vertices(), a.skin_vertices, a.mesh.num_faces(), head.points.size(),
              head.mpas.size());
  return 0;
}
