#include "deform/silhouette_fit.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

namespace headclone {
namespace {

// Parts whose triangles make the head's outline and whose vertices the fit moves.
const std::vector<std::string> kOuterParts = {"skin", "hair"};

std::vector<char> OuterFaces(const Mesh& mesh) {
  std::vector<char> outer(mesh.F.rows(), 0);
  std::vector<char> part(mesh.parts.size(), 0);
  for (const auto& n : kOuterParts)
    if (const int p = mesh.FindPart(n); p >= 0) part[p] = 1;
  for (int f = 0; f < mesh.F.rows(); ++f) outer[f] = part[mesh.face_part[f]];
  return outer;
}

// The boundary edges of the outer surface (each edge of one outer triangle only).
std::vector<std::pair<int, int>> BoundaryEdges(const Mesh& mesh, const std::vector<char>& outer) {
  std::vector<std::pair<int, int>> edges;
  for (int f = 0; f < mesh.F.rows(); ++f)
    if (outer[f])
      for (int k = 0; k < 3; ++k) {
        const int a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
        edges.emplace_back(std::min(a, b), std::max(a, b));
      }
  std::sort(edges.begin(), edges.end());
  std::vector<std::pair<int, int>> boundary;
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 1) boundary.push_back(edges[i]);
    i = j;
  }
  return boundary;
}

// The boundary loop through the lowest boundary vertex (the neck's cut): its edges.
std::vector<std::pair<int, int>> NeckCut(const Eigen::MatrixXd& V,
                                         const std::vector<std::pair<int, int>>& boundary) {
  if (boundary.empty()) return {};
  std::vector<int> parent(V.rows());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  int lowest = boundary[0].first;
  for (const auto& [a, b] : boundary) {
    parent[find(a)] = find(b);
    for (int v : {a, b})
      if (V(v, 1) < V(lowest, 1)) lowest = v;
  }
  std::vector<std::pair<int, int>> cut;
  for (const auto& e : boundary)
    if (find(e.first) == find(lowest)) cut.push_back(e);
  return cut;
}

// Bilinear sample of a one-channel float image at a continuous pixel position (pixel x covers
// [x, x + 1)); clamped at the border.
float Sample(const cv::Mat1f& m, const Eigen::Vector2d& p) {
  const double x = std::clamp(p.x() - 0.5, 0.0, m.cols - 1.0);
  const double y = std::clamp(p.y() - 0.5, 0.0, m.rows - 1.0);
  const int x0 = std::min(static_cast<int>(x), m.cols - 2 < 0 ? 0 : m.cols - 2);
  const int y0 = std::min(static_cast<int>(y), m.rows - 2 < 0 ? 0 : m.rows - 2);
  const int x1 = std::min(x0 + 1, m.cols - 1), y1 = std::min(y0 + 1, m.rows - 1);
  const double fx = x - x0, fy = y - y0;
  return static_cast<float>((1 - fy) * ((1 - fx) * m(y0, x0) + fx * m(y0, x1)) +
                            fy * ((1 - fx) * m(y1, x0) + fx * m(y1, x1)));
}

// Far outside the region the signed distance is computed in.
constexpr float kFar = 1e4f;

