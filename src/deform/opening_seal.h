#pragma once
// Closed eyes and mouths closed. When the fitted feature points put an eye's upper lid on its
// lower lid (a closed eye in the photo, or lid points an operator dragged together), or the
// inner lips together or across each other (dlib's inner lip points of a closed mouth, moved by
// the detection's calibration, often cross by a millimetre), the DFFD brings those points
// together but leaves the margins between them apart or folded, and slivers of the eyeball or
// the teeth show. Each opening's margins are boundary chains of the skin: the upper one through
// the upper centre point, the lower one through the lower centre point, between the two corner
// points. For a closed opening every upper margin vertex is laid just past the lower margin at
// the same place along it (by the generic head's x), and the upper skin near the margin follows
// with a smooth falloff.

#include <string>
#include <vector>

#include "core/generic_head.h"

namespace headclone {

/// One opening of the skin, by its feature points.
struct OpeningPoints {
  std::string corner_a, corner_b, upper_centre, lower_centre;
  /// Closed when the fitted upper centre lies less than this fraction of the corners' distance
  /// above the lower centre (or below it).
  double closed_gap = 0;
};

/// The eyes (closed under a tenth of the eye's width: an open eye's lids are a third of it
/// apart, a narrowed eye's a sixth) and the mouth (closed when its inner lip points cross: the
/// generic head's own closed lips are 0.4 mm apart and stay as they are).
std::vector<OpeningPoints> HeadOpenings();

class OpeningSeal {
 public:
  /// `head`: the generic head (its skin part and the openings' points); openings whose points or
  /// margins it does not have are left out.
  static OpeningSeal Create(const GenericHead& head, const std::vector<OpeningPoints>& openings);
  /// `points`: the fitted feature positions (#points by 3) that made `V`; closes the openings
  /// they close. Returns how many it closed.
  int Apply(const Eigen::MatrixXd& points, Eigen::MatrixXd* V) const;

 private:
  struct Opening {
    OpeningPoints names;
    int a = -1, b = -1, upper_centre = -1, lower_centre = -1;  // feature points
    std::vector<int> upper;                                    // upper margin vertices
    // The lower margin from corner a to corner b (corner vertices at its ends), and where each
    // upper vertex lies along it: segment k and the fraction t toward vertex k + 1.
    std::vector<int> lower;
    std::vector<int> segment;
    std::vector<double> fraction;
    // Upper skin near the margin: vertex, its nearest upper margin vertex (index into `upper`)
    // and the weight of that vertex's move.
    std::vector<int> skin, nearest;
    std::vector<double> weight;
  };
  std::vector<Opening> openings_;
};

}  // namespace headclone
