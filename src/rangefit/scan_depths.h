#pragma once
// The feature points' depths from the scan (step 3, paper 2.2): each front point takes the
// inverse-squared-distance mean of the z of its n nearest scan vertices in the (x, y) plane,
// among the vertices the front view sees, unless the scan turns away from the view there
// (silhouette points). Side points the scan lacks (on its open boundary; on the back of the head
// when it has none) are dropped: the typical-face relation gives them.

#include <vector>

#include "core/generic_head.h"
#include "points/feature_points_3d.h"
#include "rangefit/range_fit.h"
#include "rangefit/scan_index.h"
#include "rangefit/scan_topology.h"
#include "rangefit/scan_views.h"

namespace headclone {

/// The scan as the depths see it: `scan` (oriented, normals set), its vertices in the photos'
/// frames (`in_frame`, `frame_per_scan_unit` frame units per scan unit), its surface index (the
/// scan's coordinates) and the views it was rendered in; `mm_per_pixel` of the front frame.
struct ScanInFrame {
  const Mesh& scan;
  const Eigen::MatrixXd& in_frame;
  double frame_per_scan_unit = 1;
  const SurfaceIndex& surface;
  const ScanViews& views;
  double mm_per_pixel = 1;
};

/// Changes the observations `obs` (indexed like head.points): front points get their depth
/// from the scan (as side observations), side points the scan lacks are dropped. Fills the
/// summary's front_depths, grazing_points, side_points_dropped, covers_back and open_scan.
void TakeDepthsFromScan(const GenericHead& head, const ScanTopology& topology,
                        const ScanInFrame& scan, const ScanDepthOptions& options,
                        std::vector<FeatureObservation>* obs, ScanFitSummary* summary);

}  // namespace headclone
