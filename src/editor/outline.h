#pragma once
// Closed outlines drawn in a photo (a relief's region, an inflation's silhouette): inside, the
// distance to the border, the area.

#include <Eigen/Core>
#include <vector>

namespace headclone {

/// Whether `px` lies inside the closed outline (even-odd rule).
bool InsidePolygon(const std::vector<Eigen::Vector2d>& outline, const Eigen::Vector2d& px);
/// The distance from `q` to the closed outline's border.
double DistanceToOutline(const std::vector<Eigen::Vector2d>& outline, const Eigen::Vector2d& q);
/// The area the closed outline encloses.
double PolygonArea(const std::vector<Eigen::Vector2d>& outline);

}  // namespace headclone
