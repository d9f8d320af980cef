#include "rangefit/range_fit.h"

#include <ceres/ceres.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>

#include "synth/subject_photos.h"

namespace headclone {

namespace {

double Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// The 24 rotations that map coordinate axes onto coordinate axes, the identity first.
std::vector<Eigen::Matrix3d> AxisRotations() {
  std::vector<Eigen::Matrix3d> out{Eigen::Matrix3d::Identity()};
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms) {
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
      for (int r = 0; r < 3; ++r) R(r, p[r]) = (signs >> r) & 1 ? -1 : 1;
      if (R.determinant() < 0 || R.isIdentity()) continue;
      out.push_back(R);
    }
  }
  return out;
}

Mesh Transformed(const Mesh& m, const Eigen::Matrix3d& R, const Eigen::Vector3d& about) {
  Mesh out = m;
  out.V = ((m.V.rowwise() - about.transpose()) * R.transpose()).rowwise() + about.transpose();
  out.N.resize(0, 3);
  return out;
}

// Model point (in the camera's image plane through its centre) of a pixel of an orthographic
// camera.
Eigen::Vector3d Unproject(const Camera& cam, const Eigen::Vector2d& px) {
  const Eigen::Vector3d right = cam.rotation.row(0).transpose(),
                        up = cam.rotation.row(1).transpose();
  return cam.center + (px.x() - cam.width / 2.0) / cam.pixels_per_unit * right -
         (px.y() - cam.height / 2.0) / cam.pixels_per_unit * up;
}

// Point-to-plane plus point-to-point pull of one vertex toward its closest scan point.
struct Correspondence {
  Eigen::Vector3d point = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::UnitZ();
  double weight = 0;  // 0: no pull this round
};

class DataCost : public ceres::SizedCostFunction<4, 3> {
 public:
  DataCost(const Correspondence* c, double point_weight) : c_(c), wp_(std::sqrt(point_weight)) {}
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    const Eigen::Map<const Eigen::Vector3d> p(x[0]);
    const double w = std::sqrt(c_->weight);
    const Eigen::Vector3d d = p - c_->point;
    r[0] = w * c_->normal.dot(d);
    for (int k = 0; k < 3; ++k) r[1 + k] = w * wp_ * d[k];
    if (J && J[0]) {
      Eigen::Map<Eigen::Matrix<double, 4, 3, Eigen::RowMajor>> j(J[0]);
      j.row(0) = w * c_->normal.transpose();
      j.bottomRows<3>() = w * wp_ * Eigen::Matrix3d::Identity();
    }
    return true;
  }

 private:
  const Correspondence* c_;
  double wp_;
};

// A scan point toward the point with barycentric coordinates `bary` on a head triangle:
// point-to-plane along the scan normal plus a point-to-point share, times sqrt(weight).
class ScanPointCost : public ceres::SizedCostFunction<4, 3, 3, 3> {
 public:
  struct Sample {
    Eigen::Vector3d point, normal, bary;
    Eigen::Vector3i face;
  };
  ScanPointCost(const Sample& s, double weight, double point_weight)
      : s_(s), w_(std::sqrt(weight)), wp_(std::sqrt(point_weight)) {}
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    Eigen::Vector3d q = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) q += s_.bary[k] * Eigen::Map<const Eigen::Vector3d>(x[k]);
    const Eigen::Vector3d d = q - s_.point;
    r[0] = w_ * s_.normal.dot(d);
    for (int k = 0; k < 3; ++k) r[1 + k] = w_ * wp_ * d[k];
    if (J) {
      for (int k = 0; k < 3; ++k) {
        if (!J[k]) continue;
        Eigen::Map<Eigen::Matrix<double, 4, 3, Eigen::RowMajor>> j(J[k]);
        j.row(0) = w_ * s_.bary[k] * s_.normal.transpose();
        j.bottomRows<3>() = w_ * wp_ * s_.bary[k] * Eigen::Matrix3d::Identity();
      }
    }
    return true;
  }

 private:
  Sample s_;
  double w_, wp_;
};

// sqrt(weight) * (x - x0): a soft hold.
class AnchorCost : public ceres::SizedCostFunction<3, 3> {
 public:
  AnchorCost(const Eigen::Vector3d& x0, double weight) : x0_(x0), w_(std::sqrt(weight)) {}
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    for (int k = 0; k < 3; ++k) r[k] = w_ * (x[0][k] - x0_[k]);
    if (J && J[0]) {
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> j(J[0]);
      j = w_ * Eigen::Matrix3d::Identity();
    }
    return true;
  }

 private:
  Eigen::Vector3d x0_;
  double w_;
};