// Signed distance (pixels) to the outline of a binary mask: negative inside, the outline lying
// between an inside pixel and an outside one. Computed within `margin` pixels of the bounding
// box of the mask and `also`; kFar beyond.
cv::Mat1f SignedDistance(const cv::Mat1b& inside, const cv::Rect& also, int margin) {
  cv::Mat1f sdf(inside.size(), kFar);
  const cv::Rect box = cv::boundingRect(inside) | also;
  if (box.empty() || cv::countNonZero(inside) == 0) return sdf;
  const cv::Rect roi =
      cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) &
      cv::Rect(0, 0, inside.cols, inside.rows);
  const cv::Mat1b in = inside(roi);
  cv::Mat1f din, dout;
  cv::distanceTransform(in, din, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::Mat1b outside = 255 - in;
  cv::distanceTransform(outside, dout, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  for (int y = 0; y < roi.height; ++y)
    for (int x = 0; x < roi.width; ++x)
      sdf(roi.y + y, roi.x + x) = in(y, x) ? 0.5f - din(y, x) : dout(y, x) - 0.5f;
  return sdf;
}

Eigen::Vector2d Gradient(const cv::Mat1f& sdf, const Eigen::Vector2d& p) {
  return {0.5 * (Sample(sdf, p + Eigen::Vector2d(1, 0)) - Sample(sdf, p - Eigen::Vector2d(1, 0))),
          0.5 * (Sample(sdf, p + Eigen::Vector2d(0, 1)) - Sample(sdf, p - Eigen::Vector2d(0, 1)))};
}

cv::Point Fixed(const Eigen::Vector2d& p) {  // OpenCV's sub-pixel points: 4 fraction bits
  return {static_cast<int>(std::lround((p.x() - 0.5) * 16)),
          static_cast<int>(std::lround((p.y() - 0.5) * 16))};
}

// The head's projection in one view: its mask, the mask eroded by the rim band (a vertex
// outside it lies on the outline) and the pixels left out of the outline comparison (the
// neck's cut).
struct Projection {
  std::vector<Eigen::Vector2d> px;  ///< per vertex
  cv::Mat1b mask, core, cut;
};

Projection Project(const Mesh& mesh, const std::vector<char>& outer,
                   const std::vector<std::pair<int, int>>& neck_cut, const Eigen::MatrixXd& V,
                   const SilhouetteView& view, double band_px) {
  Projection p;
  p.px.resize(V.rows());
  for (int v = 0; v < V.rows(); ++v) p.px[v] = view.project(V.row(v).transpose());
  p.mask = cv::Mat1b::zeros(view.mask.height, view.mask.width);
  for (int f = 0; f < mesh.F.rows(); ++f) {
    if (!outer[f]) continue;
    const cv::Point tri[3] = {Fixed(p.px[mesh.F(f, 0)]), Fixed(p.px[mesh.F(f, 1)]),
                              Fixed(p.px[mesh.F(f, 2)])};
    cv::fillConvexPoly(p.mask, tri, 3, cv::Scalar(255), cv::LINE_8, 4);
  }
  p.cut = cv::Mat1b::zeros(p.mask.size());
  for (const auto& [a, b] : neck_cut)
    cv::line(p.cut, Fixed(p.px[a]), Fixed(p.px[b]), cv::Scalar(255), 9, cv::LINE_8, 4);
  const int r = std::max(1, static_cast<int>(std::lround(band_px)));
  cv::erode(p.mask, p.core, cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * r + 1, 2 * r + 1}));
  return p;
}

// The photo's signed distance, within `margin` pixels of its silhouette and of `also` (the
// head's projection).
cv::Mat1f PhotoDistance(const SilhouetteView& view, const cv::Rect& also, int margin) {
  cv::Mat1b inside(view.mask.height, view.mask.width);
  for (int y = 0; y < inside.rows; ++y)
    for (int x = 0; x < inside.cols; ++x) inside(y, x) = view.mask.at(x, y, 0) > 0.5f ? 255 : 0;
  return SignedDistance(inside, also, margin);
}

// The photo signed distance's margin: the farthest a target may be, in pixels, and some.
int Margin(const SilhouetteView& view, const Eigen::MatrixXd& V, double max_offset_mm) {
  const Eigen::Vector3d X = V.colwise().mean().transpose();
  const Eigen::Vector2d a = view.project(X), b = view.project(X + Eigen::Vector3d(0, 1, 0));
  return 8 + static_cast<int>(std::ceil(max_offset_mm * (b - a).norm()));
}

// Pixels of the head's outline that are compared with the photo's.
template <typename Visit>
void ForOutlinePixels(const Projection& p, const SilhouetteView& view, Visit visit) {
  const cv::Rect box = cv::boundingRect(p.mask);
  const int w = p.mask.cols, h = p.mask.rows, last = std::min(view.last_row, h - 3);
  for (int y = std::max(2, box.y); y <= std::min(last, box.y + box.height); ++y)
    for (int x = std::max(2, box.x); x + 2 < w && x <= box.x + box.width; ++x) {
      if (!p.mask(y, x) || p.cut(y, x)) continue;
      if (p.mask(y - 1, x) && p.mask(y + 1, x) && p.mask(y, x - 1) && p.mask(y, x + 1)) continue;
      visit(x, y);
    }
}

