// Sibson coordinates through CGAL's 3D Delaunay triangulation: the only file that includes it
// (its headers cost ~20 s and ~1 GB of compiler memory per translation unit).
#include "deform/dirichlet_ffd.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/natural_neighbor_coordinates_3.h>

#include <chrono>
#include <cmath>
#include <random>

namespace headclone {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_3<int, Kernel>;
using CellBase = CGAL::Delaunay_triangulation_cell_base_3<Kernel>;
using Tds = CGAL::Triangulation_data_structure_3<VertexBase, CellBase>;
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel, Tds>;
using Point = Kernel::Point_3;
}  // namespace

Status DirichletFfdOptions::Check() const {
  if (!(box_margin > 0.01 && box_margin < 10)) {
    return Status::InvalidArgument("DFFD box_margin must be in (0.01, 10)");
  }
  if (!(jitter >= 0 && jitter < 1e-2))
    return Status::InvalidArgument("DFFD jitter must be in [0, 0.01)");
  return Status::Ok();
}

Status DirichletFfd::Precompute(const Eigen::MatrixXd& controls, const Eigen::MatrixXd& points,
                                const std::vector<int>& bound, const DirichletFfdOptions& options,
                                DirichletFfd* ffd, DirichletFfdSummary* summary) {
  const auto t0 = std::chrono::steady_clock::now();
  Status s = options.Check();
  if (!s.ok()) return s;
  const int nc = static_cast<int>(controls.rows()), np = static_cast<int>(points.rows());
  if (nc < 4 || controls.cols() != 3 || points.cols() != 3) {
    return Status::InvalidArgument(
        "DFFD needs at least 4 control points (#C by 3) and #P by 3 points");
  }
  if (!controls.allFinite() || !points.allFinite()) {
    return Status::InvalidArgument("DFFD control points or points are not finite");
  }
  if (!bound.empty() && static_cast<int>(bound.size()) != np) {
    return Status::InvalidArgument("DFFD bound list must have one entry per point");
  }
  for (int b : bound) {
    if (b >= nc) return Status::InvalidArgument("DFFD bound list names a missing control point");
  }

  // The box: 3 x 3 x 3 points around everything.
  Eigen::Vector3d lo = controls.colwise().minCoeff().transpose(),
                  hi = controls.colwise().maxCoeff().transpose();
  if (np > 0) {
    lo = lo.cwiseMin(points.colwise().minCoeff().transpose());
    hi = hi.cwiseMax(points.colwise().maxCoeff().transpose());
  }
  const Eigen::Vector3d size = (hi - lo).cwiseMax(1e-9);
  const Eigen::Vector3d blo = lo - options.box_margin * size, bhi = hi + options.box_margin * size;
  const int nb = options.box_centre ? 27 : 26;
  Eigen::MatrixXd box(nb, 3);
  for (int i = 0, k = 0; i < 27; ++i) {
    if (i == 13 && !options.box_centre) continue;  // lattice index 13 is the centre
    const int a = i % 3, b = (i / 3) % 3, c = i / 9;
    const Eigen::Vector3d t(a * 0.5, b * 0.5, c * 0.5);
    box.row(k++) = (blo + t.cwiseProduct(bhi - blo)).transpose();
  }

  // Triangulate jittered controls + box points (info = node index).
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double jitter = options.jitter * size.norm();
  std::vector<std::pair<Point, int>> nodes;
  nodes.reserve(nc + nb);
  for (int j = 0; j < nc; ++j) {
    nodes.emplace_back(Point(controls(j, 0) + jitter * u(rng), controls(j, 1) + jitter * u(rng),
                             controls(j, 2) + jitter * u(rng)),
                       j);
  }
  for (int i = 0; i < nb; ++i) nodes.emplace_back(Point(box(i, 0), box(i, 1), box(i, 2)), nc + i);
  Delaunay dt(nodes.begin(), nodes.end());
  if (dt.dimension() != 3)
    return Status::ProcessingError("DFFD control points are degenerate (flat)");
  if (static_cast<int>(dt.number_of_vertices()) != nc + nb) {
    return Status::InvalidArgument("DFFD control points coincide (" +
                                   std::to_string(nc + nb - dt.number_of_vertices()) +
                                   " duplicates)");
  }

  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<size_t>(np) * 16);
  std::vector<std::pair<Delaunay::Vertex_handle, Kernel::FT>> coords;
  int bound_count = 0;
  Delaunay::Cell_handle hint;
  for (int i = 0; i < np; ++i) {
    if (!bound.empty() && bound[i] >= 0) {
      triplets.emplace_back(i, bound[i], 1.0);
      ++bound_count;
      continue;
    }
    coords.clear();
    Kernel::FT norm = 0;
    const Point q(points(i, 0), points(i, 1), points(i, 2));
    const auto result =
        CGAL::sibson_natural_neighbor_coordinates_3(dt, q, std::back_inserter(coords), norm, hint);
    if (!result.third || !(norm > 0)) {
      return Status::ProcessingError("DFFD point " + std::to_string(i) +
                                     " lies outside the control hull");
    }
    for (const auto& [v, w] : coords) triplets.emplace_back(i, v->info(), w / norm);
    hint = dt.locate(q, hint);  // consecutive points are near each other: a good start for the next
  }
  ffd->weights_.resize(np, nc + nb);
  ffd->weights_.setFromTriplets(triplets.begin(), triplets.end());
  ffd->weights_.makeCompressed();
  ffd->points_ = points;
  ffd->box_ = box;
  ffd->num_controls_ = nc;
  if (summary) {
    summary->controls = nc;
    summary->box_points = nb;
    summary->points = np;
    summary->bound_points = bound_count;
    summary->mean_neighbours =
        np > bound_count ? double(triplets.size() - bound_count) / (np - bound_count) : 0;
    summary->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return Status::Ok();
}

Eigen::MatrixXd DirichletFfd::Apply(const Eigen::MatrixXd& control_displacements,
                                    const Eigen::MatrixXd* box_displacements) const {
  HEADCLONE_CHECK(
      control_displacements.rows() == num_controls_ && control_displacements.cols() == 3,
      "DFFD displacements must be #C by 3");
  const int nb = static_cast<int>(box_.rows());
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(num_controls_ + nb, 3);
  d.topRows(num_controls_) = control_displacements;
  if (box_displacements) {
    HEADCLONE_CHECK(box_displacements->rows() == nb && box_displacements->cols() == 3,
                    "DFFD box displacements must be #box by 3");
    d.bottomRows(nb) = *box_displacements;
  }
  return points_ + weights_ * d;
}

}  // namespace headclone
