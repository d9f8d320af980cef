#include "rangefit/range_fit.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>

#include <tbb/parallel_for.h>

#include "render/studio_photos.h"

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
    return Status::InvalidArgument(
        "refinement weights: smoothness and hold must be positive, the point weight >= 0");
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
  // The refinement's normal equations (see Refine), precomputed: the unknowns are the movable
  // vertices' coordinates, interleaved (3 i + axis).
  std::vector<char> movable, pulled;  // skin and hair move; the skin the scan may pull
  std::vector<char> anchored;         // not pulled, held softly to the DFFD: hair, ears, back
  int pulled_count = 0;
  std::vector<int> unknown;    // per vertex: its index among the unknowns, or -1
  std::vector<int> fit_faces;  // faces of pulled vertices only (scan points pull on these)
  Eigen::MatrixXi Ffit;
  Eigen::SparseMatrix<double> H0;  // lower triangle: the Laplacian and hold terms, full pattern
  std::vector<int> diag_at;        // per unknown vertex, 3 x 3: index into H0's values, or -1
  std::vector<int> face_at;        // per fit face, 3 x 3 vertex pairs of 3 x 3: the same
};

namespace {
// Index of (row, col) among a column-major sparse matrix's stored values, or -1.
int ValueIndex(const Eigen::SparseMatrix<double>& M, int row, int col) {
  const int* begin = M.innerIndexPtr() + M.outerIndexPtr()[col];
  const int* end = M.innerIndexPtr() + M.outerIndexPtr()[col + 1];
  const int* it = std::lower_bound(begin, end, row);
  return it != end && *it == row ? static_cast<int>(it - M.innerIndexPtr()) : -1;
}

// Relative residual of each round's solve. The fits it gives have the accuracy figures of an
// exact solve (a sparse Cholesky factorization: 0.3-0.5 s a round here, against about 15 ms).
constexpr double kRefineTolerance = 1e-6;
// Iterations a round's solve may take before it stops short of its tolerance (counted in
// ScanFitSummary::refine_capped_rounds).
constexpr int kRefineMaxIterations = 2000;

// Conjugate gradients on a symmetric positive definite matrix stored as its lower triangle (3 x 3
// blocks, `diag_at` as in the Topology), preconditioned by the inverses of its diagonal blocks,
// from the guess in *x until |b - A x| <= tolerance |b|. Returns the iterations used.
int BlockJacobiCg(const Eigen::SparseMatrix<double>& A, const std::vector<int>& diag_at,
                  const Eigen::VectorXd& b, double tolerance, int max_iterations,
                  Eigen::VectorXd* x_inout) {
  const int n = static_cast<int>(A.rows()), blocks = n / 3;
  const double* val = A.valuePtr();
  const int* row = A.innerIndexPtr();
  const int* outer = A.outerIndexPtr();
  auto multiply = [&](const Eigen::VectorXd& in, Eigen::VectorXd* out) {
    out->setZero();
    for (int c = 0; c < n; ++c) {
      double acc = 0;
      for (int k = outer[c]; k < outer[c + 1]; ++k) {
        const int r = row[k];
        (*out)[r] += val[k] * in[c];
        if (r != c) acc += val[k] * in[r];
      }
      (*out)[c] += acc;
    }
  };
  std::vector<Eigen::Matrix3d> inverse(blocks);
  for (int i = 0; i < blocks; ++i) {
    Eigen::Matrix3d B;
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c <= a; ++c) B(a, c) = B(c, a) = val[diag_at[9 * i + 3 * a + c]];
    inverse[i] = B.inverse();
  }
  auto precondition = [&](const Eigen::VectorXd& r, Eigen::VectorXd* z) {
    for (int i = 0; i < blocks; ++i) z->segment<3>(3 * i) = inverse[i] * r.segment<3>(3 * i);
  };
  Eigen::VectorXd& x = *x_inout;
  Eigen::VectorXd r(n), z(n), p(n), q(n);
  multiply(x, &q);
  r = b - q;
  const double stop = tolerance * tolerance * b.squaredNorm();
  precondition(r, &z);
  p = z;
  double rz = r.dot(z);
  int it = 0;
  for (; it < max_iterations && r.squaredNorm() > stop; ++it) {
    multiply(p, &q);
    const double alpha = rz / p.dot(q);
    x += alpha * p;
    r -= alpha * q;
    precondition(r, &z);
    const double rz_next = r.dot(z);
    p = z + (rz_next / rz) * p;
    rz = rz_next;
  }
  return it;
}
}  // namespace

