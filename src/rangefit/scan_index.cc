#include "rangefit/scan_index.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <nanoflann.hpp>

namespace headclone {

namespace {

template <int D>
struct Cloud {
  std::vector<double> xyz;  // D coordinates per point
  size_t kdtree_get_point_count() const { return xyz.size() / D; }
  double kdtree_get_pt(size_t i, size_t d) const { return xyz[i * D + d]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

template <int D>
struct KdTree {
  using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud<D>>,
                                                    Cloud<D>, D, unsigned>;
  Cloud<D> cloud;
  std::unique_ptr<Index> index;
  void Build() {
    index = std::make_unique<Index>(D, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(12));
  }
  void Knn(const double* q, int n, std::vector<int>* idx, std::vector<double>* d2) const {
    const size_t count = cloud.kdtree_get_point_count();
    const size_t k = std::min<size_t>(n, count);
    thread_local std::vector<unsigned> ids;  // queries run by the hundred thousand: no allocation
    ids.resize(k);
    d2->assign(k, 0.0);
    const size_t found = k ? index->knnSearch(q, k, ids.data(), d2->data()) : 0;
    ids.resize(found);
    d2->resize(found);
    idx->assign(ids.begin(), ids.end());
  }
};

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5), with its
// barycentric coordinates.
Eigen::Vector3d ClosestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                  Eigen::Vector3d* bary) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (*bary = {1, 0, 0}, a);
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (*bary = {0, 1, 0}, b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return (*bary = {1 - v, v, 0}, a + v * ab);
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (*bary = {0, 0, 1}, c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return (*bary = {1 - w, 0, w}, a + w * ac);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return (*bary = {0, 1 - w, w}, b + w * (c - b));
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  *bary = {1 - v - w, v, w};
  return a + ab * v + ac * w;
}

}  // namespace

double InverseSquareDistance(const std::vector<double>& d2, const std::vector<double>& values) {
  double num = 0, den = 0;
  for (size_t i = 0; i < d2.size(); ++i) {
    if (d2[i] < 1e-18) return values[i];
    num += values[i] / d2[i];
    den += 1 / d2[i];
  }
  return den > 0 ? num / den : 0.0;
}

struct PlanarNeighbours::Tree : KdTree<2> {};
PlanarNeighbours::PlanarNeighbours() = default;
PlanarNeighbours::~PlanarNeighbours() = default;
PlanarNeighbours::PlanarNeighbours(PlanarNeighbours&&) noexcept = default;
PlanarNeighbours& PlanarNeighbours::operator=(PlanarNeighbours&&) noexcept = default;

void PlanarNeighbours::Build(const Eigen::MatrixX2d& points) {
  tree_ = std::make_unique<Tree>();
  tree_->cloud.xyz.resize(points.rows() * 2);
  for (int i = 0; i < points.rows(); ++i) {
    tree_->cloud.xyz[2 * i] = points(i, 0);
    tree_->cloud.xyz[2 * i + 1] = points(i, 1);
  }
  tree_->Build();
}

int PlanarNeighbours::size() const {
  return tree_ ? static_cast<int>(tree_->cloud.kdtree_get_point_count()) : 0;
}

void PlanarNeighbours::Find(const Eigen::Vector2d& q, int n, std::vector<int>* indices,
                            std::vector<double>* d2) const {
  if (!tree_ || size() == 0) {
    indices->clear();
    d2->clear();
    return;
  }
  tree_->Knn(q.data(), n, indices, d2);
}

struct SurfaceIndex::Tree : KdTree<3> {};
SurfaceIndex::SurfaceIndex() = default;
SurfaceIndex::~SurfaceIndex() = default;
SurfaceIndex::SurfaceIndex(SurfaceIndex&&) noexcept = default;
SurfaceIndex& SurfaceIndex::operator=(SurfaceIndex&&) noexcept = default;

Status SurfaceIndex::Build(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, SurfaceIndex* out) {
  if (F.rows() == 0 || V.rows() == 0) return Status::InvalidArgument("the surface has no faces");
  if (F.minCoeff() < 0 || F.maxCoeff() >= V.rows())
    return Status::InvalidArgument("a face index is out of range");
  SurfaceIndex s;
  s.V_ = V;
  s.F_ = F;
  const int nv = static_cast<int>(V.rows());
  s.vertex_faces_.assign(nv, {});
  // Edges as (min, max) keys with their face and slot, sorted: an edge seen once is open.
  std::vector<std::pair<uint64_t, int>> edges;
  edges.reserve(3 * F.rows());
  double edge_sum = 0;
  for (int f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      s.vertex_faces_[a].push_back(f);
      const uint64_t key = (static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
      edges.emplace_back(key, 3 * f + k);
      edge_sum += (V.row(a) - V.row(b)).norm();
    }
  }
  s.mean_edge_ = edge_sum / (3.0 * F.rows());
  std::sort(edges.begin(), edges.end());
  s.boundary_vertex_.assign(nv, 0);
  s.boundary_edge_.assign(F.rows(), {0, 0, 0});
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j].first == edges[i].first) ++j;
    if (j - i == 1) {
      const int f = edges[i].second / 3, k = edges[i].second % 3;
      s.boundary_edge_[f][k] = 1;
      s.boundary_vertex_[F(f, k)] = s.boundary_vertex_[F(f, (k + 1) % 3)] = 1;
    }
    i = j;
  }
  // Area-weighted vertex normals (orientation as the faces give it).
  s.N_ = Eigen::MatrixXd::Zero(nv, 3);
  for (int f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) s.N_.row(F(f, k)) += n.transpose();
  }
  for (int v = 0; v < nv; ++v) {
    const double l = s.N_.row(v).norm();
    if (l > 0) s.N_.row(v) /= l;
  }
  for (int v = 0; v < nv; ++v)
    if (!s.vertex_faces_[v].empty()) s.used_.push_back(v);
  s.BuildTree();
  *out = std::move(s);
  return Status::Ok();
}