// sqrt(weight) * (x_i - mean_j x_j - delta): keeps the uniform Laplacian of the reference shape.
class LaplacianCost : public ceres::CostFunction {
 public:
  LaplacianCost(int neighbours, const Eigen::Vector3d& delta, double weight)
      : k_(neighbours), delta_(delta), w_(std::sqrt(weight)) {
    set_num_residuals(3);
    for (int i = 0; i <= k_; ++i) mutable_parameter_block_sizes()->push_back(3);
  }
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int i = 1; i <= k_; ++i) mean += Eigen::Map<const Eigen::Vector3d>(x[i]);
    mean /= k_;
    const Eigen::Vector3d res = w_ * (Eigen::Map<const Eigen::Vector3d>(x[0]) - mean - delta_);
    for (int k = 0; k < 3; ++k) r[k] = res[k];
    if (J) {
      for (int i = 0; i <= k_; ++i) {
        if (!J[i]) continue;
        Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> j(J[i]);
        j = (i == 0 ? w_ : -w_ / k_) * Eigen::Matrix3d::Identity();
      }
    }
    return true;
  }

 private:
  int k_;
  Eigen::Vector3d delta_;
  double w_;
};

}  // namespace

Status ScanFitOptions::Check() const {
  Status s = pipeline.Check();
  if (!s.ok()) return s;
  if (render_size < 256 || render_size > 4096)
    return Status::InvalidArgument("render size must be in 256..4096");
  if (depth_neighbours < 1 || depth_neighbours > 64)
    return Status::InvalidArgument("depth neighbours must be in 1..64");
  if (!(fine_tolerance_mm > 0) || !(fine_radius_mm > 0) || !(refine_max_distance_mm > 0))
    return Status::InvalidArgument("fine-fit and refinement distances must be positive");
  if (refine_rounds < 1 || refine_rounds > 20)
    return Status::InvalidArgument("refinement rounds must be in 1..20");
  if (!(refine_smoothness > 0) || !(refine_point_weight >= 0) || !(refine_hold_weight > 0))
    return Status::InvalidArgument("refinement weights must be positive");
  return Status::Ok();
}

struct ScanFitter::Topology {
  std::vector<std::vector<int>> neighbours;  // one-ring of every vertex
  std::vector<char> skin, held;              // skin vertices; skin vertices kept at the DFFD
  std::vector<char> no_data;                 // skin moved by its neighbours only (see Create)
  std::vector<char> hair;                    // hair vertices
  std::vector<int> feature_of_vertex;        // feature point bound to a vertex, or -1
  std::vector<double> point_normal_z;        // per feature point: z of the generic normal
  struct Follower {                          // a rigid part following skin vertices near it
    std::vector<int> part, skin_near;
  };
  std::vector<Follower> followers;
};

Status ScanFitter::Create(const GenericHead& head, const ScanFitOptions& options,
                          std::unique_ptr<ScanFitter>* out) {
  Status s = options.Check();
  if (!s.ok()) return s;
  std::unique_ptr<ScanFitter> f(new ScanFitter);
  f->head_ = &head;
  f->options_ = options;
  PhotoPipelineOptions po = options.pipeline;
  // A rolled scan is turned upright in 3D (below), not its rendered view in 2D; its side view is
  // rendered by the same camera as the front one, so it is never pitched against it.
  po.normalize.roll_correction_degrees = 45;
  po.normalize.pitch_correction_degrees = 45;
  po.normalize.profile_detector = false;  // the side view is rendered facing left
  if (!(s = PhotoPipeline::Create(head, po, &f->pipeline_)).ok()) return s;

  auto topo = std::make_shared<Topology>();
  const Mesh& m = head.mesh;
  const int nv = m.num_vertices();
  topo->neighbours.assign(nv, {});
  for (int fi = 0; fi < m.num_faces(); ++fi) {
    for (int k = 0; k < 3; ++k) {
      const int a = m.F(fi, k), b = m.F(fi, (k + 1) % 3);
      auto add = [&](int u, int v) {
        auto& n = topo->neighbours[u];
        if (std::find(n.begin(), n.end(), v) == n.end()) n.push_back(v);
      };
      add(a, b), add(b, a);
    }
  }
  topo->hair.assign(nv, 0);
  for (int v : PartVertices(m, {"hair"})) topo->hair[v] = 1;
  topo->skin.assign(nv, 0);
  for (int v : PartVertices(m, {"skin"})) topo->skin[v] = 1;
  for (int v : PartVertices(m, {"hair", "eye_l", "eye_r", "teeth_upper", "teeth_lower"}))
    topo->skin[v] = 0;  // shared boundary vertices belong to the held parts
  const Eigen::MatrixXd generic_normals = ComputeVertexNormals(m.V, m.F);
  for (const auto& p : head.points) topo->point_normal_z.push_back(generic_normals(p.vertex, 2));
  topo->feature_of_vertex.assign(nv, -1);
  for (size_t i = 0; i < head.points.size(); ++i)
    topo->feature_of_vertex[head.points[i].vertex] = static_cast<int>(i);
  // Held: the ears (skin within 12 mm of an ear point) and the back of the head (behind the ears).
  topo->held.assign(nv, 0);
  double ear_z = 0;
  int ears = 0;
  for (const auto& p : head.points) {
    if (p.group != "ears") continue;
    const Eigen::Vector3d e = m.V.row(p.vertex).transpose();
    ear_z += e.z(), ++ears;
    for (int v = 0; v < nv; ++v)
      if ((m.V.row(v).transpose() - e).norm() < 12.0) topo->held[v] = 1;
  }
  if (ears) ear_z /= ears;
  for (int v = 0; v < nv; ++v)
    if (ears && m.V(v, 2) < ear_z) topo->held[v] = 1;
  auto follower = [&](const std::vector<std::string>& parts, double radius) {
    Topology::Follower fo;
    fo.part = PartVertices(m, parts);
    if (fo.part.empty()) return;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int v : fo.part) c += m.V.row(v).transpose();
    c /= fo.part.size();
    for (int v = 0; v < nv; ++v)
      if (topo->skin[v] && (m.V.row(v).transpose() - c).norm() < radius) fo.skin_near.push_back(v);
    topo->followers.push_back(std::move(fo));
  };
  // Skin that touches the eyes or the teeth (lid margins, inner lips) takes no pull from the scan:
  // it keeps its place against those rigid parts and follows its neighbours (a scan with closed
  // eyes would otherwise pull the lids through the eyeballs).
  topo->no_data.assign(nv, 0);
  const std::vector<int> rigid = PartVertices(m, {"eye_l", "eye_r", "teeth_upper", "teeth_lower"});
  for (int v = 0; v < nv; ++v) {
    if (!topo->skin[v]) continue;
    for (int r : rigid)
      if ((m.V.row(v) - m.V.row(r)).squaredNorm() < 16.0) {  // 4 mm
        topo->no_data[v] = 1;
        break;
      }
  }
  follower({"eye_l"}, 20.0);
  follower({"eye_r"}, 20.0);
  follower({"teeth_upper", "teeth_lower"}, 30.0);
  f->topology_ = topo;
  *out = std::move(f);
  return Status::Ok();
}