ContourDistance Distance(const Projection& p, const cv::Mat1f& photo, const SilhouetteView& view) {
  std::vector<float> d;
  ForOutlinePixels(p, view, [&](int x, int y) { d.push_back(std::abs(photo(y, x))); });
  ContourDistance c;
  c.pixels = static_cast<int>(d.size());
  if (d.empty()) return c;
  c.mean_px = std::accumulate(d.begin(), d.end(), 0.0) / d.size();
  const size_t k = std::min(d.size() - 1, static_cast<size_t>(0.9 * d.size()));
  std::nth_element(d.begin(), d.begin() + k, d.end());
  c.p90_px = d[k];
  return c;
}

// d(project)/dX at X (2 by 3), by central differences over half a millimetre.
Eigen::Matrix<double, 2, 3> Jacobian(const SilhouetteView& view, const Eigen::Vector3d& X) {
  Eigen::Matrix<double, 2, 3> J;
  for (int c = 0; c < 3; ++c) {
    Eigen::Vector3d h = Eigen::Vector3d::Zero();
    h[c] = 0.25;
    J.col(c) = (view.project(X + h) - view.project(X - h)) / 0.5;
  }
  return J;
}

// The view with its projection shifted by the translation that best lays the head's outline on
// the photo's: the frames place the head by its calibrated feature points, whose common offset
// from the photo's pixels (a few pixels) is not the head's shape. Least squares over the outline
// pixels within `reach` of the photo's outline, along the photo's distance gradient; up to 8
// rounds. The head is rasterized once: a shifted projection's outline is the outline shifted.
SilhouetteView Aligned(const Mesh& mesh, const std::vector<char>& outer,
                       const std::vector<std::pair<int, int>>& cut, const Eigen::MatrixXd& V,
                       const SilhouetteView& view, const cv::Mat1f& photo, double reach,
                       Eigen::Vector2d* offset) {
  std::vector<Eigen::Vector2d> outline;
  ForOutlinePixels(Project(mesh, outer, cut, V, view, 1), view,
                   [&](int x, int y) { outline.emplace_back(x + 0.5, y + 0.5); });
  Eigen::Vector2d o = Eigen::Vector2d::Zero();
  for (int round = 0; round < 8; ++round) {
    Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
    Eigen::Vector2d b = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& q : outline) {
      const double d = Sample(photo, q + o);
      Eigen::Vector2d g = Gradient(photo, q + o);
      if (!(std::abs(d) < reach) || !(g.norm() > 0.3)) continue;
      g.normalize();
      A += g * g.transpose();
      b -= d * g;
    }
    if (!(A.determinant() > 1e-6 * A.trace() * A.trace())) break;
    const Eigen::Vector2d step = A.ldlt().solve(b);
    o += step;
    if (step.norm() < 0.05) break;
  }
  SilhouetteView shifted = view;
  const auto project = view.project;
  shifted.project = [project, o](const Eigen::Vector3d& X) { return (project(X) + o).eval(); };
  *offset = o;
  return shifted;
}

}  // namespace

Status SilhouetteFitOptions::Check() const {
  if (iterations < 1 || iterations > 20) return Status::InvalidArgument("iterations must be 1..20");
  if (!(smoothness > 0) || !(stay_weight > 0) || !(anchor_weight >= 0) || !(max_offset_mm > 0))
    return Status::InvalidArgument(
        "smoothness, stay_weight and max_offset_mm must be > 0, anchor_weight >= 0");
  if (!(rim_cosine > 0 && rim_cosine < 1) || !(rim_band_px > 0))
    return Status::InvalidArgument("rim_cosine must be in (0, 1) and rim_band_px > 0");
  return Status::Ok();
}

ContourDistance MeasureContourDistance(const Mesh& mesh, const Eigen::MatrixXd& V,
                                       const SilhouetteView& view) {
  const std::vector<char> outer = OuterFaces(mesh);
  const auto cut = NeckCut(V, BoundaryEdges(mesh, outer));
  const Projection p = Project(mesh, outer, cut, V, view, 1);
  return Distance(p, PhotoDistance(view, cv::boundingRect(p.mask), 8), view);
}

