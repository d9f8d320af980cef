#pragma once
// The scan's orientation (step 1): tried in its own axes first (y up, face toward +z); when no
// frontal face is found there, in each of the 23 other axis-aligned orientations, keeping the one
// where the face detector is surest; and which way its faces wind.

#include <Eigen/Core>

#include "pipeline/photo_pipeline.h"
#include "rangefit/range_fit.h"
#include "rangefit/scan_views.h"

namespace headclone {

/// `m` turned by R about the point `about` (normals dropped).
Mesh RotatedAbout(const Mesh& m, const Eigen::Matrix3d& R, const Eigen::Vector3d& about);

/// The orientation in which `pipeline`'s face detector finds a face in a front view of `scan`
/// (turned about its bounding box's centre): *R, and in *views the probe camera, the face's box
/// in it and the winding. The scan's own axes win when they show a face; the other 23 are tried
/// only then, and with options.find_orientation. Sets summary->orientation_searched and
/// face_confidence. Fails when no orientation shows a face.
Status FindScanOrientation(const PhotoPipeline& pipeline, const Mesh& scan,
                           const ScanViewOptions& options, Eigen::Matrix3d* R, ScanViews* views,
                           ScanFitSummary* summary);

}  // namespace headclone