Status ScanFitter::Clone(std::unique_ptr<ScanFitter>* out) const {
  std::unique_ptr<ScanFitter> f(new ScanFitter);
  f->head_ = head_;
  f->options_ = options_;
  f->topology_ = topology_;
  Status s = pipeline_->Clone(&f->pipeline_);
  if (!s.ok()) return s;
  *out = std::move(f);
  return Status::Ok();
}

struct ScanFitter::Views {
  Camera probe;  // the whole scan from the front, where the face was found
  Eigen::Vector4i box = Eigen::Vector4i::Zero();
  int winding = 0;  // +1 faces counter-clockwise seen from outside, -1 clockwise, 0 mixed
  Camera front, side;
  RenderResult front_rr, side_rr;  // lit, as the detectors expect
  double face_width = 0;           // scan units
  Eigen::Vector3d face_center = Eigen::Vector3d::Zero();
  double confidence = 0;
};

namespace {
// Which way the scan's faces wind, from the vertices a front view sees: their normals (from the
// face winding) should point toward the camera.
int Winding(const Mesh& scan, const Camera& cam, const RenderResult& rr) {
  const Eigen::MatrixXd N = ComputeVertexNormals(scan.V, scan.F);
  const Eigen::Vector3d toward = cam.rotation.row(2).transpose();
  const double tol = 2.0 / cam.pixels_per_unit;
  int pos = 0, neg = 0;
  for (int v = 0; v < scan.num_vertices(); ++v) {
    const Eigen::Vector3d p = scan.V.row(v).transpose();
    const Eigen::Vector2d px = cam.Project(p);
    const int x = static_cast<int>(px.x()), y = static_cast<int>(px.y());
    if (x < 0 || y < 0 || x >= rr.width || y >= rr.height || N.row(v).squaredNorm() == 0) continue;
    if (cam.Depth(p) > rr.DepthAt(x, y) + tol) continue;
    (N.row(v).dot(toward) > 0 ? pos : neg)++;
  }
  if (pos > 4 * neg) return 1;
  if (neg > 4 * pos) return -1;
  return 0;
}
}  // namespace

Status ScanFitter::Orient(const Mesh& scan, Eigen::Matrix3d* R_out, Views* views,
                          ScanFitSummary* summary) const {
  const Eigen::Vector3d about = ComputeBoundingBox(scan.V).center();
  const std::vector<Eigen::Matrix3d> candidates =
      options_.find_orientation ? AxisRotations()
                                : std::vector<Eigen::Matrix3d>{Eigen::Matrix3d::Identity()};
  double best = -1e300;
  Eigen::Matrix3d best_R = Eigen::Matrix3d::Identity();
  Eigen::Vector4i best_box = Eigen::Vector4i::Zero();
  Camera best_probe;
  for (size_t c = 0; c < candidates.size(); ++c) {
    const Mesh m = c == 0 ? scan : Transformed(scan, candidates[c], about);
    const Camera probe = FrameBox(ComputeBoundingBox(m.V), View::kFront, 512, 512, 1.05);
    RenderResult rr;
    RenderOptions lit = StudioLighting();
    lit.samples = 1;  // enough to find a face
    Status s = renderer()->Render(m, probe, lit, &rr);
    if (!s.ok()) return s;
    const auto faces = pipeline_->normalizer().FindFaces(rr.color);
    if (!faces.empty() && faces[0].confidence > best) {
      best = faces[0].confidence;
      best_R = candidates[c];
      best_box = faces[0].box;
      best_probe = probe;
      views->winding = Winding(m, probe, rr);
    }
    if (c == 0 && best > 0) break;  // the scan's own axes show a face: the convention holds
    if (c == 0) summary->orientation_searched = true;
  }
  if (best == -1e300) {
    return Status::ProcessingError(
        "no frontal face found in the scan's front view, nor in any axis-aligned orientation");
  }
  *R_out = best_R;
  summary->face_confidence = best;
  views->probe = best_probe;
  views->box = best_box;
  return Status::Ok();
}

