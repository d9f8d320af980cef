#include "deform/opening_seal.h"

#include <algorithm>
#include <map>
#include <set>

namespace headclone {
namespace {

// How far (mm, on the generic head) the upper skin follows its margin, fading out.
constexpr double kFollowMm = 4.0;
// The upper margin goes this far (mm) past the lower one, as a closed upper lid overlaps the
// lower: margins that only touched would leave a crack a renderer's samples fall through.
constexpr double kOverlapMm = 0.3;

// The skin's boundary edges between vertices of `near`, as an adjacency list.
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

// The boundary vertices connected to `from` without passing a vertex of `stop`.
std::vector<int> Chain(const std::map<int, std::vector<int>>& adj, int from,
                       const std::set<int>& stop) {
  std::vector<int> chain, todo = {from};
  std::set<int> seen = {from};
  while (!todo.empty()) {
    const int v = todo.back();
    todo.pop_back();
    chain.push_back(v);
    const auto it = adj.find(v);
    if (it == adj.end()) continue;
    for (int w : it->second)
      if (!stop.count(w) && seen.insert(w).second) todo.push_back(w);
  }
  return chain;
}

}  // namespace

std::vector<OpeningPoints> HeadOpenings() {
  return {
      {"eye_inner_corner_l", "eye_outer_corner_l", "upper_lid_center_l", "lower_lid_center_l", 0.1},
      {"eye_inner_corner_r", "eye_outer_corner_r", "upper_lid_center_r", "lower_lid_center_r", 0.1},
      {"lip_inner_corner_r", "lip_inner_corner_l", "lip_inner_upper_mid", "lip_inner_lower_mid",
       0.0}};
}

OpeningSeal OpeningSeal::Create(const GenericHead& head,
                                const std::vector<OpeningPoints>& openings) {
  OpeningSeal seal;
  const Mesh& m = head.mesh;
  const int skin = m.FindPart("skin");
  if (skin < 0) return seal;
  const std::vector<int> skin_vertices = PartVertices(m, {"skin"});
  for (const OpeningPoints& names : openings) {
    Opening o;
    o.names = names;
    o.a = head.FindPoint(names.corner_a);
    o.b = head.FindPoint(names.corner_b);
    o.upper_centre = head.FindPoint(names.upper_centre);
    o.lower_centre = head.FindPoint(names.lower_centre);
    if (o.a < 0 || o.b < 0 || o.upper_centre < 0 || o.lower_centre < 0) continue;
    const int va = head.points[o.a].vertex, vb = head.points[o.b].vertex;
    const Eigen::Vector3d mid = 0.5 * (m.V.row(va) + m.V.row(vb)).transpose();
    const double reach = 0.75 * (m.V.row(va) - m.V.row(vb)).norm();
    std::set<int> near;
    for (int v : skin_vertices)
      if ((m.V.row(v).transpose() - mid).norm() < reach) near.insert(v);
    const auto adj = BoundaryNear(m, skin, near);
    const std::set<int> corners = {va, vb};
    o.upper = Chain(adj, head.points[o.upper_centre].vertex, corners);
    std::vector<int> lower = Chain(adj, head.points[o.lower_centre].vertex, corners);
    const std::set<int> upper_set(o.upper.begin(), o.upper.end());
    if (o.upper.size() < 2 || lower.size() < 2 || upper_set.count(lower[0])) continue;
    // The lower margin ordered from corner a to corner b by the generic head's x.
    const double sgn = m.V(vb, 0) >= m.V(va, 0) ? 1.0 : -1.0;
    std::sort(lower.begin(), lower.end(),
              [&](int p, int q) { return sgn * m.V(p, 0) < sgn * m.V(q, 0); });
    o.lower = {va};
    o.lower.insert(o.lower.end(), lower.begin(), lower.end());
    o.lower.push_back(vb);
    for (int v : o.upper) {
      const double x = sgn * m.V(v, 0);
      size_t k = 0;
      while (k + 2 < o.lower.size() && sgn * m.V(o.lower[k + 1], 0) < x) ++k;
      const double x0 = sgn * m.V(o.lower[k], 0), x1 = sgn * m.V(o.lower[k + 1], 0);
      o.segment.push_back(static_cast<int>(k));
      o.fraction.push_back(x1 > x0 ? std::clamp((x - x0) / (x1 - x0), 0.0, 1.0) : 0.0);
    }
    const std::set<int> lower_set(o.lower.begin(), o.lower.end());
    for (int v : near) {
      if (upper_set.count(v) || lower_set.count(v)) continue;
      double du = 1e9, dl = 1e9;
      int nu = 0;
      for (size_t k = 0; k < o.upper.size(); ++k) {
        const double d = (m.V.row(v) - m.V.row(o.upper[k])).norm();
        if (d < du) du = d, nu = static_cast<int>(k);
      }
      for (int w : o.lower) dl = std::min(dl, (m.V.row(v) - m.V.row(w)).norm());
      if (du >= kFollowMm || du >= dl) continue;
      const double t = 1 - du / kFollowMm;
      o.skin.push_back(v);
      o.nearest.push_back(nu);
      o.weight.push_back(t * t);
    }
    seal.openings_.push_back(std::move(o));
  }
  return seal;
}

int OpeningSeal::Apply(const Eigen::MatrixXd& points, Eigen::MatrixXd* V) const {
  int closed = 0;
  for (const Opening& o : openings_) {
    const double width = (points.row(o.b) - points.row(o.a)).norm();
    const double gap = points(o.upper_centre, 1) - points(o.lower_centre, 1);
    if (!(width > 0) || gap >= o.names.closed_gap * width) continue;
    std::vector<Eigen::Vector3d> move(o.upper.size());
    for (size_t k = 0; k < o.upper.size(); ++k) {
      const int s = o.segment[k];
      const double t = o.fraction[k];
      const Eigen::Vector3d up = V->row(o.upper[k]).transpose(),
                            low = ((1 - t) * V->row(o.lower[s]) + t * V->row(o.lower[s + 1]))
                                      .transpose();
      const Eigen::Vector3d apart = up - low;
      const double n = apart.norm();
      // Past the lower margin, downward (the upper margin may already lie below it).
      const Eigen::Vector3d down =
          n > 1e-9 && apart.y() > 0 ? Eigen::Vector3d(-apart / n) : Eigen::Vector3d(0, -1, 0);
      move[k] = low + kOverlapMm * down - up;
    }
    for (size_t k = 0; k < o.skin.size(); ++k)
      V->row(o.skin[k]) += (o.weight[k] * move[o.nearest[k]]).transpose();
    for (size_t k = 0; k < o.upper.size(); ++k) V->row(o.upper[k]) += move[k].transpose();
    ++closed;
  }
  return closed;
}

}  // namespace headclone
