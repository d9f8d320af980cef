#include "rangefit/scan_depths.h"

#include <Eigen/Geometry>
#include <algorithm>

namespace headclone {

namespace {

// Scan vertices as points of one view's plane (frame units), in a kd-tree.
struct PlanarSamples {
  std::vector<int> vertex;
  PlanarNeighbours tree;
};

std::vector<char> UsedVertices(const Mesh& scan) {
  std::vector<char> used(scan.num_vertices(), 0);
  for (int f = 0; f < scan.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) used[scan.F(f, k)] = 1;
  return used;
}

// The vertices the front view sees (in front of the depth buffer's surface, within 2 pixels), in
// the front (x, y) plane.
PlanarSamples FrontSamples(const ScanInFrame& in, const std::vector<char>& used) {
  const Camera& cam = in.views.front;
  const RenderResult& rr = in.views.front_rr;
  PlanarSamples out;
  const double tol = 2.0 / cam.pixels_per_unit;
  for (int v = 0; v < in.scan.num_vertices(); ++v) {
    if (!used[v]) continue;
    const Eigen::Vector3d p = in.scan.V.row(v).transpose();
    const Eigen::Vector2d px = cam.Project(p);
    const int x = static_cast<int>(px.x()), y = static_cast<int>(px.y());
    if (x < 0 || y < 0 || x >= rr.width || y >= rr.height) continue;
    if (cam.Depth(p) <= rr.DepthAt(x, y) + tol) out.vertex.push_back(v);
  }
  Eigen::MatrixX2d xy(out.vertex.size(), 2);
  for (size_t i = 0; i < out.vertex.size(); ++i)
    xy.row(i) = in.in_frame.row(out.vertex[i]).head<2>();
  out.tree.Build(xy);
  return out;
}

// The vertices the side view shows (the subject's left half and the midline, the midline from
// the front points that have no mirror), in the side (z, y) plane.
PlanarSamples SideSamples(const ScanInFrame& in, const std::vector<char>& used,
                          const GenericHead& head, const std::vector<FeatureObservation>& obs) {
  double mid = 0;
  int mids = 0;
  for (size_t i = 0; i < obs.size(); ++i)
    if (obs[i].in_front && head.points[i].mirror.empty()) mid += obs[i].front.x(), ++mids;
  mid = mids ? mid / mids : 0;
  PlanarSamples out;
  const Eigen::MatrixXd& Sf = in.in_frame;
  for (int v = 0; v < in.scan.num_vertices(); ++v)
    if (used[v] && Sf(v, 0) >= mid - 2 * in.mm_per_pixel) out.vertex.push_back(v);
  Eigen::MatrixX2d zy(out.vertex.size(), 2);
  for (size_t i = 0; i < out.vertex.size(); ++i)
    zy.row(i) << Sf(out.vertex[i], 2), Sf(out.vertex[i], 1);
  out.tree.Build(zy);
  return out;
}

// Does the scan cover the back of the head? A frontal range scan has almost no surface facing
// away from its camera.
bool CoversBack(const Mesh& scan) {
  double toward = 0, away = 0;
  for (int f = 0; f < scan.num_faces(); ++f) {
    const Eigen::Vector3d a = scan.V.row(scan.F(f, 0)), b = scan.V.row(scan.F(f, 1)),
                          c = scan.V.row(scan.F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);  // twice the area along the normal
    const double l = n.norm();
    if (l <= 0) continue;
    if (n.z() > 0.3 * l) toward += l;
    if (n.z() < -0.3 * l) away += l;
  }
  return away > 0.25 * toward;
}

// A side point is where the scan is: a scan vertex within `reach` of it, and most of its 4
// nearest not on the scan's open boundary.
bool SideSupported(const PlanarSamples& side, const SurfaceIndex& surface, const Eigen::Vector2d& q,
                   double reach) {
  std::vector<int> idx;
  std::vector<double> d2;
  side.tree.Find(q, 4, &idx, &d2);
  int on_boundary = 0;
  for (int j : idx) on_boundary += surface.BoundaryVertex(side.vertex[j]);
  return !idx.empty() && d2[0] <= reach * reach && 2 * on_boundary <= static_cast<int>(idx.size());
}

}  // namespace

void TakeDepthsFromScan(const GenericHead& head, const ScanTopology& topology,
                        const ScanInFrame& in, const ScanDepthOptions& options,
                        std::vector<FeatureObservation>* obs_inout, ScanFitSummary* sum) {
  std::vector<FeatureObservation>& obs = *obs_inout;
  const Mesh& scan = in.scan;
  const std::vector<char> used = UsedVertices(scan);
  // Samples farther than this from a point (frame units) do not say where it is.
  const double reach =
      std::max(1.5 * in.surface.mean_edge() * in.frame_per_scan_unit, 3 * in.mm_per_pixel);
  const PlanarSamples front = FrontSamples(in, used);
  const PlanarSamples side = SideSamples(in, used, head, obs);
  for (int v = 0; v < scan.num_vertices() && !sum->open_scan; ++v)
    sum->open_scan = used[v] && in.surface.BoundaryVertex(v);
  sum->covers_back = CoversBack(scan);
  std::vector<int> idx;
  std::vector<double> d2, z;
  for (size_t i = 0; i < obs.size(); ++i) {
    FeatureObservation& o = obs[i];
    if (o.in_side && !sum->covers_back && topology.point_normal_z[i] < 0) {
      o.in_side = false;  // the back of the head: the scan has none of it
      ++sum->side_points_dropped;
    }
    if (o.in_side && !SideSupported(side, in.surface, o.side, reach)) {
      o.in_side = false;
      ++sum->side_points_dropped;
    }
    if (!o.in_front || head.points[i].group == "ears") continue;
    front.tree.Find(o.front, options.neighbours, &idx, &d2);
    if (idx.empty() || d2[0] > reach * reach) continue;
    z.clear();
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for (size_t k = 0; k < idx.size(); ++k) {
      z.push_back(in.in_frame(front.vertex[idx[k]], 2));
      n += scan.N.row(front.vertex[idx[k]]).transpose() / std::max(d2[k], 1e-12);
    }
    // Where the surface turns away from the front view (the silhouette: face outline, top of
    // the head) a front depth says little; the side view or the relation gives those.
    if (n.normalized().z() < options.min_facing_cosine) {
      ++sum->grazing_points;
      continue;
    }
    o.in_side = true;
    o.side = {InverseSquareDistance(d2, z), o.front.y()};
    ++sum->front_depths;
  }
}

}  // namespace headclone