void SurfaceIndex::ApplySimilarity(double scale, const Eigen::Vector3d& translation) {
  V_ = (scale * V_).rowwise() + translation.transpose();
  mean_edge_ *= scale;
  BuildTree();
}

void SurfaceIndex::BuildTree() {
  tree_ = std::make_unique<Tree>();
  for (int v : used_)
    for (int d = 0; d < 3; ++d) tree_->cloud.xyz.push_back(V_(v, d));
  tree_->Build();
}

SurfaceIndex::Hit SurfaceIndex::Closest(const Eigen::Vector3d& p, int candidates) const {
  Hit hit;
  if (!tree_) return hit;
  thread_local std::vector<int> idx, seen;  // no allocation per query
  thread_local std::vector<double> d2;
  tree_->Knn(p.data(), std::max(1, candidates), &idx, &d2);
  seen.clear();
  for (int i : idx) {
    for (int f : vertex_faces_[used_[i]]) {
      if (std::find(seen.begin(), seen.end(), f) != seen.end()) continue;
      seen.push_back(f);
      Eigen::Vector3d bary;
      const Eigen::Vector3d q =
          ClosestOnTriangle(p, V_.row(F_(f, 0)), V_.row(F_(f, 1)), V_.row(F_(f, 2)), &bary);
      const double d = (q - p).norm();
      if (d >= hit.distance) continue;
      hit.distance = d;
      hit.point = q;
      hit.face = f;
      hit.bary = bary;
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      for (int k = 0; k < 3; ++k) n += bary[k] * N_.row(F_(f, k)).transpose();
      hit.normal = n.norm() > 0 ? n.normalized() : n;
      // On a boundary edge: the coordinate opposite the edge is zero.
      hit.on_boundary = false;
      for (int k = 0; k < 3; ++k) {
        const double opposite = bary[(k + 2) % 3];
        if (boundary_edge_[f][k] && opposite < 1e-9) hit.on_boundary = true;
      }
    }
  }
  return hit;
}

void SurfaceIndex::Within(const Eigen::Vector3d& p, double radius,
                          std::vector<int>* vertices) const {
  vertices->clear();
  if (!tree_) return;
  std::vector<std::pair<unsigned, double>> found;
  tree_->index->radiusSearch(p.data(), radius * radius, found,
                             nanoflann::SearchParams(32, 0, false));
  for (const auto& [i, d] : found) vertices->push_back(used_[i]);
}

}  // namespace headclone
