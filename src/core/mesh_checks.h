#pragma once
// Topology and geometry checks of triangle meshes: manifoldness, orientation, boundary loops,
// self-intersections. Used by the generic-head tests and to validate scans.

#include <vector>

#include "core/mesh.h"

namespace headclone {

struct TopologyReport {
  int non_manifold_edges = 0;  ///< edges with more than two faces
  int inconsistent_edges = 0;  ///< interior edges whose two faces run it in the same direction
  int degenerate_faces = 0;    ///< faces with a repeated vertex
  std::vector<std::vector<int>> boundary_loops;  ///< each an ordered loop of vertex indices
  int components = 0;                            ///< connected components (by shared vertices)
  bool manifold() const { return non_manifold_edges == 0 && degenerate_faces == 0; }
  bool oriented() const { return inconsistent_edges == 0; }
};

/// Edge-based analysis of F (#F by 3); only faces listed in `faces` when it is non-empty.
TopologyReport AnalyzeTopology(const Eigen::MatrixXi& F, const std::vector<int>& faces = {});

/// Pairs of faces that intersect without sharing a vertex (up to `max_pairs`). A uniform grid
/// keeps it near-linear for meshes of a few thousand triangles.
std::vector<std::pair<int, int>> FindSelfIntersections(const Eigen::MatrixXd& V,
                                                       const Eigen::MatrixXi& F,
                                                       const std::vector<int>& faces = {},
                                                       int max_pairs = 100);

/// Signed volume enclosed by the faces (positive when they face outward); meaningful for closed
/// or nearly closed surfaces.
double SignedVolume(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                    const std::vector<int>& faces = {});

}  // namespace headclone
