#include "deform/lid_seal.h"

#include <algorithm>
#include <map>
#include <set>

namespace headclone {
namespace {

// How far (mm, on the generic head) the upper lid's skin follows its margin, fading out.
constexpr double kFollowMm = 4.0;
// The upper margin goes this far (mm) past the lower one, as a closed upper lid overlaps the
// lower: lids that only touched would leave a crack a renderer's samples fall through.
constexpr double kOverlapMm = 0.3;

// The skin's boundary edges as an adjacency list, restricted to the vertices in `near`.
std::map<int, std::vector<int>> BoundaryNear(const Mesh& m, int skin, const std::set<int>& near) {
  std::map<std::pair<int, int>, int> count;
  for (int f = 0; f < m.num_faces(); ++f) {
    if (m.face_part[f] != skin) continue;
    for (int k = 0; k < 3; ++k) {
      const int a = m.F(f, k), b = m.F(f, (k + 1) % 3);
      ++count[{std::min(a, b), std::max(a, b)}];
    }
  }
  std::map<int, std::vector<int>> adj;
  for (const auto& [e, c] : count) {
    if (c != 1 || !near.count(e.first) || !near.count(e.second)) continue;
    adj[e.first].push_back(e.second);
    adj[e.second].push_back(e.first);
  }
  return adj;
}

// The path from `from` along the loop starting toward `first` until `to` (both ends left out);
// empty when the loop does not reach `to`.
std::vector<int> Walk(const std::map<int, std::vector<int>>& adj, int from, int first, int to) {
  std::vector<int> path;
  int prev = from, cur = first;
  for (size_t guard = 0; guard <= adj.size(); ++guard) {
    if (cur == to) return path;
    path.push_back(cur);
    const auto it = adj.find(cur);
    if (it == adj.end() || it->second.size() != 2) return {};
    const int next = it->second[0] == prev ? it->second[1] : it->second[0];
    prev = cur;
    cur = next;
  }
  return {};
}

}  // namespace

LidSeal LidSeal::Create(const GenericHead& head) {
  LidSeal seal;
  const Mesh& m = head.mesh;
  const int skin = m.FindPart("skin");
  if (skin < 0) return seal;
  for (const char* side : {"_l", "_r"}) {
    Eye e;
    e.inner = head.FindPoint(std::string("eye_inner_corner") + side);
    e.outer = head.FindPoint(std::string("eye_outer_corner") + side);
    e.upper_centre = head.FindPoint(std::string("upper_lid_center") + side);
    e.lower_centre = head.FindPoint(std::string("lower_lid_center") + side);
    if (e.inner < 0 || e.outer < 0 || e.upper_centre < 0 || e.lower_centre < 0) continue;
    const int vi = head.points[e.inner].vertex, vo = head.points[e.outer].vertex;
    const Eigen::Vector3d mid = 0.5 * (m.V.row(vi) + m.V.row(vo)).transpose();
    const double reach = 0.75 * (m.V.row(vi) - m.V.row(vo)).norm();
    std::set<int> near;
    for (int v : PartVertices(m, {"skin"}))
      if ((m.V.row(v).transpose() - mid).norm() < reach) near.insert(v);
    const auto adj = BoundaryNear(m, skin, near);
    const auto it = adj.find(vi);
    if (it == adj.end() || it->second.size() != 2) continue;
    std::vector<int> a = Walk(adj, vi, it->second[0], vo), b = Walk(adj, vi, it->second[1], vo);
    if (a.empty() || a.size() != b.size()) continue;
    auto mean_y = [&](const std::vector<int>& p) {
      double y = 0;
      for (int v : p) y += m.V(v, 1);
      return y / p.size();
    };
    if (mean_y(a) < mean_y(b)) std::swap(a, b);
    e.upper = a;
    e.lower = b;
    const std::set<int> margin(a.begin(), a.end());
    for (int v : near) {
      if (margin.count(v) || v == vi || v == vo) continue;
      double du = 1e9, dl = 1e9;
      int nu = 0;
      for (size_t k = 0; k < a.size(); ++k) {
        const double d = (m.V.row(v) - m.V.row(a[k])).norm();
        if (d < du) du = d, nu = static_cast<int>(k);
      }
      for (int w : b) dl = std::min(dl, (m.V.row(v) - m.V.row(w)).norm());
      for (int w : {vi, vo}) dl = std::min(dl, (m.V.row(v) - m.V.row(w)).norm());
      if (du >= kFollowMm || du >= dl) continue;
      const double t = 1 - du / kFollowMm;
      e.skin.push_back(v);
      e.nearest.push_back(nu);
      e.weight.push_back(t * t);
    }
    seal.eyes_.push_back(std::move(e));
  }
  return seal;
}

int LidSeal::Apply(const Eigen::MatrixXd& points, Eigen::MatrixXd* V) const {
  int closed = 0;
  for (const Eye& e : eyes_) {
    const double width = (points.row(e.outer) - points.row(e.inner)).norm();
    const double gap = points(e.upper_centre, 1) - points(e.lower_centre, 1);
    if (!(width > 0) || gap >= kClosedLidGap * width) continue;
    std::vector<Eigen::Vector3d> move(e.upper.size());
    for (size_t k = 0; k < e.upper.size(); ++k) {
      const Eigen::Vector3d up = V->row(e.upper[k]).transpose(),
                            low = V->row(e.lower[k]).transpose();
      const Eigen::Vector3d apart = up - low;
      const double n = apart.norm();
      move[k] =
          n > 1e-9 ? Eigen::Vector3d(low - apart * (kOverlapMm / n) - up) : Eigen::Vector3d::Zero();
    }
    for (size_t k = 0; k < e.skin.size(); ++k)
      V->row(e.skin[k]) += (e.weight[k] * move[e.nearest[k]]).transpose();
    for (size_t k = 0; k < e.upper.size(); ++k) V->row(e.upper[k]) += move[k].transpose();
    ++closed;
  }
  return closed;
}

}  // namespace headclone
