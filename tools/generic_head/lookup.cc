#include "lookup.h"

#include <cmath>

#include "head_math.h"
#include "relief.h"

namespace headclone::head_builder {

int HeadLookup::NearestFront(double x, double y, double lo, double hi) const {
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

int HeadLookup::NearestSide(double z, double y, double lo, double hi) const {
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

int HeadLookup::SilhouetteFront(double y, double hi) const {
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

int HeadLookup::EyeCol(double u) const {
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

int HeadLookup::MouthColX(double x) const {
  int best = Col0();
  for (int c = Col0(); c < s_.mouth_cols[1]; ++c)
    if (std::abs(P(s_.Vid(s_.mouth_row, c)).x() - x) <
        std::abs(P(s_.Vid(s_.mouth_row, best)).x() - x))
      best = c;
  return best;
}

int HeadLookup::EarVertex(double ear_angle_deg, double rho) const {
  const Eigen::Vector2d zy = kEar.AtAngle(ear_angle_deg, rho);
  return NearestSide(zy.x(), zy.y(), 70, 130);
}

}  // namespace headclone::head_builder