Status SilhouetteFit::Create(const Mesh& generic, const SilhouetteFitOptions& options,
                             SilhouetteFit* fit) {
  Status s = options.Check();
  if (!s.ok()) return s;
  const int n = generic.num_vertices();
  fit->generic_ = &generic;
  fit->options_ = options;
  fit->outer_ = OuterFaces(generic);
  const std::vector<char>& outer = fit->outer_;
  fit->slot_.assign(n, -1);
  fit->movable_.clear();
  std::vector<std::vector<int>> ring(n);
  for (int f = 0; f < generic.F.rows(); ++f) {
    if (!outer[f]) continue;
    for (int k = 0; k < 3; ++k) {
      const int a = generic.F(f, k), b = generic.F(f, (k + 1) % 3);
      ring[a].push_back(b), ring[b].push_back(a);
    }
  }
  for (int v = 0; v < n; ++v) {
    std::sort(ring[v].begin(), ring[v].end());
    ring[v].erase(std::unique(ring[v].begin(), ring[v].end()), ring[v].end());
    if (!ring[v].empty()) {
      fit->slot_[v] = static_cast<int>(fit->movable_.size());
      fit->movable_.push_back(v);
    }
  }
  if (fit->movable_.empty()) return Status::InvalidArgument("the head has no skin or hair");
  // Rim vertices must keep two rings away from the surface's openings (the neck's cut, the eyes,
  // the mouth): the outline there is the opening's, not the head's.
  fit->rim_allowed_.assign(n, 1);
  const std::vector<std::pair<int, int>> boundary = BoundaryEdges(generic, outer);
  fit->neck_cut_ = NeckCut(generic.V, boundary);
  std::vector<int> near;
  for (const auto& [a, b] : boundary) near.push_back(a), near.push_back(b);
  for (int r = 0; r < 2; ++r) {
    std::vector<int> next;
    for (int v : near)
      for (int u : ring[v]) next.push_back(u);
    for (int v : near) fit->rim_allowed_[v] = 0;
    near = std::move(next);
  }
  for (int v : near) fit->rim_allowed_[v] = 0;
  // smoothness * L^T L + stay_weight * I, L the uniform graph Laplacian (Apply adds the rims'
  // and anchors' weights on the diagonal).
  const int m = static_cast<int>(fit->movable_.size());
  std::vector<Eigen::Triplet<double>> lt;
  for (int i = 0; i < m; ++i) {
    const auto& r = ring[fit->movable_[i]];
    lt.emplace_back(i, i, 1.0);
    for (int u : r) lt.emplace_back(i, fit->slot_[u], -1.0 / r.size());
  }
  Eigen::SparseMatrix<double> L(m, m);
  L.setFromTriplets(lt.begin(), lt.end());
  Eigen::SparseMatrix<double> I(m, m);
  I.setIdentity();
  fit->smooth_ =
      options.smoothness * Eigen::SparseMatrix<double>(L.transpose() * L) + options.stay_weight * I;
  return Status::Ok();
}

void SilhouetteFit::Prepare(const std::vector<SilhouetteView>& given, const Eigen::MatrixXd& V,
                            std::vector<SilhouetteView>* views, std::vector<cv::Mat1f>* photo,
                            SilhouetteFitSummary* sum) const {
  const Mesh& mesh = *generic_;
  const std::vector<char>& outer = outer_;
  const auto& cut = neck_cut_;
  for (const SilhouetteView& view : given) {
    const Projection p0 = Project(mesh, outer, cut, V, view, options_.rim_band_px);
    const int margin = Margin(view, V, options_.max_offset_mm);
    photo->push_back(PhotoDistance(view, cv::boundingRect(p0.mask), 2 * margin));
    SilhouetteFitSummary::ViewSummary vs;
    vs.name = view.name;
    views->push_back(Aligned(mesh, outer, cut, V, view, photo->back(), margin, &vs.offset_px));
    vs.before = Distance(Project(mesh, outer, cut, V, views->back(), options_.rim_band_px),
                         photo->back(), views->back());
    vs.after = vs.before;
    sum->views.push_back(vs);
  }
}

SilhouetteFitSummary SilhouetteFit::Measure(const std::vector<SilhouetteView>& views,
                                            const Eigen::MatrixXd& V) const {
  std::vector<SilhouetteView> aligned;
  std::vector<cv::Mat1f> photo;
  SilhouetteFitSummary sum;
  Prepare(views, V, &aligned, &photo, &sum);
  return sum;
}