Status ScanFitter::Frame(const Mesh& scan, const Eigen::Vector4i& box, const Camera& probe,
                         Views* v) const {
  const Eigen::Vector2d box_centre(box[0] + box[2] / 2.0, box[1] + box[3] / 2.0);
  v->face_width = box[2] / probe.pixels_per_unit;
  v->face_center = Unproject(probe, box_centre);
  const BoundingBox bb = ComputeBoundingBox(scan.V);
  // The framing of the studio photos the detectors were calibrated on: the head about half the
  // picture wide, the face a little below the centre.
  const double view = 2.5 * v->face_width;
  const int size = options_.render_size;
  for (View which : {View::kFront, View::kSide}) {
    Camera cam = FrameBox(bb, which, size, size, 1.1);
    cam.pixels_per_unit = size / view;
    cam.center = {v->face_center.x(), v->face_center.y() + 0.05 * v->face_width,
                  bb.max.z() - 1.0 * v->face_width};
    (which == View::kFront ? v->front : v->side) = cam;
    RenderOptions lit = StudioLighting();
    lit.cull_back_faces = v->winding != 0;
    lit.albedo = true;  // the unlit colour of the same pass, for the texture
    Status s =
        renderer()->Render(scan, cam, lit, which == View::kFront ? &v->front_rr : &v->side_rr);
    if (!s.ok()) return s;
  }
  return Status::Ok();
}

