#pragma once
// The hatching structure of a CrossSketch drawing (Andre, Saito, Nakajima 2007, seed 001,
// sections 5 and 6), in the drawing's plane: the strokes sorted into two groups of hatching lines
// (5.2: a stroke that crosses a stroke of one group belongs to the other; one that crosses none
// to the group of its most similar stroke, by the Hausdorff distance under translation of 5.4),
// each group's first stroke its backbone, strokes extended by their end curvature until they
// meet the other group's backbone (6.1), short correction strokes spliced into the interpolated
// line they redraw (6.3), and the ribs: hatching lines interpolated between a group's strokes
// along the other backbone by their series of angles, the outer ones translated copies of the
// last stroke (6.2). Plain 2D geometry (pixels); editor/cross_sketch.h gives it depth.

#include <Eigen/Core>
#include <vector>

namespace headclone {

/// A polyline by arc length.
struct Polyline2 {
  std::vector<Eigen::Vector2d> p;
  std::vector<double> s;  ///< arc length at each point
  Polyline2() = default;
  explicit Polyline2(std::vector<Eigen::Vector2d> points);
  double length() const { return s.empty() ? 0 : s.back(); }
  Eigen::Vector2d At(double t) const;  ///< the point at arc length t (clamped)
  /// The unit direction at arc length t: the chord from t - h to t + h (shifted to fit).
  Eigen::Vector2d Tangent(double t, double h = 2) const;
  /// The unit direction of the line fitted (least squares) to the points within h of arc length
  /// of t, oriented along the polyline: a drawn direction, robust to the hand's jitter.
  Eigen::Vector2d FittedTangent(double t, double h) const;
};

/// Where two polylines first cross (the arc lengths along each), false when they do not.
bool FirstCrossing(const Polyline2& a, const Polyline2& b, double* sa, double* sb);

/// The similarity of 5.4: min over translations t of max over a of min over b of |a + t - b|,
/// the strokes resampled at 32 points (a pattern search from the centroids' offset).
double TranslatedHausdorff(const Polyline2& a, const Polyline2& b);

/// A stroke extended at both ends by `length` pixels (6.1): one-pixel segments that keep the
/// mean curvature of the stroke's last 8 pixels (or the last one's, when smaller), decreasing
/// by 3 % a segment toward a straight line.
Polyline2 ExtendStroke(const Polyline2& stroke, double length);

/// A hatching line with the place where it crosses the other group's backbone.
struct HatchLine {
  Polyline2 line;
  double at = 0;    ///< arc length along the other group's backbone
  double root = 0;  ///< arc length along this line of that crossing
};

struct Hatching {
  /// Each group's hatching strokes (their first, group[g][0], the backbone), sorted by `at` but
  /// for the backbone, which stays first.
  std::vector<HatchLine> group[2];
  /// Per input stroke: its group (0, 1; -1: too short to use) and whether it was a correction. A
  /// stroke that does not meet the other backbone even extended keeps its group but is not among
  /// `group`'s lines.
  std::vector<int> stroke_group;
  std::vector<bool> correction;
  bool crossed = false;  ///< the two backbones cross (else there is no structure yet)
  Eigen::Vector2d crossing = Eigen::Vector2d::Zero();
};

struct HatchingParams {
  double correction_ratio = 0.3;   ///< shorter than this times the group's mean: a correction
  double similarity_ratio = 0.25;  ///< Hausdorff under this times the stroke's length: similar
  double extend_px = 0;            ///< how far a stroke may be extended to meet the backbone
};

/// Sorts the strokes (pixels, in drawing order) into the hatching structure.
Hatching BuildHatching(const std::vector<std::vector<Eigen::Vector2d>>& strokes,
                       const HatchingParams& params);

/// The ribs of group g along the other backbone, every `spacing` pixels of it (6.2); each one's
/// `at` is its place along the backbone and `root` its point there.
std::vector<HatchLine> Ribs(const Hatching& h, int g, double spacing);

}  // namespace headclone
