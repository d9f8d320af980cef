#pragma once
// The refinement (step 6, beyond the paper): the skin drawn onto the scan surface by a
// regularized least-squares problem, a few rounds of closest points. Precompute-then-solve: the
// normal equations' pattern, their constant terms (Laplacian, holds) and the place of every
// per-round entry are prepared once with the fitter (PrepareSurfaceRefinement); each scan's
// rounds add their closest-point terms and solve (RefineSurface).

#include <Eigen/SparseCore>
#include <vector>

#include "core/mesh.h"
#include "rangefit/range_fit.h"
#include "rangefit/scan_index.h"
#include "rangefit/scan_topology.h"

namespace headclone {

struct SurfaceRefinementSystem {
  // The unknowns are the movable vertices' coordinates, interleaved (3 i + axis).
  std::vector<char> movable, pulled;  ///< skin and hair move; the skin the scan may pull
  std::vector<char> anchored;         ///< not pulled, held softly to the DFFD: hair, ears, back
  int pulled_count = 0;
  std::vector<int> unknown;    ///< per vertex: its index among the unknowns, or -1
  std::vector<int> fit_faces;  ///< faces of pulled vertices only (scan points pull on these)
  Eigen::MatrixXi Ffit;
  Eigen::SparseMatrix<double> H0;  ///< lower triangle: the Laplacian and hold terms, full pattern
  std::vector<int> diag_at;        ///< per unknown vertex, 3 x 3: index into H0's values, or -1
  std::vector<int> face_at;        ///< per fit face, 3 x 3 vertex pairs of 3 x 3: the same
};

/// The equations' constant part for the generic head `mesh` (smoothness and hold weights of
/// `options`).
SurfaceRefinementSystem PrepareSurfaceRefinement(const Mesh& mesh, const ScanTopology& topology,
                                                 const SurfaceRefinementOptions& options);

/// Rounds of closest points between the head (*V, starting there) and `scan` (in the head's
/// space; `oriented`: its winding is known, so normals agree signed). The Laplacian keeps
/// `coarse`'s local detail. Fills the summary's refine_* figures and refined_vertices.
void RefineSurface(const SurfaceRefinementSystem& system, const ScanTopology& topology,
                   const Eigen::MatrixXi& F, const SurfaceIndex& scan, bool oriented,
                   const Eigen::MatrixXd& coarse, const SurfaceRefinementOptions& options,
                   Eigen::MatrixXd* V, ScanFitSummary* summary);

}  // namespace headclone
