#include "rangefit/fine_fit.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>

namespace headclone {

namespace {

struct Tri {
  int k[3];  // indices into the kept points
  double area;
};

// The kept points' Delaunay triangles in the front (x, y) projection of `coarse`, with their
// areas in 3D. `keep`: the kept points' vertices.
std::vector<Tri> FrontDelaunay(const Eigen::MatrixXd& coarse, const std::vector<int>& keep) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (int v : keep) {
    x0 = std::min(x0, coarse(v, 0)), x1 = std::max(x1, coarse(v, 0));
    y0 = std::min(y0, coarse(v, 1)), y1 = std::max(y1, coarse(v, 1));
  }
  cv::Subdiv2D subdiv(cv::Rect2f(static_cast<float>(x0 - 10), static_cast<float>(y0 - 10),
                                 static_cast<float>(x1 - x0 + 20),
                                 static_cast<float>(y1 - y0 + 20)));
  std::map<std::pair<float, float>, int> index_of;
  for (size_t k = 0; k < keep.size(); ++k) {
    const cv::Point2f p(static_cast<float>(coarse(keep[k], 0)),
                        static_cast<float>(coarse(keep[k], 1)));
    if (index_of.count({p.x, p.y})) continue;
    index_of[{p.x, p.y}] = static_cast<int>(k);
    subdiv.insert(p);
  }
  std::vector<cv::Vec6f> list;
  subdiv.getTriangleList(list);
  std::vector<Tri> tris;
  for (const auto& t : list) {
    Tri tri{};
    bool ok = true;
    for (int c = 0; c < 3 && ok; ++c) {
      const auto it = index_of.find({t[2 * c], t[2 * c + 1]});
      ok = it != index_of.end();
      if (ok) tri.k[c] = it->second;
    }
    if (!ok) continue;  // a corner of Subdiv2D's enclosing triangle
    const Eigen::Vector3d a = coarse.row(keep[tri.k[0]]), b = coarse.row(keep[tri.k[1]]),
                          c = coarse.row(keep[tri.k[2]]);
    tri.area = 0.5 * (b - a).cross(c - a).norm();
    tris.push_back(tri);
  }
  return tris;
}

// Per vertex the big triangle it lies in (barycentric test on the triangle's plane, close to
// it), or -1; a vertex in two takes the one it is deepest inside. Only skin the fit may move,
// facing forward, off the feature points.
std::vector<int> TriangleOfVertex(const ScanTopology& topo, const Eigen::MatrixXd& coarse,
                                  const Eigen::MatrixXd& normals, const std::vector<int>& keep,
                                  const std::vector<Tri>& big) {
  std::vector<int> tri_of(coarse.rows(), -1);
  for (int v = 0; v < coarse.rows(); ++v) {
    if (!topo.skin[v] || topo.held[v] || topo.no_data[v] || topo.feature_of_vertex[v] >= 0 ||
        normals(v, 2) < 0)
      continue;
    const Eigen::Vector3d p = coarse.row(v).transpose();
    double best = -0.02;
    for (size_t ti = 0; ti < big.size(); ++ti) {
      const Eigen::Vector3d a = coarse.row(keep[big[ti].k[0]]), b = coarse.row(keep[big[ti].k[1]]),
                            c = coarse.row(keep[big[ti].k[2]]);
      const Eigen::Vector3d n = (b - a).cross(c - a);
      const double n2 = n.squaredNorm();
      if (n2 <= 0) continue;
      const double dist = std::abs(n.dot(p - a)) / std::sqrt(n2);
      const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
      if (dist > 0.5 * longest) continue;
      const double wa = n.dot((c - b).cross(p - b)) / n2, wb = n.dot((a - c).cross(p - c)) / n2;
      const double wmin = std::min({wa, wb, 1 - wa - wb});
      if (wmin > best) best = wmin, tri_of[v] = static_cast<int>(ti);
    }
  }
  return tri_of;
}

}  // namespace

void FineFit(const GenericHead& head, const ScanTopology& topo, const SurfaceIndex& surface,
             const Eigen::MatrixXd& coarse, const FineFitOptions& options, int neighbours,
             Eigen::MatrixXd* V_out, ScanFitSummary* sum) {
  Eigen::MatrixXd& V = *V_out;
  const Eigen::MatrixXd normals = ComputeVertexNormals(coarse, head.mesh.F);
  // 1. Feature points whose DFFD position lies near the scan (rejects hair and ears), on the
  // front of the face (the triangulation is in the front projection).
  std::vector<int> keep;
  std::vector<Eigen::Vector3d> on_scan;
  for (size_t i = 0; i < head.points.size(); ++i) {
    const int v = head.points[i].vertex;
    if (head.points[i].group == "ears" || !topo.skin[v] || topo.held[v] || normals(v, 2) < 0.1)
      continue;
    const SurfaceIndex::Hit hit = surface.Closest(coarse.row(v).transpose());
    if (hit.distance > options.tolerance_mm || hit.on_boundary) continue;
    keep.push_back(v);
    on_scan.push_back(hit.point);
  }
  sum->reliable_points = static_cast<int>(keep.size());
  if (keep.size() < 3) return;
  // 2. Their Delaunay triangles in the front (x, y) projection; the larger than average.
  const std::vector<Tri> tris = FrontDelaunay(coarse, keep);
  sum->fine_triangles = static_cast<int>(tris.size());
  if (tris.empty()) return;
  double mean_area = 0;
  for (const auto& t : tris) mean_area += t.area;
  mean_area /= tris.size();
  std::vector<Tri> big;
  for (const auto& t : tris)
    if (t.area > mean_area) big.push_back(t);
  sum->fine_big_triangles = static_cast<int>(big.size());
  // 3. Skin vertices inside a big triangle.
  const std::vector<int> tri_of = TriangleOfVertex(topo, coarse, normals, keep, big);
  // 4. Projection onto the scan along the axis the triangle's normal picks.
  std::vector<int> near;
  std::vector<std::pair<double, double>> cand;  // (squared 2D distance, free coordinate)
  std::vector<double> d2, val;
  for (int v = 0; v < coarse.rows(); ++v) {
    if (tri_of[v] < 0) continue;
    const Tri& t = big[tri_of[v]];
    const Eigen::Vector3d a = coarse.row(keep[t.k[0]]), b = coarse.row(keep[t.k[1]]),
                          c = coarse.row(keep[t.k[2]]);
    int axis = 0;
    (b - a).cross(c - a).cwiseAbs().maxCoeff(&axis);
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    const Eigen::Vector3d p = coarse.row(v).transpose();
    surface.Within(p, options.radius_mm, &near);
    if (near.empty()) continue;
    cand.clear();
    for (int q : near) {
      const double du = surface.V()(q, u) - p[u], dw = surface.V()(q, w) - p[w];
      cand.emplace_back(du * du + dw * dw, surface.V()(q, axis));
    }
    const size_t n = std::min<size_t>(neighbours, cand.size());
    std::partial_sort(cand.begin(), cand.begin() + n, cand.end());
    d2.clear(), val.clear();
    for (size_t k = 0; k < n; ++k) d2.push_back(cand[k].first), val.push_back(cand[k].second);
    V(v, axis) = InverseSquareDistance(d2, val);
    ++sum->fine_vertices;
  }
  // 5. The kept feature vertices take their scan positions.
  for (size_t k = 0; k < keep.size(); ++k) V.row(keep[k]) = on_scan[k].transpose();
}

}  // namespace headclone