void ScanFitter::PrecomputeRefinement(Topology* topo) const {
  const Mesh& m = head_->mesh;
  const int nv = m.num_vertices();
  topo->movable.assign(nv, 0);
  topo->pulled.assign(nv, 0);
  topo->anchored.assign(nv, 0);
  topo->unknown.assign(nv, -1);
  int n = 0;
  for (int v = 0; v < nv; ++v) {
    topo->movable[v] = (topo->skin[v] || topo->hair[v]) && !topo->neighbours[v].empty();
    topo->pulled[v] = topo->movable[v] && topo->skin[v] && !topo->held[v] && !topo->no_data[v];
    topo->anchored[v] = topo->movable[v] && !topo->pulled[v] && (topo->held[v] || topo->hair[v]);
    topo->pulled_count += topo->pulled[v];
    if (topo->movable[v]) topo->unknown[v] = n++;
  }
  for (int f = 0; f < m.num_faces(); ++f)
    if (topo->pulled[m.F(f, 0)] && topo->pulled[m.F(f, 1)] && topo->pulled[m.F(f, 2)])
      topo->fit_faces.push_back(f);
  topo->Ffit.resize(topo->fit_faces.size(), 3);
  for (size_t i = 0; i < topo->fit_faces.size(); ++i)
    topo->Ffit.row(i) = m.F.row(topo->fit_faces[i]);
  // Constant terms: smoothness * sum_v (x_v - mean of its neighbours)^2 per axis, and the holds of
  // hair, ears and the back of the head. Zeros complete the pattern of the per-round terms.
  std::vector<Eigen::Triplet<double>> t;
  auto add = [&](int vi, int vj, int a, int b, double w) {  // lower triangle only
    const int r = 3 * vi + a, c = 3 * vj + b;
    if (r >= c) t.emplace_back(r, c, w);
  };
  const double ws = options_.refine_smoothness, wh = options_.refine_hold_weight;
  for (int v = 0; v < nv; ++v) {
    if (!topo->movable[v]) continue;
    const auto& nb = topo->neighbours[v];
    std::vector<std::pair<int, double>> row{{v, 1.0}};
    for (int j : nb) row.emplace_back(j, -1.0 / nb.size());
    for (const auto& [i, ci] : row)
      for (const auto& [j, cj] : row)
        if (topo->unknown[i] >= 0 && topo->unknown[j] >= 0)
          for (int a = 0; a < 3; ++a) add(topo->unknown[i], topo->unknown[j], a, a, ws * ci * cj);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        add(topo->unknown[v], topo->unknown[v], a, b, topo->anchored[v] && a == b ? wh : 0);
  }
  for (int f : topo->fit_faces)
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < 3; ++l)
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b)
            add(topo->unknown[m.F(f, k)], topo->unknown[m.F(f, l)], a, b, 0);
  topo->H0.resize(3 * n, 3 * n);
  topo->H0.setFromTriplets(t.begin(), t.end());
  topo->diag_at.assign(9 * static_cast<size_t>(n), -1);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b <= a; ++b)
        topo->diag_at[9 * i + 3 * a + b] = ValueIndex(topo->H0, 3 * i + a, 3 * i + b);
  topo->face_at.assign(81 * topo->fit_faces.size(), -1);
  for (size_t fi = 0; fi < topo->fit_faces.size(); ++fi)
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < 3; ++l) {
        const int ik = topo->unknown[topo->Ffit(fi, k)], il = topo->unknown[topo->Ffit(fi, l)];
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b)
            if (3 * ik + a >= 3 * il + b)
              topo->face_at[81 * fi + 27 * k + 9 * l + 3 * a + b] =
                  ValueIndex(topo->H0, 3 * ik + a, 3 * il + b);
      }
}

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
  f->PrecomputeRefinement(topo.get());
  f->topology_ = topo;
  *out = std::move(f);
  return Status::Ok();
}

