#include "core/mesh_checks.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <map>
#include <numeric>
#include <unordered_map>

namespace headclone {

namespace {
std::vector<int> AllFaces(const Eigen::MatrixXi& F, const std::vector<int>& faces) {
  if (!faces.empty()) return faces;
  std::vector<int> all(F.rows());
  std::iota(all.begin(), all.end(), 0);
  return all;
}

int Find(std::vector<int>& parent, int a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}
}  // namespace

TopologyReport AnalyzeTopology(const Eigen::MatrixXi& F, const std::vector<int>& faces_in) {
  const std::vector<int> faces = AllFaces(F, faces_in);
  TopologyReport r;
  // Directed edge counts per undirected edge.
  std::map<std::pair<int, int>, std::pair<int, int>> edges;  // (lo,hi) -> (#lo->hi, #hi->lo)
  const int nv = F.size() ? F.maxCoeff() + 1 : 0;
  std::vector<int> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> used(nv, 0);
  for (int f : faces) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    if (a == b || b == c || a == c) {
      ++r.degenerate_faces;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const int u = F(f, k), v = F(f, (k + 1) % 3);
      auto& e = edges[{std::min(u, v), std::max(u, v)}];
      (u < v ? e.first : e.second)++;
      parent[Find(parent, u)] = Find(parent, v);
      used[u] = used[v] = 1;
    }
  }
  std::unordered_map<int, std::vector<int>> next;  // boundary: directed edge u -> v
  for (const auto& [key, count] : edges) {
    const int total = count.first + count.second;
    if (total > 2) ++r.non_manifold_edges;
    if (total == 2 && (count.first == 2 || count.second == 2)) ++r.inconsistent_edges;
    if (total == 1) {
      // The boundary runs opposite to the face's edge so loops are oriented consistently.
      if (count.first == 1)
        next[key.second].push_back(key.first);
      else
        next[key.first].push_back(key.second);
    }
  }
  while (!next.empty()) {
    auto it = next.begin();
    const int start = it->first;
    std::vector<int> loop;
    int cur = start;
    while (true) {
      auto n = next.find(cur);
      if (n == next.end() || n->second.empty()) break;
      loop.push_back(cur);
      const int to = n->second.back();
      n->second.pop_back();
      if (n->second.empty()) next.erase(n);
      cur = to;
      if (cur == start) break;
    }
    if (!loop.empty()) r.boundary_loops.push_back(loop);
  }
  for (int v = 0; v < nv; ++v)
    if (used[v] && Find(parent, v) == v) ++r.components;
  return r;
}

namespace {

// Does segment pq cross triangle abc (proper crossing, Möller-Trumbore with tolerance)?
bool SegmentHitsTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                         const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& c) {
  const Eigen::Vector3d d = q - p, e1 = b - a, e2 = c - a;
  const Eigen::Vector3d h = d.cross(e2);
  const double det = e1.dot(h);
  const double scale = e1.norm() * e2.norm() * d.norm();
  if (std::abs(det) < 1e-12 * scale) return false;  // parallel: ignored (coplanar contact)
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = p - a;
  const double u = inv * s.dot(h);
  if (u < 1e-9 || u > 1 - 1e-9) return false;
  const Eigen::Vector3d qv = s.cross(e1);
  const double v = inv * d.dot(qv);
  if (v < 1e-9 || u + v > 1 - 1e-9) return false;
  const double t = inv * e2.dot(qv);
  return t > 1e-9 && t < 1 - 1e-9;
}

}  // namespace

std::vector<std::pair<int, int>> FindSelfIntersections(const Eigen::MatrixXd& V,
                                                       const Eigen::MatrixXi& F,
                                                       const std::vector<int>& faces_in,
                                                       int max_pairs) {
  const std::vector<int> faces = AllFaces(F, faces_in);
  std::vector<std::pair<int, int>> hits;
  if (faces.empty()) return hits;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  double mean_edge = 0;
  for (int f : faces) {
    for (int k = 0; k < 3; ++k) {
      lo = lo.cwiseMin(V.row(F(f, k)).transpose());
      hi = hi.cwiseMax(V.row(F(f, k)).transpose());
      mean_edge += (V.row(F(f, k)) - V.row(F(f, (k + 1) % 3))).norm();
    }
  }
  mean_edge /= 3.0 * faces.size();
  const double cell = std::max(2.0 * mean_edge, 1e-9);
  const Eigen::Vector3i dims = ((hi - lo) / cell).array().floor().cast<int>() + 1;
  auto key = [&](int x, int y, int z) {
    return (static_cast<int64_t>(x) * dims.y() + y) * dims.z() + z;
  };
  std::unordered_map<int64_t, std::vector<int>> grid;
  std::vector<Eigen::Vector3i> fmin(F.rows()), fmax(F.rows());
  for (int f : faces) {
    Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    fmin[f] = ((a.cwiseMin(b).cwiseMin(c) - lo) / cell).array().floor().cast<int>();
    fmax[f] = ((a.cwiseMax(b).cwiseMax(c) - lo) / cell).array().floor().cast<int>();
    for (int x = fmin[f].x(); x <= fmax[f].x(); ++x)
      for (int y = fmin[f].y(); y <= fmax[f].y(); ++y)
        for (int z = fmin[f].z(); z <= fmax[f].z(); ++z) grid[key(x, y, z)].push_back(f);
  }
  std::vector<int> candidates;
  for (int f : faces) {
    candidates.clear();
    for (int x = fmin[f].x(); x <= fmax[f].x(); ++x)
      for (int y = fmin[f].y(); y <= fmax[f].y(); ++y)
        for (int z = fmin[f].z(); z <= fmax[f].z(); ++z)
          for (int g : grid[key(x, y, z)])
            if (g > f) candidates.push_back(g);
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    for (int g : candidates) {
      bool shares = false;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) shares |= F(f, i) == F(g, j);
      if (shares) continue;
      bool hit = false;
      for (int k = 0; k < 3 && !hit; ++k) {
        hit = SegmentHitsTriangle(V.row(F(f, k)), V.row(F(f, (k + 1) % 3)), V.row(F(g, 0)),
                                  V.row(F(g, 1)), V.row(F(g, 2))) ||
              SegmentHitsTriangle(V.row(F(g, k)), V.row(F(g, (k + 1) % 3)), V.row(F(f, 0)),
                                  V.row(F(f, 1)), V.row(F(f, 2)));
      }
      if (hit) {
        hits.emplace_back(f, g);
        if (static_cast<int>(hits.size()) >= max_pairs) return hits;
      }
    }
  }
  return hits;
}

double SignedVolume(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                    const std::vector<int>& faces_in) {
  double vol = 0;
  for (int f : AllFaces(F, faces_in)) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    vol += a.dot(b.cross(c)) / 6.0;
  }
  return vol;
}

}  // namespace headclone
