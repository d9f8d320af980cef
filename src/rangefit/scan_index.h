#pragma once
// Spatial queries on a range scan (and on any triangle mesh): the n nearest samples in a 2D
// projection, vertices within a radius, and the closest surface point with its interpolated
// normal and whether it lies on the scan's open boundary. kd-trees by nanoflann (kept inside
// scan_index.cc).

#include <Eigen/Core>
#include <array>
#include <limits>
#include <memory>
#include <vector>

#include "core/status.h"

namespace headclone {

/// The paper's depth rule (2.2): sum_i v_i / d_i^2 over sum_i 1 / d_i^2, for `d2` squared
/// distances; a sample at distance 0 (d2 < 1e-18) returns its value.
double InverseSquareDistance(const std::vector<double>& d2, const std::vector<double>& values);

/// A kd-tree over 2D points: n nearest neighbours.
class PlanarNeighbours {
 public:
  PlanarNeighbours();
  ~PlanarNeighbours();
  PlanarNeighbours(PlanarNeighbours&&) noexcept;
  PlanarNeighbours& operator=(PlanarNeighbours&&) noexcept;
  /// `points` is #P by 2 (copied).
  void Build(const Eigen::MatrixX2d& points);
  int size() const;
  /// The min(n, size) nearest points to q, nearest first: indices into the built points and
  /// squared distances.
  void Find(const Eigen::Vector2d& q, int n, std::vector<int>* indices,
            std::vector<double>* d2) const;

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

/// Closest-point queries on a triangle mesh.
class SurfaceIndex {
 public:
  struct Hit {
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< interpolated vertex normal (unit)
    int face = -1;
    Eigen::Vector3d bary = Eigen::Vector3d::Zero();  ///< of `point` on `face`
    double distance = std::numeric_limits<double>::infinity();
    /// The closest point lies on an edge of the mesh's open boundary (the query is beyond the
    /// surface's extent there, not above it).
    bool on_boundary = false;
  };

  SurfaceIndex();
  ~SurfaceIndex();
  SurfaceIndex(SurfaceIndex&&) noexcept;
  SurfaceIndex& operator=(SurfaceIndex&&) noexcept;

  /// `V` #V by 3, `F` #F by 3 (copied). Unreferenced vertices are ignored. Fails on an empty
  /// face list or an index out of range.
  static Status Build(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, SurfaceIndex* index);

  /// Moves the surface by p -> scale * p + translation (scale > 0): positions, edge length and
  /// the kd-tree follow; the topology and the normals stay.
  void ApplySimilarity(double scale, const Eigen::Vector3d& translation);

  /// The closest point among the triangles around the `candidates` nearest vertices (exact for
  /// any query closer to the surface than about the local edge length; scans are dense).
  Hit Closest(const Eigen::Vector3d& p, int candidates = 8) const;
  /// Vertices within `radius` of p (unsorted).
  void Within(const Eigen::Vector3d& p, double radius, std::vector<int>* vertices) const;
  /// Whether vertex v lies on an open boundary edge.
  bool BoundaryVertex(int v) const { return boundary_vertex_[v]; }
  const Eigen::MatrixXd& V() const { return V_; }
  /// #V by 3 area-weighted unit vertex normals (as the face winding orients them).
  const Eigen::MatrixXd& N() const { return N_; }
  const Eigen::MatrixXi& F() const { return F_; }
  /// Mean edge length.
  double mean_edge() const { return mean_edge_; }

 private:
  void BuildTree();  // over V_ rows in used_
  struct Tree;
  std::unique_ptr<Tree> tree_;
  Eigen::MatrixXd V_, N_;
  Eigen::MatrixXi F_;
  std::vector<std::vector<int>> vertex_faces_;
  std::vector<char> boundary_vertex_;
  std::vector<std::array<char, 3>> boundary_edge_;  ///< per face, edge k = (k, k+1)
  std::vector<int> used_;                           ///< referenced vertices (tree order)
  double mean_edge_ = 0;
};

}  // namespace headclone
