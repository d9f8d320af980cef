#pragma once
// The paper's fine fit (2.3.2, step 5): feature points within a tolerance of the scan are kept,
// triangulated (Delaunay in the front projection), and the skin vertices inside the
// larger-than-average triangles are moved onto the scan along the axis the triangle's normal
// picks, by the inverse-squared-distance rule over the scan vertices near them. The kept feature
// vertices take their scan positions.

#include "core/generic_head.h"
#include "rangefit/range_fit.h"
#include "rangefit/scan_index.h"
#include "rangefit/scan_topology.h"

namespace headclone {

/// `scan` and `coarse` (the DFFD's vertices) in the head's space; *V (starting as `coarse`)
/// takes the moved vertices. `neighbours`: n of the inverse-squared-distance rule. Fills the
/// summary's reliable_points and fine_* figures.
void FineFit(const GenericHead& head, const ScanTopology& topology, const SurfaceIndex& scan,
             const Eigen::MatrixXd& coarse, const FineFitOptions& options, int neighbours,
             Eigen::MatrixXd* V, ScanFitSummary* summary);

}  // namespace headclone