Status ScanFitter::Run(const Mesh& scan_in, ScanHead* out) const {
  if (scan_in.num_faces() == 0) return Status::InputError("the scan has no faces");
  Status s = ValidateMesh(scan_in, "scan");
  if (!s.ok()) return Status::InputError(s.message());
  ScanHead r;
  ScanFitSummary& sum = r.summary;
  PhotoHead& h = r.head;
  auto t = std::chrono::steady_clock::now();

  // 1-2. Orientation, framing, the lit views.
  Views views;
  Eigen::Matrix3d R;
  if (!(s = Orient(scan_in, &R, &views, &sum)).ok()) return s;
  const Eigen::Vector3d about = ComputeBoundingBox(scan_in.V).center();
  Mesh scan = R.isIdentity() ? scan_in : Transformed(scan_in, R, about);
  if (views.winding < 0) {  // faces wound inside out: turned so that culling works
    scan.F.col(1).swap(scan.F.col(2));
    if (scan.FUV.rows()) scan.FUV.col(1).swap(scan.FUV.col(2));
    views.winding = 1;
  }
  scan.N = ComputeVertexNormals(scan.V, scan.F);  // once, for every view rendered below
  if (!(s = Frame(scan, views.box, views.probe, &views)).ok()) return s;
  h.seconds["views"] = Since(t);
  // The face the probe view found, in the front view (the detector need not run again).
  auto box_in_front = [](const Views& v, const Eigen::Vector4i& b) {
    const Eigen::Vector2d a = v.front.Project(Unproject(v.probe, Eigen::Vector2d(b[0], b[1])));
    const Eigen::Vector2d c =
        v.front.Project(Unproject(v.probe, Eigen::Vector2d(b[0] + b[2], b[1] + b[3])));
    return Eigen::Vector4i(
        static_cast<int>(std::lround(a.x())), static_cast<int>(std::lround(a.y())),
        static_cast<int>(std::lround(c.x() - a.x())), static_cast<int>(std::lround(c.y() - a.y())));
  };
  Eigen::Vector4i front_box = box_in_front(views, views.box);
  // Normalization only: the features are found once the side frame is made exact (below).
  auto normalize = [&](PhotoHead* ph) {
    const auto t0 = std::chrono::steady_clock::now();
    const Status st = pipeline_->normalizer().Normalize(
        *head_, views.front_rr.color, views.side_rr.color, &ph->photos, &front_box);
    ph->seconds["normalize"] += Since(t0);
    return st;
  };
  if (!(s = normalize(&h)).ok()) return s;
  // A rolled head is turned upright about the view axis through the face, and looked at again.
  const double roll = h.photos.front_m.roll_degrees;
  if (std::abs(roll) > 1.5) {
    const Eigen::Matrix3d Rz =
        Eigen::AngleAxisd(roll * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    scan = Transformed(scan, Rz, views.face_center);
    scan.N = ComputeVertexNormals(scan.V, scan.F);
    R = Rz * R;
    sum.roll_degrees = roll;
    views.box = h.photos.front_m.face_box;
    views.probe = views.front;
    if (!(s = Frame(scan, views.box, views.probe, &views)).ok()) return s;
    front_box = box_in_front(views, views.box);
    PhotoHead again;
    again.seconds = h.seconds;
    if (!(s = normalize(&again)).ok()) return s;
    h = std::move(again);
  }
  sum.orientation = R;
  if (h.photos.side_frame.mirrored)
    return Status::ProcessingError("the scan's side view was taken for a right profile");

  // The side frame made to agree exactly with the front one (one camera scale, shared rows),
  // keeping the depth it gave the nose tip; then the scan maps into the frames by a similarity.
  ViewFrame& ff = h.photos.front_frame;
  ViewFrame& sf = h.photos.side_frame;
  const Eigen::Vector2d nose = h.photos.side_m.nose_tip;
  const double z_nose = sf.ToModel(nose).x();
  sf.mm_per_pixel = ff.mm_per_pixel;
  sf.y0 = ff.y0;
  sf.origin.y() = ff.origin.y();
  sf.origin.x() = nose.x() - z_nose / (sf.h_sign * sf.mm_per_pixel);
  // The feature points, in the exact frames (the side points are found at the heights they give).
  const auto t_features = std::chrono::steady_clock::now();
  if (!(s = DetectPhotoFeatures(*head_, h.photos, &h.features, pipeline_->options().features)).ok())
    return s;
  h.seconds["features"] = Since(t_features);
  auto to_frame = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d a = ff.ToModel(views.front.Project(p));
    const Eigen::Vector2d b = sf.ToModel(views.side.Project(p));
    return Eigen::Vector3d(a.x(), a.y(), b.x());
  };
  const Eigen::Vector3d o = to_frame(Eigen::Vector3d::Zero());
  r.scan_to_frame.scale = to_frame(Eigen::Vector3d::UnitX()).x() - o.x();
  r.scan_to_frame.translation = o;
  const Eigen::MatrixXd Sf = r.scan_to_frame.Apply(scan.V);
  const double mm_px = ff.mm_per_pixel;  // frame units per pixel

  // 3. Feature points: depth of the front points from the scan, side points the scan supports.
  t = std::chrono::steady_clock::now();
  std::vector<FeatureObservation> obs =
      h.features.Observations(h.photos, &pipeline_->calibration());
  const int nv = scan.num_vertices();
  std::vector<char> used(nv, 0);
  for (int f = 0; f < scan.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) used[scan.F(f, k)] = 1;
  // The scan's surface index, built once: here in the scan's coordinates (its open boundary),
  // moved into the head's space for the fit below.
  SurfaceIndex surface;
  if (!(s = SurfaceIndex::Build(scan.V, scan.F, &surface)).ok())
    return Status::InputError("scan: " + s.message());
  {
    // Samples farther than this from a point (frame units) do not say where it is.
    const double reach = std::max(1.5 * surface.mean_edge() * r.scan_to_frame.scale, 3 * mm_px);
    // Vertices the front view sees: in front of the depth buffer's surface, within 2 pixels.
    std::vector<int> visible;
    const double tol = 2.0 / views.front.pixels_per_unit;
    for (int v = 0; v < nv; ++v) {
      if (!used[v]) continue;
      const Eigen::Vector3d p = scan.V.row(v).transpose();
      const Eigen::Vector2d px = views.front.Project(p);
      const int x = static_cast<int>(px.x()), y = static_cast<int>(px.y());
      if (x < 0 || y < 0 || x >= views.front_rr.width || y >= views.front_rr.height) continue;
      if (views.front.Depth(p) <= views.front_rr.DepthAt(x, y) + tol) visible.push_back(v);
    }
    Eigen::MatrixX2d xy(visible.size(), 2);
    for (size_t i = 0; i < visible.size(); ++i) xy.row(i) = Sf.row(visible[i]).head<2>();
    PlanarNeighbours front_tree;
    front_tree.Build(xy);
    // The side view shows the subject's left half (and the midline).
    double mid = 0;
    int mids = 0;
    for (size_t i = 0; i < obs.size(); ++i)
      if (obs[i].in_front && head_->points[i].mirror.empty()) mid += obs[i].front.x(), ++mids;
    mid = mids ? mid / mids : 0;
    std::vector<int> left;
    for (int v = 0; v < nv; ++v)
      if (used[v] && Sf(v, 0) >= mid - 2 * mm_px) left.push_back(v);
    Eigen::MatrixX2d zy(left.size(), 2);
    for (size_t i = 0; i < left.size(); ++i) zy.row(i) << Sf(left[i], 2), Sf(left[i], 1);
    PlanarNeighbours side_tree;
    side_tree.Build(zy);
    for (int v = 0; v < nv && !sum.open_scan; ++v)
      sum.open_scan = used[v] && surface.BoundaryVertex(v);
    // Does the scan cover the back of the head? A frontal range scan has almost no surface facing
    // away from its camera.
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
    sum.covers_back = away > 0.25 * toward;
    std::vector<int> idx;
    std::vector<double> d2, z;
    for (size_t i = 0; i < obs.size(); ++i) {
      FeatureObservation& o = obs[i];
      const bool ear = head_->points[i].group == "ears";
      if (o.in_side && !sum.covers_back && topology_->point_normal_z[i] < 0) {
        o.in_side = false;  // the back of the head: the scan has none of it
        ++sum.side_points_dropped;
      }
      if (o.in_side) {
        side_tree.Find(o.side, 4, &idx, &d2);
        int on_boundary = 0;
        for (int j : idx) on_boundary += surface.BoundaryVertex(left[j]);
        if (idx.empty() || d2[0] > reach * reach ||
            2 * on_boundary > static_cast<int>(idx.size())) {
          o.in_side = false;
          ++sum.side_points_dropped;
        }
      }
      if (!o.in_front || ear) continue;
      front_tree.Find(o.front, options_.depth_neighbours, &idx, &d2);
      if (idx.empty() || d2[0] > reach * reach) continue;
      z.clear();
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      for (size_t k = 0; k < idx.size(); ++k) {
        z.push_back(Sf(visible[idx[k]], 2));
        n += scan.N.row(visible[idx[k]]).transpose() / std::max(d2[k], 1e-12);
      }
      // Where the surface turns away from the front view (the silhouette: face outline, top of
      // the head) a front depth says little; the side view or the relation gives those.
      if (n.normalized().z() < 0.5) {
        ++sum.grazing_points;
        continue;
      }
      o.in_side = true;
      o.side = {InverseSquareDistance(d2, z), o.front.y()};
      ++sum.front_depths;
    }
  }
  // Without the back of the head the depth relation is fitted on the face alone; its slope would
  // stretch the back of the head it is extrapolated to, so it keeps the width's slope.
  FeaturePoints3dOptions points = pipeline_->options().points;
  if (!sum.covers_back) points.fit_depth_scale = false;
  // The scan gives the face's depths itself; the profile's relief is for photos.
  points.profile_relief_mm = 0;
  if (!(s = pipeline_->Points(obs, &h, &points)).ok()) return s;
  h.seconds["points"] = Since(t);

  // 4. Coarse fit.
  t = std::chrono::steady_clock::now();
  h.mesh = pipeline_->fitter().Fit(h.fitted_points);
  r.coarse = h.mesh.V;
  h.seconds["deform"] = Since(t);

  // 5-6. Fine fit and refinement against the scan in the head's space.
  r.scan_in_head = h.to_generic.Apply(Sf);
  surface.ApplySimilarity(r.scan_to_frame.scale, r.scan_to_frame.translation);
  surface.ApplySimilarity(h.to_generic.scale, h.to_generic.translation);
  Eigen::MatrixXd V = r.coarse;
  t = std::chrono::steady_clock::now();
  if (options_.fine_fit) FineFit(surface, r.coarse, &V, &sum);
  r.fine = V;
  h.seconds["fine_fit"] = Since(t);
  t = std::chrono::steady_clock::now();
  if (options_.refine) Refine(surface, views.winding != 0, r.coarse, &V, &sum);
  // Eyes and teeth follow the lids and lips rigidly.
  for (const auto& fo : topology_->followers) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    for (int v : fo.skin_near) d += (V.row(v) - r.coarse.row(v)).transpose();
    if (!fo.skin_near.empty()) d /= fo.skin_near.size();
    for (int v : fo.part) V.row(v) = r.coarse.row(v) + d.transpose();
  }
  h.mesh.V = V;
  h.mesh.N.resize(0, 3);
  if (options_.refine) h.seconds["refine"] = Since(t);

  // 7. Texture from the views' unlit colours (the scan's albedo), through the photo path's
  // mosaic; what the views do not cover is filled.
  t = std::chrono::steady_clock::now();
  auto coverage = [](const RenderResult& rr) {
    Image c(rr.width, rr.height, 1, 0.f);
    for (int y = 0; y < rr.height; ++y)
      for (int x = 0; x < rr.width; ++x) c.at(x, y, 0) = rr.Covered(x, y) ? 1.f : 0.f;
    return c;
  };
  h.photos.front = std::move(views.front_rr.albedo);
  h.photos.front_coverage = coverage(views.front_rr);
  h.photos.side = std::move(views.side_rr.albedo);
  h.photos.side_coverage = coverage(views.side_rr);
  h.seconds["views"] += Since(t);
  if (!(s = pipeline_->Texture(&h)).ok()) return s;
  h.warnings = h.photos.warnings;
  for (const auto& w : h.points3d.warnings) h.warnings.push_back(w);
  if (sum.orientation_searched)
    h.warnings.push_back("the scan was not in the y-up, face-toward-+z convention; reoriented");
  *out = std::move(r);
  return Status::Ok();
}

