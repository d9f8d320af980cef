#include "rangefit/scan_topology.h"

#include <algorithm>

namespace headclone {

namespace {

std::vector<std::vector<int>> OneRings(const Mesh& m) {
  std::vector<std::vector<int>> rings(m.num_vertices());
  auto add = [&](int u, int v) {
    auto& n = rings[u];
    if (std::find(n.begin(), n.end(), v) == n.end()) n.push_back(v);
  };
  for (int fi = 0; fi < m.num_faces(); ++fi) {
    for (int k = 0; k < 3; ++k) {
      const int a = m.F(fi, k), b = m.F(fi, (k + 1) % 3);
      add(a, b), add(b, a);
    }
  }
  return rings;
}

// The ears (skin within `ear_radius` of an ear point) and the back of the head (behind the
// ears' mean depth).
std::vector<char> HeldSkin(const GenericHead& head, double ear_radius) {
  const Mesh& m = head.mesh;
  const int nv = m.num_vertices();
  std::vector<char> held(nv, 0);
  double ear_z = 0;
  int ears = 0;
  for (const auto& p : head.points) {
    if (p.group != "ears") continue;
    const Eigen::Vector3d e = m.V.row(p.vertex).transpose();
    ear_z += e.z(), ++ears;
    for (int v = 0; v < nv; ++v)
      if ((m.V.row(v).transpose() - e).norm() < ear_radius) held[v] = 1;
  }
  if (ears) ear_z /= ears;
  for (int v = 0; v < nv; ++v)
    if (ears && m.V(v, 2) < ear_z) held[v] = 1;
  return held;
}

// Skin that touches the eyes or the teeth (lid margins, inner lips), within `contact`: it keeps
// its place against those rigid parts and follows its neighbours.
std::vector<char> RigidContact(const Mesh& m, const std::vector<char>& skin, double contact) {
  std::vector<char> out(m.num_vertices(), 0);
  const std::vector<int> rigid = PartVertices(m, {"eye_l", "eye_r", "teeth_upper", "teeth_lower"});
  const double contact2 = contact * contact;
  for (int v = 0; v < m.num_vertices(); ++v) {
    if (!skin[v]) continue;
    for (int r : rigid)
      if ((m.V.row(v) - m.V.row(r)).squaredNorm() < contact2) {
        out[v] = 1;
        break;
      }
  }
  return out;
}

}  // namespace

ScanTopology PrepareScanTopology(const GenericHead& head, const ScanPartOptions& options) {
  ScanTopology topo;
  const Mesh& m = head.mesh;
  const int nv = m.num_vertices();
  topo.neighbours = OneRings(m);
  topo.hair.assign(nv, 0);
  for (int v : PartVertices(m, {"hair"})) topo.hair[v] = 1;
  topo.skin.assign(nv, 0);
  for (int v : PartVertices(m, {"skin"})) topo.skin[v] = 1;
  for (int v : PartVertices(m, {"hair", "eye_l", "eye_r", "teeth_upper", "teeth_lower"}))
    topo.skin[v] = 0;  // shared boundary vertices belong to the held parts
  const Eigen::MatrixXd generic_normals = ComputeVertexNormals(m.V, m.F);
  for (const auto& p : head.points) topo.point_normal_z.push_back(generic_normals(p.vertex, 2));
  topo.feature_of_vertex.assign(nv, -1);
  for (size_t i = 0; i < head.points.size(); ++i)
    topo.feature_of_vertex[head.points[i].vertex] = static_cast<int>(i);
  topo.held = HeldSkin(head, options.ear_radius_mm);
  topo.no_data = RigidContact(m, topo.skin, options.rigid_contact_mm);
  auto follower = [&](const std::vector<std::string>& parts, double radius) {
    ScanTopology::Follower fo;
    fo.part = PartVertices(m, parts);
    if (fo.part.empty()) return;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int v : fo.part) c += m.V.row(v).transpose();
    c /= fo.part.size();
    for (int v = 0; v < nv; ++v)
      if (topo.skin[v] && (m.V.row(v).transpose() - c).norm() < radius) fo.skin_near.push_back(v);
    topo.followers.push_back(std::move(fo));
  };
  follower({"eye_l"}, options.eye_follow_radius_mm);
  follower({"eye_r"}, options.eye_follow_radius_mm);
  follower({"teeth_upper", "teeth_lower"}, options.teeth_follow_radius_mm);
  return topo;
}

void ApplyFollowers(const ScanTopology& topology, const Eigen::MatrixXd& coarse,
                    Eigen::MatrixXd* V_inout) {
  Eigen::MatrixXd& V = *V_inout;
  for (const auto& fo : topology.followers) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    for (int v : fo.skin_near) d += (V.row(v) - coarse.row(v)).transpose();
    if (!fo.skin_near.empty()) d /= fo.skin_near.size();
    for (int v : fo.part) V.row(v) = coarse.row(v) + d.transpose();
  }
}

}  // namespace headclone
