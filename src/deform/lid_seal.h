#pragma once
// Closed eyes closed. When the fitted feature points put an eye's upper lid on its lower lid (a
// closed eye in the photo, or lid points an operator dragged together), the DFFD brings the lid
// points together but leaves the lid margins between them apart, and slivers of the eyeball
// show. Each eye's opening in the skin is one boundary loop; its upper and lower margins, from
// the inner to the outer corner, have as many vertices each on the generic head. For a closed
// eye every upper margin vertex is laid just past its lower partner, and the upper lid's skin near the
// margin follows with a smooth falloff.

#include <array>
#include <vector>

#include "core/generic_head.h"

namespace headclone {

/// An eye is closed when its fitted upper lid centre lies less than this fraction of the eye's
/// width (corner to corner) above its lower lid centre; an open eye's lids are a third of the
/// width apart, a narrowed eye's a sixth.
inline constexpr double kClosedLidGap = 0.1;

class LidSeal {
 public:
  /// `head`: the generic head (its skin part, and the eye corner and lid centre points).
  static LidSeal Create(const GenericHead& head);
  /// `points`: the fitted feature positions (#points by 3) that made `V`; closes the eyes
  /// whose lids they put together. Returns how many eyes it closed.
  int Apply(const Eigen::MatrixXd& points, Eigen::MatrixXd* V) const;

 private:
  struct Eye {
    int inner = -1, outer = -1, upper_centre = -1, lower_centre = -1;  // feature points
    std::vector<int> upper, lower;  // margin vertices, inner corner to outer, corners left out
    // Upper-lid skin near the margin: vertex, its nearest upper margin vertex (index into
    // `upper`) and the weight of that vertex's move.
    std::vector<int> skin, nearest;
    std::vector<double> weight;
  };
  std::vector<Eye> eyes_;
};

}  // namespace headclone
