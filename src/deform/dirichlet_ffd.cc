// Sibson coordinates through CGAL's 3D Delaunay triangulation: the only file that includes it
// (its headers cost ~20 s and ~1 GB of compiler memory per translation unit).
#include "deform/dirichlet_ffd.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Random.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/natural_neighbor_coordinates_3.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <random>
#include <utility>
#include <vector>

namespace headclone {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_3<int, Kernel>;
using CellBase = CGAL::Delaunay_triangulation_cell_base_3<Kernel>;
using Tds = CGAL::Triangulation_data_structure_3<VertexBase, CellBase>;
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel, Tds>;
using Point = Kernel::Point_3;

// Sibson's coordinates of q, unnormalized, and their sum: the volume each natural neighbour's
// Voronoi cell gives up to q's (Watson's construction over the cells whose circumspheres hold q),
// as CGAL::sibson_natural_neighbor_coordinates_3 computes them. CGAL sums the pieces in the
// order of its cells' memory addresses, which differ from run to run when other threads
// allocate meanwhile (the last bits of the weights then differ); here the cells are visited in
// the order of their vertices' indices, so every run gives the same weights. False when q lies
// outside the hull. `hint` (where to start looking for q) becomes the cell that contains q: a
// good start for a point near it.
bool SibsonCoordinates(const Delaunay& dt, const Point& q, Delaunay::Cell_handle* hint,
                       std::vector<std::pair<int, double>>* coords, double* norm) {
  using Cell = Delaunay::Cell_handle;
  using Vertex = Delaunay::Vertex_handle;
  coords->clear();
  *norm = 0;
  Delaunay::Locate_type lt;
  int li, lj;
  const Cell located = dt.locate(q, lt, li, lj, *hint);
  *hint = located;
  if (lt == Delaunay::VERTEX) {
    coords->emplace_back(located->vertex(li)->info(), 1.0);
    *norm = 1;
    return true;
  }
  if (dt.is_infinite(located)) return false;
  std::vector<Cell> conflict;
  dt.find_conflicts(q, located, CGAL::Emptyset_iterator(), std::back_inserter(conflict));
  std::vector<std::pair<std::array<int, 4>, Cell>> cells;
  for (const Cell& c : conflict) {
    if (dt.is_infinite(c)) return false;
    std::array<int, 4> key;
    for (int k = 0; k < 4; ++k) key[k] = c->vertex(k)->info();
    std::sort(key.begin(), key.end());
    cells.emplace_back(key, c);
  }
  std::sort(cells.begin(), cells.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::sort(conflict.begin(), conflict.end());  // (membership only)
  auto in_conflict = [&](const Cell& c) {
    return std::binary_search(conflict.begin(), conflict.end(), c);
  };
  const auto volume = dt.geom_traits().compute_volume_3_object();
  std::map<int, double> coordinate;  // by vertex index
  for (const auto& [key, c1] : cells) {
    const Point C1 = dt.dual(c1);
    for (int i = 0; i < 4; ++i) {
      const Cell c2 = c1->neighbor(i);
      const bool inside = in_conflict(c2);
      if (inside && dt.is_infinite(c2)) return false;
      const Point C_1 = inside ? C1
                               : CGAL::construct_circumcenter<Delaunay>(Delaunay::Facet(c1, i), q,
                                                                        dt.geom_traits());
      const Point C2 = inside ? dt.dual(c2) : C1;
      for (int j = 1; j < 4; ++j) {
        const Vertex vP = c1->vertex((i + j) & 3);
        const Vertex vR = c1->vertex(dt.next_around_edge(i, (i + j) & 3));
        const Point mid_pq = CGAL::midpoint(vP->point(), q);
        const Point mid_pr = CGAL::midpoint(vP->point(), vR->point());
        double add;
        if (inside) {  // a facet inside the cavity
          add = volume(C2, C1, mid_pr, mid_pq);
        } else {  // a facet on its boundary: turn around the edge vR vP to the cavity's far side
          Cell c3 = c1;
          int next_index = dt.next_around_edge((i + j) & 3, i);
          Cell next = c3->neighbor(next_index);
          while (in_conflict(next)) {
            c3 = next;
            next_index = dt.next_around_edge(c3->index(vR), c3->index(vP));
            next = c3->neighbor(next_index);
          }
          if (dt.is_infinite(c3)) return false;
          const Point C3 = dt.dual(c3);
          const Point C_3 = CGAL::construct_circumcenter<Delaunay>(Delaunay::Facet(c3, next_index),
                                                                   q, dt.geom_traits());
          add = volume(C_1, C1, mid_pr, mid_pq);
          add -= volume(C_1, C_3, mid_pr, mid_pq);
          add += volume(C3, C_3, mid_pr, mid_pq);
        }
        coordinate[vP->info()] += add;
      }
    }
  }
  for (const auto& [v, w] : coordinate) {
    coords->emplace_back(v, w);
    *norm += w;
  }
  return true;
}

// The sizes and finiteness of Precompute's inputs, and that `bound` names controls.
Status CheckInputs(const Eigen::MatrixXd& controls, const Eigen::MatrixXd& points,
                   const std::vector<int>& bound) {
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
  return Status::Ok();
}

// The box: 3 x 3 x 3 points (#box by 3; 26 without the centre) around the controls and the
// points, box_margin of their bounding box larger on every side. `diagonal`: the length of that
// bounding box's diagonal.
Eigen::MatrixXd BoxPoints(const Eigen::MatrixXd& controls, const Eigen::MatrixXd& points,
                          const DirichletFfdOptions& options, double* diagonal) {
  Eigen::Vector3d lo = controls.colwise().minCoeff().transpose(),
                  hi = controls.colwise().maxCoeff().transpose();
  if (points.rows() > 0) {
    lo = lo.cwiseMin(points.colwise().minCoeff().transpose());
    hi = hi.cwiseMax(points.colwise().maxCoeff().transpose());
  }
  const Eigen::Vector3d size = (hi - lo).cwiseMax(1e-9);
  *diagonal = size.norm();
  const Eigen::Vector3d blo = lo - options.box_margin * size, bhi = hi + options.box_margin * size;
  Eigen::MatrixXd box(options.box_centre ? 27 : 26, 3);
  for (int i = 0, k = 0; i < 27; ++i) {
    if (i == 13 && !options.box_centre) continue;  // lattice index 13 is the centre
    const int a = i % 3, b = (i / 3) % 3, c = i / 9;
    const Eigen::Vector3d t(a * 0.5, b * 0.5, c * 0.5);
    box.row(k++) = (blo + t.cwiseProduct(bhi - blo)).transpose();
  }
  return box;
}

// The triangulation's nodes (info = node index): the controls, each coordinate jittered by up to
// `jitter` (a fixed seed: deterministic), then the box points.
std::vector<std::pair<Point, int>> Nodes(const Eigen::MatrixXd& controls,
                                         const Eigen::MatrixXd& box, double jitter) {
  const int nc = static_cast<int>(controls.rows()), nb = static_cast<int>(box.rows());
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<std::pair<Point, int>> nodes;
  nodes.reserve(nc + nb);
  for (int j = 0; j < nc; ++j) {
    nodes.emplace_back(Point(controls(j, 0) + jitter * u(rng), controls(j, 1) + jitter * u(rng),
                             controls(j, 2) + jitter * u(rng)),
                       j);
  }
  for (int i = 0; i < nb; ++i) nodes.emplace_back(Point(box(i, 0), box(i, 1), box(i, 2)), nc + i);
  return nodes;
}

// The weights' triplets (point, node, normalized Sibson coordinate); a bound point has weight 1
// on its control (`bound_count` counts them). Fails when a point lies outside the hull.
Status WeightTriplets(const Delaunay& dt, const Eigen::MatrixXd& points,
                      const std::vector<int>& bound, std::vector<Eigen::Triplet<double>>* triplets,
                      int* bound_count) {
  const int np = static_cast<int>(points.rows());
  triplets->reserve(static_cast<size_t>(np) * 16);
  std::vector<std::pair<int, double>> coords;  // (node index, unnormalized weight)
  Delaunay::Cell_handle hint;
  for (int i = 0; i < np; ++i) {
    if (!bound.empty() && bound[i] >= 0) {
      triplets->emplace_back(i, bound[i], 1.0);
      ++*bound_count;
      continue;
    }
    double norm = 0;
    const Point q(points(i, 0), points(i, 1), points(i, 2));
    // (consecutive points are near each other: each starts from the last one's cell)
    if (!SibsonCoordinates(dt, q, &hint, &coords, &norm) || !(norm > 0)) {
      return Status::ProcessingError("DFFD point " + std::to_string(i) +
                                     " lies outside the control hull");
    }
    for (const auto& [v, w] : coords) triplets->emplace_back(i, v, w / norm);
  }
  return Status::Ok();
}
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
  if (!(s = CheckInputs(controls, points, bound)).ok()) return s;
  const int nc = static_cast<int>(controls.rows()), np = static_cast<int>(points.rows());
  double diagonal = 0;
  const Eigen::MatrixXd box = BoxPoints(controls, points, options, &diagonal);
  const int nb = static_cast<int>(box.rows());
  const std::vector<std::pair<Point, int>> nodes = Nodes(controls, box, options.jitter * diagonal);
  // The range insertion orders the points by a spatial sort that draws on CGAL's default random
  // generator, which is seeded from the clock: a fixed seed makes the triangulation, and with it
  // the summation order of every weight, the same in every run.
  CGAL::get_default_random() = CGAL::Random(0);
  const Delaunay dt(nodes.begin(), nodes.end());
  if (dt.dimension() != 3)
    return Status::ProcessingError("DFFD control points are degenerate (flat)");
  if (static_cast<int>(dt.number_of_vertices()) != nc + nb) {
    return Status::InvalidArgument("DFFD control points coincide (" +
                                   std::to_string(nc + nb - dt.number_of_vertices()) +
                                   " duplicates)");
  }
  std::vector<Eigen::Triplet<double>> triplets;
  int bound_count = 0;
  if (!(s = WeightTriplets(dt, points, bound, &triplets, &bound_count)).ok()) return s;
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