void ScanFitter::FineFit(const SurfaceIndex& surface, const Eigen::MatrixXd& coarse,
                         Eigen::MatrixXd* V_out, ScanFitSummary* sum) const {
  const Topology& topo = *topology_;
  const Mesh& m = head_->mesh;
  Eigen::MatrixXd& V = *V_out;
  const Eigen::MatrixXd normals = ComputeVertexNormals(coarse, m.F);
  // 1. Feature points whose DFFD position lies near the scan (rejects hair and ears), on the
  // front of the face (the triangulation is in the front projection).
  std::vector<int> keep;
  std::vector<Eigen::Vector3d> on_scan;
  for (size_t i = 0; i < head_->points.size(); ++i) {
    const int v = head_->points[i].vertex;
    if (head_->points[i].group == "ears" || !topo.skin[v] || topo.held[v] || normals(v, 2) < 0.1)
      continue;
    const SurfaceIndex::Hit hit = surface.Closest(coarse.row(v).transpose());
    if (hit.distance > options_.fine_tolerance_mm || hit.on_boundary) continue;
    keep.push_back(v);
    on_scan.push_back(hit.point);
  }
  sum->reliable_points = static_cast<int>(keep.size());
  if (keep.size() < 3) return;
  // 2. Their Delaunay triangles in the front (x, y) projection.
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
  struct Tri {
    int k[3];
    double area;
  };
  std::vector<Tri> tris;
  double mean_area = 0;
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
    mean_area += tri.area;
    tris.push_back(tri);
  }
  sum->fine_triangles = static_cast<int>(tris.size());
  if (tris.empty()) return;
  mean_area /= tris.size();
  std::vector<Tri> big;
  for (const auto& t : tris)
    if (t.area > mean_area) big.push_back(t);
  sum->fine_big_triangles = static_cast<int>(big.size());
  // 3. Skin vertices inside a big triangle (barycentric test on the triangle's plane, close to
  // it); a vertex in two takes the one it is deepest inside.
  std::vector<int> tri_of(m.num_vertices(), -1);
  for (int v = 0; v < m.num_vertices(); ++v) {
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
  // 4. Projection onto the scan along the axis the triangle's normal picks.
  std::vector<int> near;
  std::vector<std::pair<double, double>> cand;  // (squared 2D distance, free coordinate)
  std::vector<double> d2, val;
  for (int v = 0; v < m.num_vertices(); ++v) {
    if (tri_of[v] < 0) continue;
    const Tri& t = big[tri_of[v]];
    const Eigen::Vector3d a = coarse.row(keep[t.k[0]]), b = coarse.row(keep[t.k[1]]),
                          c = coarse.row(keep[t.k[2]]);
    int axis = 0;
    (b - a).cross(c - a).cwiseAbs().maxCoeff(&axis);
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    const Eigen::Vector3d p = coarse.row(v).transpose();
    surface.Within(p, options_.fine_radius_mm, &near);
    if (near.empty()) continue;
    cand.clear();
    for (int q : near) {
      const double du = surface.V()(q, u) - p[u], dw = surface.V()(q, w) - p[w];
      cand.emplace_back(du * du + dw * dw, surface.V()(q, axis));
    }
    const size_t n = std::min<size_t>(options_.depth_neighbours, cand.size());
    std::partial_sort(cand.begin(), cand.begin() + n, cand.end());
    d2.clear(), val.clear();
    for (size_t k = 0; k < n; ++k) d2.push_back(cand[k].first), val.push_back(cand[k].second);
    V(v, axis) = InverseSquareDistance(d2, val);
    ++sum->fine_vertices;
  }
  // 5. The kept feature vertices take their scan positions.
  for (size_t k = 0; k < keep.size(); ++k) V.row(keep[k]) = on_scan[k].transpose();
}

