#pragma once
// The photos' frames as their pixels see the head. A view's frame is built from raw detections
// (the front: dlib's midline and chin row; the side: the profile marks), and the calibration
// corrects every detected point for what the detectors read on the generic head's own photos,
// so the points are right in the frame's millimetres; but the frame's own mapping back to pixels
// keeps the detectors' common error. On the generic head's own studio photos at 1024 pixels the
// head seen through its front frame sits about 8 px left of and 7 px above where the photo shows
// it. Wherever the head is mapped back into a photo (the texture's look-ups, PhotoCamera, the
// silhouettes) the frame is corrected by what the calibration measured there.

#include <vector>

#include <Eigen/Core>

#include "normalize/photo_normalize.h"

namespace headclone {

/// Where the frame's millimetres m truly are: m + scale * m + offset_mm (front (x, y), side
/// (z, y)).
struct FrameCorrection {
  double scale = 0;
  Eigen::Vector2d offset_mm = Eigen::Vector2d::Zero();
  bool operator==(const FrameCorrection& o) const {
    return scale == o.scale && offset_mm == o.offset_mm;
  }
};

/// `frame` with its pixels moved so that ToPixel(m) is the old ToPixel(m + scale m + offset).
ViewFrame PixelFrame(const ViewFrame& frame, const FrameCorrection& correction);

/// Least squares over the points: `seen[i]` (the frame's millimetres of the pixel where a known
/// camera saw point i) against `model[i]` (its true position in the frame's coordinates).
/// Fewer than 3 points: no correction.
FrameCorrection FitFrameCorrection(const std::vector<Eigen::Vector2d>& model,
                                   const std::vector<Eigen::Vector2d>& seen);

}  // namespace headclone
