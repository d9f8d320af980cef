#pragma once
// How far a real scan is from a head of the generic topology (the benchmarks' accuracy protocol,
// issue #4; photo_bench and scan_bench).
//
// Protocol: an initial similarity head -> scan from marks (feature points of the head and where
// they are on the scan), then a similarity ICP of the scan's face points (within 95 mm of the
// nose tip) against the head's skin, hair and eyes. Reported: scan-to-head distances, face median
// and p90 and whole-head median (scan points within 130 mm of the nose tip), in mm and in outer
// eye-corner units (91 mm).

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/generic_head.h"

namespace headclone {

struct AccuracyOptions {
  int icp_iterations = 25;
  /// Head -> scan transform to start from instead of the marks' similarity (4x4), or empty.
  Eigen::Matrix4d start = Eigen::Matrix4d::Zero();
};

/// `positions`: #V by 3, the head (head.mesh's topology); `scan_marks[i]` is where feature point
/// `head_marks[i]` lies on `scan`; `mm_per_unit` the scan's scale. Null when the scan has fewer
/// than 100 points near `scan_nose` or the head's surface cannot be indexed.
nlohmann::json HeadAccuracy(const GenericHead& head, const Eigen::MatrixXd& positions,
                            const Mesh& scan, const std::vector<Eigen::Vector3d>& scan_marks,
                            const std::vector<int>& head_marks, const Eigen::Vector3d& scan_nose,
                            double mm_per_unit, const AccuracyOptions& options = {});

}  // namespace headclone