Status ScanFitter::Clone(std::unique_ptr<ScanFitter>* out, int render_display) const {
  std::unique_ptr<ScanFitter> f(new ScanFitter);
  f->head_ = head_;
  f->options_ = options_;
  f->topology_ = topology_;
  Status s = pipeline_->Clone(&f->pipeline_, render_display);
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
    lit.samples = 1;         // enough to find a face
    lit.max_anisotropy = 1;  // (anisotropic filtering would double the probe's time)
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
    // The side view without anti-aliasing: its texture is the sharper for it (the resolve blends
    // backdrop into the silhouette's and the profile's pixels: side PSNR 34.1 -> 36.7 dB on the
    // front scan) and the fit is as close. The front view keeps it: its landmarks and snakes
    // are the more exact for it (face median 0.205 mm against 0.217 mm).
    if (which == View::kSide) lit.samples = 1;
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
  const int n = static_cast<int>(topo.H0.rows()) / 3;
  const double ws = options_.refine_smoothness, wh = options_.refine_hold_weight,
               wp = options_.refine_point_weight;
  // Scan samples (at most 20000, evenly strided), off the scan's boundary.
  std::vector<int> samples;
  const int stride = std::max<int>(1, static_cast<int>(surface.V().rows() / 20000));
  for (int q = 0; q < surface.V().rows(); q += stride)
    if (!surface.BoundaryVertex(q)) samples.push_back(q);
  // The right-hand side's constant part. The Laplacian keeps the coarse (DFFD) shape's: the
  // generic head's smooth local detail, not the fine fit's terraces. Vertices that do not move
  // (eyes, teeth) enter at their places.
  Eigen::VectorXd rhs0 = Eigen::VectorXd::Zero(3 * n);
  for (int v = 0; v < nv; ++v) {
    if (!topo.movable[v]) continue;
    const auto& nb = topo.neighbours[v];
    Eigen::Vector3d mean = Eigen::Vector3d::Zero(), fixed = Eigen::Vector3d::Zero();
    for (int j : nb) {
      mean += coarse.row(j).transpose();
      if (topo.unknown[j] < 0) fixed -= V.row(j).transpose() / nb.size();
    }
    const Eigen::Vector3d r = coarse.row(v).transpose() - mean / nb.size() - fixed;
    rhs0.segment<3>(3 * topo.unknown[v]) += ws * r;
    for (int j : nb)
      if (topo.unknown[j] >= 0) rhs0.segment<3>(3 * topo.unknown[j]) -= ws / nb.size() * r;
    if (topo.anchored[v]) rhs0.segment<3>(3 * topo.unknown[v]) += wh * coarse.row(v).transpose();
  }
  // Surfaces pull only when they face the same way (within 60 degrees): with the scan's winding
  // known, the inside of the lips or the nostrils never pulls the outside of the head.
  auto agree = [oriented](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return (oriented ? a.dot(b) : std::abs(a.dot(b))) > 0.5;
  };
  // Each round is linear for its closest points: its normal equations, on the precomputed
  // pattern, solved by conjugate gradients from the last round's shape.
  Eigen::SparseMatrix<double> H = topo.H0;
  Eigen::VectorXd rhs(3 * n);
  std::vector<char> pulling(nv, 0);
  std::vector<SurfaceIndex::Hit> hits(nv), sample_hits;
  Eigen::MatrixXd cur = V;
  for (int round = 0; round < options_.refine_rounds; ++round) {
    std::copy(topo.H0.valuePtr(), topo.H0.valuePtr() + topo.H0.nonZeros(), H.valuePtr());
    rhs = rhs0;
    double* h = H.valuePtr();
    // Head vertices toward their closest scan points: point-to-plane plus a point-to-point share,
    // (n n^T + wp I) (x - p).
    const Eigen::MatrixXd normals = ComputeVertexNormals(cur, m.F);
    tbb::parallel_for(0, nv, [&](int v) {  // the queries in parallel, the sums in order
      if (topo.pulled[v]) hits[v] = surface.Closest(cur.row(v).transpose());
    });
    for (int v = 0; v < nv; ++v) {
      if (!topo.pulled[v]) continue;
      const SurfaceIndex::Hit& hit = hits[v];
      pulling[v] = hit.distance < options_.refine_max_distance_mm && !hit.on_boundary &&
                   agree(hit.normal, normals.row(v).transpose());
      if (!pulling[v]) continue;
      const Eigen::Matrix3d M =
          hit.normal * hit.normal.transpose() + wp * Eigen::Matrix3d::Identity();
      const int i = topo.unknown[v];
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b <= a; ++b) h[topo.diag_at[9 * i + 3 * a + b]] += M(a, b);
      rhs.segment<3>(3 * i) += M * hit.point;
    }
    // Scan points toward their closest points on the head (the other direction: the head's
    // triangles, not only its vertices, come to lie on the scan), weighted so that both
    // directions count alike.
    SurfaceIndex head_surface;
    if (!topo.fit_faces.empty() && SurfaceIndex::Build(cur, topo.Ffit, &head_surface).ok()) {
      struct Pull {
        Eigen::Vector3d point, normal, bary;
        int face;
      };
      std::vector<Pull> pulls;
      sample_hits.resize(samples.size());
      tbb::parallel_for(size_t{0}, samples.size(), [&](size_t i) {
        sample_hits[i] = head_surface.Closest(surface.V().row(samples[i]).transpose());
      });
      for (size_t i = 0; i < samples.size(); ++i) {
        const int q = samples[i];
        const Eigen::Vector3d p = surface.V().row(q).transpose();
        const SurfaceIndex::Hit& hit = sample_hits[i];
        if (hit.distance > options_.refine_max_distance_mm || hit.on_boundary) continue;
        const Eigen::Vector3d nq = surface.N().row(q).transpose();
        if (!agree(nq, hit.normal)) continue;
        pulls.push_back({p, nq, hit.bary, hit.face});
      }
      const double w = pulls.empty() ? 0.0 : static_cast<double>(topo.pulled_count) / pulls.size();
      for (const Pull& pl : pulls) {
        const Eigen::Matrix3d M =
            w * (pl.normal * pl.normal.transpose() + wp * Eigen::Matrix3d::Identity());
        const Eigen::Vector3d Mp = M * pl.point;
        const int* at = &topo.face_at[81 * static_cast<size_t>(pl.face)];
        for (int k = 0; k < 3; ++k) {
          rhs.segment<3>(3 * topo.unknown[topo.Ffit(pl.face, k)]) += pl.bary[k] * Mp;
          for (int l = 0; l < 3; ++l) {
            const double c = pl.bary[k] * pl.bary[l];
            for (int e = 0; e < 9; ++e)
              if (at[9 * (3 * k + l) + e] >= 0) h[at[9 * (3 * k + l) + e]] += c * M(e / 3, e % 3);
          }
        }
      }
    }
    Eigen::VectorXd x(3 * n);
    for (int v = 0; v < nv; ++v)
      if (topo.unknown[v] >= 0) x.segment<3>(3 * topo.unknown[v]) = cur.row(v).transpose();
    const int iterations =
        BlockJacobiCg(H, topo.diag_at, rhs, kRefineTolerance, kRefineMaxIterations, &x);
    sum->refine_iterations += iterations;
    sum->refine_capped_rounds += iterations >= kRefineMaxIterations;
    for (int v = 0; v < nv; ++v)
      if (topo.unknown[v] >= 0) cur.row(v) = x.segment<3>(3 * topo.unknown[v]).transpose();
  }
  tbb::parallel_for(0, nv, [&](int v) {
    if (pulling[v]) hits[v] = surface.Closest(cur.row(v).transpose());
  });
  double ss = 0;
  int count = 0;
  for (int v = 0; v < nv; ++v)
    if (pulling[v]) ss += hits[v].distance * hits[v].distance, ++count;
  sum->refined_vertices = count;
  sum->refine_rms_mm = count ? std::sqrt(ss / count) : 0;
  V = cur;
}

}  // namespace headclone
