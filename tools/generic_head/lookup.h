#pragma once
// Vertex queries on the assembled head that the feature points (feature_points.h) and the MPAs
// (animation.h) are bound with: nearest skin vertex in a view, silhouette vertices, grid lines,
// columns inside the eye and mouth slits, ear positions, and which side of the mouth line a
// vertex lies on. Positions are the mesh's (midline snapped to x = 0).

#include <Eigen/Core>

#include "assembly.h"

namespace headclone::head_builder {

class HeadLookup {
 public:
  explicit HeadLookup(const Assembly& a) : a_(a), s_(a.skin), m_(a.mesh) {}

  const Assembly& assembly() const { return a_; }
  const Skin& skin() const { return s_; }

  Eigen::Vector3d P(int v) const { return m_.V.row(v).transpose(); }
  /// Polar angle (radians) of a skin vertex's column; 0 for the pole.
  double Theta(int v) const { return s_.col_of[v] < 0 ? 0.0 : s_.cols[s_.col_of[v]]; }
  int Col0() const { return s_.ColAt(0.0); }
  int ColBack() const { return s_.C - 1; }

  /// Nearest skin vertex to (x, y) in the front view among columns with theta in [lo, hi] degrees.
  int NearestFront(double x, double y, double lo = 0, double hi = 80) const;
  /// Nearest skin vertex to (z, y) in the side view among columns with theta in [lo, hi] degrees.
  int NearestSide(double z, double y, double lo, double hi) const;
  /// Widest vertex (max x) of the row nearest y among columns with theta in (0, hi] degrees.
  int SilhouetteFront(double y, double hi) const;
  /// Vertex of the front (back) midline column on the row nearest y.
  int Midline(double y) const { return s_.Vid(s_.RowAt(y), Col0()); }
  int BackLine(double y) const { return s_.Vid(s_.RowAt(y), ColBack()); }
  /// Column inside the left eye at fraction u from the inner corner.
  int EyeCol(double u) const;
  /// Column of the mouth row, from the midline to the left corner, nearest x.
  int MouthColX(double x) const;
  /// The left ear's skin vertex nearest an ear-local polar position (relief.h, EarFrame).
  int EarVertex(double ear_angle_deg, double rho) const;

  /// Below the mouth line (lower lip side).
  bool LowerFace(int v) const {
    const int r = s_.row_of[v];
    return r > s_.mouth_row || (r == s_.mouth_row && s_.lower_copy[v]);
  }
  /// Above the mouth line (upper lip side; the pole excluded).
  bool UpperFace(int v) const {
    const int r = s_.row_of[v];
    return r >= 0 && (r < s_.mouth_row || (r == s_.mouth_row && !s_.lower_copy[v]));
  }
  /// One of the two mouth corners.
  bool MouthCorner(int v) const {
    return s_.row_of[v] == s_.mouth_row &&
           (s_.col_of[v] == s_.mouth_cols[0] || s_.col_of[v] == s_.mouth_cols[1]);
  }

 private:
  const Assembly& a_;
  const Skin& s_;
  const Mesh& m_;
};

}  // namespace headclone::head_builder
