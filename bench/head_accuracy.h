#pragma once
// Shared by the benchmarks: how far a real scan is from a head of the generic topology, and peak
// memory.
//
// Protocol (the photo benchmark's, issue #4): an initial similarity head -> scan from marks
// (feature points of the head and where they are on the scan), then a similarity ICP of the
// scan's face points (within 95 mm of the nose tip) against the head's skin, hair and eyes.
// Reported: scan-to-head distances, face median and p90 and whole-head median (scan points within
// 130 mm of the nose tip), in mm and in outer eye-corner units (91 mm).

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/generic_head.h"
#include "pipeline/photo_pipeline.h"

namespace headclone {

struct AccuracyOptions {
  int icp_iterations = 25;
  /// Head -> scan transform to start from instead of the marks' similarity (4x4), or empty.
  Eigen::Matrix4d start = Eigen::Matrix4d::Zero();
};

nlohmann::json HeadAccuracy(const GenericHead& head, const Eigen::MatrixXd& positions,
                            const Mesh& scan, const std::vector<Eigen::Vector3d>& scan_marks,
                            const std::vector<int>& head_marks, const Eigen::Vector3d& scan_nose,
                            double mm_per_unit, const AccuracyOptions& options = {});

/// Texture fidelity (issue #5's protocol): the textured head re-rendered unlit with the cameras
/// of its photos (RerenderInPhotoView) against those photos, over the face: skin facing the
/// camera, between the hairline and the chin, across the cheekbones (front) or from the nose tip
/// back to the tragus (side); for a scan's views, where the scan covers them.
/// {"front": {psnr_db, ssim, pixels}, "side": {...}}.
Status TextureFidelity(OffscreenRenderer* renderer, const GenericHead& head, const PhotoHead& r,
                       nlohmann::json* out);

/// VmHWM of this process in MB.
double PeakMemoryMb();

}  // namespace headclone