void SilhouetteFit::Apply(const std::vector<SilhouetteView>& given_views,
                          const std::vector<int>& anchors, Eigen::MatrixXd* V,
                          SilhouetteFitSummary* summary) const {
  const Mesh& mesh = *generic_;
  const std::vector<char>& outer = outer_;
  const auto& cut = neck_cut_;
  const int m = static_cast<int>(movable_.size());
  const Eigen::MatrixXd start = *V;
  std::vector<char> anchored(V->rows(), 0);
  for (int a : anchors)
    if (a >= 0 && a < V->rows()) anchored[a] = 1;
  std::vector<cv::Mat1f> photo;
  std::vector<SilhouetteView> views;
  SilhouetteFitSummary sum;
  Prepare(given_views, *V, &views, &photo, &sum);
  // Every rim vertex weighs the same in all three coordinates (its target across the view: on the
  // photo's outline; along it: where it is), so that one factorization per round serves all
  // three; the pattern is smooth_'s, whose diagonal is full, analysed once.
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> solver;
  bool analyzed = false;
  for (int it = 0; it < options_.iterations && !views.empty(); ++it) {
    const Eigen::MatrixXd N = ComputeVertexNormals(*V, mesh.F);
    Eigen::VectorXd weight = Eigen::VectorXd::Zero(m);
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(m, 3);
    for (size_t k = 0; k < views.size(); ++k) {
      const SilhouetteView& view = views[k];
      const Projection p = Project(mesh, outer, cut, *V, view, options_.rim_band_px);
      const Eigen::Vector3d t = view.toward_camera.normalized();
      const int w = p.mask.cols, h = p.mask.rows;
      auto inside = [&](const Eigen::Vector2d& q, const cv::Mat1b& mask) {
        const int x = static_cast<int>(std::floor(q.x())), y = static_cast<int>(std::floor(q.y()));
        return x >= 0 && y >= 0 && x < w && y < h && mask(y, x) != 0;
      };
      int used = 0;
      for (int i = 0; i < m; ++i) {
        const int v = movable_[i];
        if (!rim_allowed_[v] || anchored[v]) continue;
        const Eigen::Vector3d X = V->row(v).transpose(), n = N.row(v).transpose();
        if (!(std::abs(n.dot(t)) < options_.rim_cosine)) continue;
        if (view.trusted && !view.trusted(X)) continue;
        const Eigen::Vector2d& q = p.px[v];
        if (!(q.x() > 2 && q.y() > 2 && q.x() < w - 2 && q.y() < view.last_row + 1)) continue;
        if (inside(q, p.core)) continue;  // not on the outline
        const Eigen::Matrix<double, 2, 3> J = Jacobian(view, X);
        const Eigen::Vector2d out = J * n;
        if (!(out.norm() > 0) || inside(q + 3 * out.normalized(), p.mask))
          continue;  // the normal points into the head's projection: a fold, not the outline
        Eigen::Vector2d g = Gradient(photo[k], q);
        if (!(g.norm() > 0.3)) continue;  // no clear outline direction (or far from it)
        g.normalize();
        const Eigen::Vector2d delta = -Sample(photo[k], q) * g, target = q + delta;
        if (!(target.x() > 2 && target.y() > 2 && target.x() < w - 2 && target.y() < h - 2 &&
              target.y() < view.last_row + 1))
          continue;  // the photo's outline there is its frame or below the compared rows
        const Eigen::Vector3d d = J.transpose() * (J * J.transpose()).inverse() * delta;
        if (!(d.norm() <= options_.max_offset_mm)) continue;
        const Eigen::Vector3d now = X - start.row(v).transpose();
        const Eigen::Vector3d T = now + d - t * t.dot(d);  // nothing along the view
        weight[i] += 1;
        rhs.row(i) += T.transpose();
        ++used;
      }
      sum.views[k].rim_vertices = used;
    }
    Eigen::SparseMatrix<double> A = smooth_;
    for (int i = 0; i < m; ++i)
      A.coeffRef(i, i) += weight[i] + (anchored[movable_[i]] ? options_.anchor_weight : 0);
    if (!analyzed) solver.analyzePattern(A), analyzed = true;
    solver.factorize(A);
    const Eigen::MatrixXd D = solver.solve(rhs);
    for (int i = 0; i < m; ++i) V->row(movable_[i]) = start.row(movable_[i]) + D.row(i);
  }
  for (size_t k = 0; k < views.size(); ++k)
    sum.views[k].after =
        Distance(Project(mesh, outer, cut, *V, views[k], options_.rim_band_px), photo[k], views[k]);
  if (summary) *summary = std::move(sum);
}

}  // namespace headclone