void ScanFitter::Refine(const SurfaceIndex& surface, bool oriented, const Eigen::MatrixXd& coarse,
                        Eigen::MatrixXd* V_out, ScanFitSummary* sum) const {
  const Topology& topo = *topology_;
  const Mesh& m = head_->mesh;
  Eigen::MatrixXd& V = *V_out;
  const int nv = m.num_vertices();
  std::vector<double> X(3 * static_cast<size_t>(nv));
  for (int v = 0; v < nv; ++v)
    for (int d = 0; d < 3; ++d) X[3 * v + d] = V(v, d);
  // Skin and hair move (eyes and teeth follow afterwards); the skin the scan may pull is
  // `pulled`; hair, the ears and the back of the head are held to their DFFD places by a soft
  // anchor, so that the pulled face blends into them instead of ending in a step.
  std::vector<char> movable(nv, 0), pulled(nv, 0);
  int movable_count = 0;
  for (int v = 0; v < nv; ++v) {
    movable[v] = topo.skin[v] || topo.hair[v];
    movable_count += pulled[v] = topo.skin[v] && !topo.held[v] && !topo.no_data[v];
  }
  // Faces of pulled vertices only: the scan points pull on these.
  std::vector<int> fit_faces;
  for (int f = 0; f < m.num_faces(); ++f)
    if (pulled[m.F(f, 0)] && pulled[m.F(f, 1)] && pulled[m.F(f, 2)]) fit_faces.push_back(f);
  Eigen::MatrixXi Ffit(fit_faces.size(), 3);
  for (size_t i = 0; i < fit_faces.size(); ++i) Ffit.row(i) = m.F.row(fit_faces[i]);
  // Scan samples (at most 20000, evenly strided), off the scan's boundary.
  std::vector<int> samples;
  const int stride = std::max<int>(1, static_cast<int>(surface.V().rows() / 20000));
  for (int q = 0; q < surface.V().rows(); q += stride)
    if (!surface.BoundaryVertex(q)) samples.push_back(q);
  // The Laplacian of the coarse (DFFD) shape: the generic head's smooth local detail. Not the fine
  // fit's: its inverse-distance projections leave small terraces that would be kept as detail.
  std::vector<Eigen::Vector3d> delta(nv, Eigen::Vector3d::Zero());
  for (int v = 0; v < nv; ++v) {
    const auto& nb = topo.neighbours[v];
    if (!movable[v] || nb.empty()) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int j : nb) mean += coarse.row(j).transpose();
    delta[v] = coarse.row(v).transpose() - mean / nb.size();
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::CGNR;
  so.preconditioner_type = ceres::JACOBI;
  so.max_linear_solver_iterations = 1000;
  so.eta = 1e-4;
  // The problem is linear for fixed closest points: one Gauss-Newton step (a trust region too
  // large to bind) solves it.
  so.max_num_iterations = 1;
  so.initial_trust_region_radius = 1e16;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  // Surfaces pull only when they face the same way (within 60 degrees): with the scan's winding
  // known, the inside of the lips or the nostrils never pulls the outside of the head.
  auto agree = [oriented](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return (oriented ? a.dot(b) : std::abs(a.dot(b))) > 0.5;
  };
  std::vector<Correspondence> corr(nv);
  std::vector<ScanPointCost::Sample> pulls;
  Eigen::MatrixXd cur = V;
  for (int round = 0; round < options_.refine_rounds; ++round) {
    ceres::Problem problem;
    // Head vertices toward their closest scan points.
    const Eigen::MatrixXd normals = ComputeVertexNormals(cur, m.F);
    for (int v = 0; v < nv; ++v) {
      if (!movable[v] || topo.neighbours[v].empty()) continue;
      if (pulled[v]) {
        const SurfaceIndex::Hit hit = surface.Closest(cur.row(v).transpose());
        const bool pull = hit.distance < options_.refine_max_distance_mm && !hit.on_boundary &&
                          agree(hit.normal, normals.row(v).transpose());
        corr[v] = {hit.point, hit.normal, pull ? 1.0 : 0.0};
        if (pull)
          problem.AddResidualBlock(new DataCost(&corr[v], options_.refine_point_weight), nullptr,
                                   &X[3 * v]);
      } else if (topo.held[v] || topo.hair[v]) {
        problem.AddResidualBlock(
            new AnchorCost(coarse.row(v).transpose(), options_.refine_hold_weight), nullptr,
            &X[3 * v]);
      }
      std::vector<double*> blocks{&X[3 * v]};
      for (int j : topo.neighbours[v]) blocks.push_back(&X[3 * j]);
      problem.AddResidualBlock(new LaplacianCost(static_cast<int>(topo.neighbours[v].size()),
                                                 delta[v], options_.refine_smoothness),
                               nullptr, blocks);
    }
    // Scan points toward their closest points on the head (the other direction: the head's
    // triangles, not only its vertices, come to lie on the scan).
    SurfaceIndex head_surface;
    if (!fit_faces.empty() && SurfaceIndex::Build(cur, Ffit, &head_surface).ok()) {
      pulls.clear();
      for (int q : samples) {
        const Eigen::Vector3d p = surface.V().row(q).transpose();
        const SurfaceIndex::Hit hit = head_surface.Closest(p);
        if (hit.distance > options_.refine_max_distance_mm || hit.on_boundary) continue;
        const Eigen::Vector3d n = surface.N().row(q).transpose();
        if (!agree(n, hit.normal)) continue;
        pulls.push_back({p, n, hit.bary, Ffit.row(hit.face)});
      }
      const double w = pulls.empty() ? 0.0 : static_cast<double>(movable_count) / pulls.size();
      for (const auto& pl : pulls)
        problem.AddResidualBlock(new ScanPointCost(pl, w, options_.refine_point_weight), nullptr,
                                 &X[3 * pl.face[0]], &X[3 * pl.face[1]], &X[3 * pl.face[2]]);
    }
    for (int v = 0; v < nv; ++v)
      if (!movable[v] && problem.HasParameterBlock(&X[3 * v]))
        problem.SetParameterBlockConstant(&X[3 * v]);
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    for (int v = 0; v < nv; ++v)
      for (int d = 0; d < 3; ++d) cur(v, d) = X[3 * v + d];
  }
  double ss = 0;
  int n = 0;
  for (int v = 0; v < nv; ++v) {
    if (!pulled[v] || corr[v].weight == 0) continue;
    const SurfaceIndex::Hit hit = surface.Closest(cur.row(v).transpose());
    ss += hit.distance * hit.distance, ++n;
  }
  sum->refined_vertices = n;
  sum->refine_rms_mm = n ? std::sqrt(ss / n) : 0;
  V = cur;
}

}  // namespace headclone
