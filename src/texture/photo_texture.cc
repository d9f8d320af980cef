#include "texture/photo_texture.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>

#include <tbb/parallel_for.h>

#include "core/pyramid.h"

namespace headclone {

const std::vector<std::string> kFeatureLinePoints = {
    "head_top",           "hair_silhouette_2_l", "hairline_corner_l", "brow_outer_l", "cheekbone_l",
    "face_mouth_level_l", "jaw_angle_l",         "neck_top_l",        "neck_bottom_l"};

Status PhotoTextureOptions::Check() const {
  if (size < 256 || size > 8192)
    return Status::InvalidArgument("texture size must be in 256..8192");
  if (!(silhouette_erosion_px >= 0 && silhouette_erosion_px <= 20))
    return Status::InvalidArgument("silhouette erosion must be in 0..20 pixels");
  if (!(min_view_cosine >= 0 && min_view_cosine < 1))
    return Status::InvalidArgument("minimum view cosine must be in 0..1");
  if (levels < 0 || levels > 14) return Status::InvalidArgument("spline levels must be in 0..14");
  if (cross_blend_rings < 0 || cross_blend_rings > 20)
    return Status::InvalidArgument("cross-blend rings must be in 0..20");
  return Status::Ok();
}

namespace {

enum Piece { kFrontPiece = 0, kLeftPiece = 1, kRightPiece = 2 };

// A feature line as functions of height: x(y) and z(y), piecewise linear between its points
// (sorted by height), constant beyond its ends.
struct Line {
  std::vector<double> y, x, z;  // y decreasing
  void Build(const std::vector<Eigen::Vector3d>& pts) {
    std::vector<Eigen::Vector3d> p = pts;
    std::stable_sort(p.begin(), p.end(), [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      return a.y() > b.y();
    });
    for (const auto& q : p) {
      if (!y.empty() && q.y() > y.back() - 1e-6) continue;  // keep heights strictly decreasing
      y.push_back(q.y());
      x.push_back(std::abs(q.x()));
      z.push_back(q.z());
    }
  }
  void At(double t, double* xo, double* zo) const {
    if (t >= y.front()) {
      *xo = x.front(), *zo = z.front();
      return;
    }
    if (t <= y.back()) {
      *xo = x.back(), *zo = z.back();
      return;
    }
    size_t i = 1;
    while (y[i] > t) ++i;
    const double a = (y[i - 1] - t) / (y[i - 1] - y[i]);
    *xo = x[i - 1] + a * (x[i] - x[i - 1]);
    *zo = z[i - 1] + a * (z[i] - z[i - 1]);
  }
};

// s of a photo-frame point in a piece (the mosaic's horizontal coordinate, mm).
double PieceS(int piece, const Eigen::Vector3d& p, const std::array<Line, 2>& lines) {
  if (piece == kFrontPiece) return p.x();
  double xl, zl;
  lines[piece - 1].At(p.y(), &xl, &zl);
  return piece == kLeftPiece ? xl + (zl - p.z()) : -xl - (zl - p.z());
}

// Positive in front of the feature line (toward the face) and inside it (toward the midline):
// a 45-degree split through the line at the point's height.
double FrontScore(const Eigen::Vector3d& c, const std::array<Line, 2>& lines) {
  double xl, zl;
  lines[c.x() >= 0 ? 0 : 1].At(c.y(), &xl, &zl);
  return (c.z() - zl) - (std::abs(c.x()) - xl);
}

int ChoosePiece(const Eigen::Vector3d& c, const std::array<Line, 2>& lines) {
  return FrontScore(c, lines) >= 0 ? kFrontPiece : c.x() >= 0 ? kLeftPiece : kRightPiece;
}

// The seams the mosaic is cut along, one point per 2 mm of height on each side: x is the widest
// |x| of the front piece's vertices there and z the most forward z of the side piece's, both
// dilated over 7 bins, then averaged over 7 bins. The front piece then never reaches past x in the
// mosaic, and the side piece (s = x + z - z_vertex) never comes inside it: every texel belongs to
// one piece. On the boundary between the pieces both give nearly the same s, so the mosaic is
// continuous there.
std::array<Line, 2> PieceSeams(const Eigen::MatrixXd& P, const Eigen::MatrixXi& F,
                               const std::vector<int>& faces, const std::vector<int>& piece,
                               const std::array<Line, 2>& feature) {
  std::array<Line, 2> out = feature;
  for (int k = 0; k < 2; ++k) {
    const int side_piece = k == 0 ? kLeftPiece : kRightPiece;
    const double top = feature[k].y.front(), bottom = feature[k].y.back(), bin = 2.0;
    const int bins = static_cast<int>((top - bottom) / bin) + 1;
    std::vector<double> front_x(bins, -1e300), side_z(bins, -1e300);
    for (size_t i = 0; i < faces.size(); ++i) {
      if (piece[i] != kFrontPiece && piece[i] != side_piece) continue;
      for (int j = 0; j < 3; ++j) {
        const Eigen::Vector3d p = P.row(F(faces[i], j)).transpose();
        if (p.y() > top || p.y() < bottom) continue;
        if (piece[i] == kFrontPiece && (k == 0) != (p.x() > 0)) continue;
        const int b = std::min(bins - 1, static_cast<int>((top - p.y()) / bin));
        if (piece[i] == kFrontPiece)
          front_x[b] = std::max(front_x[b], std::abs(p.x()));
        else
          side_z[b] = std::max(side_z[b], p.z());
      }
    }
    const int w = 3;
    std::vector<double> dx(bins, -1e300), dz(bins, -1e300);
    for (int b = 0; b < bins; ++b) {
      for (int j = std::max(0, b - w); j <= std::min(bins - 1, b + w); ++j)
        dx[b] = std::max(dx[b], front_x[j]), dz[b] = std::max(dz[b], side_z[j]);
    }
    std::vector<Eigen::Vector3d> pts;
    for (int b = 0; b < bins; ++b) {
      if (dx[b] < -1e299 || dz[b] < -1e299) continue;
      double x = 0, z = 0;
      int n = 0;
      for (int j = std::max(0, b - w); j <= std::min(bins - 1, b + w); ++j) {
        if (dx[j] < -1e299 || dz[j] < -1e299) continue;
        x += dx[j], z += dz[j], ++n;
      }
      pts.emplace_back(k == 0 ? x / n : -x / n, top - (b + 0.5) * bin, z / n);
    }
    if (pts.size() >= 3) {
      Line l;
      l.Build(pts);
      out[k] = l;
    }
  }
  return out;
}

// Silhouette mask of a photo from per-row extents, eroded by `erosion` pixels.
Image RowMask(int w, int h, const std::vector<int>& lo, const std::vector<int>& hi,
              double erosion) {
  Image m(w, h, 1, 0.f);
  const int e = static_cast<int>(std::ceil(erosion));
  const int rows = std::min({h, static_cast<int>(lo.size()), static_cast<int>(hi.size())});
  for (int v = e; v + e < rows; ++v) {
    int a = -1, b = -1;
    for (int k = -e; k <= e; ++k) {  // erode vertically: the row extent must hold above and below
      if (lo[v + k] < 0 || hi[v + k] < 0) {
        a = -1;
        break;
      }
      a = std::max(a, lo[v + k]);
      b = b < 0 ? hi[v + k] : std::min(b, hi[v + k]);
    }
    if (a < 0) continue;
    for (int u = std::max(0, a + e); u <= std::min(w - 1, b - e); ++u) m.at(u, v, 0) = 1.f;
  }
  return m;
}

// Clears the mask where `coverage` (when given) does not show the subject within `erosion`
// pixels.
void IntersectCoverage(const Image& coverage, double erosion, Image* mask) {
  if (coverage.empty() || coverage.width != mask->width || coverage.height != mask->height) return;
  const int e = static_cast<int>(std::ceil(erosion));
  const int w = mask->width, h = mask->height;
  // Erosion as two passes (rows, then columns) of a window of 2e + 1 pixels clipped to the image,
  // each from running counts of the pixels that do not show the subject.
  std::vector<char> rows(static_cast<size_t>(w) * h);
  tbb::parallel_for(0, h, [&](int v) {
    std::vector<int> missing(w + 1, 0);  // missing[u]: pixels before u that do not show it
    for (int u = 0; u < w; ++u) missing[u + 1] = missing[u] + (coverage.at(u, v, 0) < 0.5f);
    for (int u = 0; u < w; ++u)
      rows[static_cast<size_t>(v) * w + u] =
          missing[std::min(w, u + e + 1)] == missing[std::max(0, u - e)];
  });
  // Per column, the rows (after the first pass) that do not show it, counted from the top.
  std::vector<int> missing(static_cast<size_t>(h + 1) * w, 0);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      missing[static_cast<size_t>(v + 1) * w + u] =
          missing[static_cast<size_t>(v) * w + u] + !rows[static_cast<size_t>(v) * w + u];
  tbb::parallel_for(0, h, [&](int v) {
    const size_t below = static_cast<size_t>(std::min(h, v + e + 1)) * w;
    const size_t above = static_cast<size_t>(std::max(0, v - e)) * w;
    for (int u = 0; u < w; ++u)
      if (missing[below + u] != missing[above + u]) mask->at(u, v, 0) = 0.f;
  });
}

// Pull-push: pixels with weight 0 get the colour of their neighbourhood from a masked Gaussian
// pyramid (normalized convolution), finer levels winning where they have data. The filled
// colours are smooth, so the pyramid starts at a quarter of the resolution (4x4 box averages)
// and only the unknown full-resolution pixels are written, bilinearly from it.
void FillFromNeighbours(Image* image, const Image& weight) {
  const int ch = image->channels, f = 4;
  const int lw = (image->width + f - 1) / f, lh = (image->height + f - 1) / f;
  Image P0(lw, lh, ch, 0.f), W0(lw, lh, 1, 0.f);
  tbb::parallel_for(0, lh, [&](int by) {  // one row of blocks
    for (int y = by * f; y < std::min(image->height, (by + 1) * f); ++y) {
      for (int x = 0; x < image->width; ++x) {
        const float w = weight.at(x, y, 0);
        if (w <= 0) continue;
        W0.at(x / f, by, 0) += w;
        for (int c = 0; c < ch; ++c) P0.at(x / f, by, c) += w * image->at(x, y, c);
      }
    }
  });
  for (float& v : W0.pixels) v /= f * f;
  for (float& v : P0.pixels) v /= f * f;
  std::vector<Image> P, W;
  P.push_back(std::move(P0));
  W.push_back(std::move(W0));
  while (W.back().width > 1 || W.back().height > 1) {
    P.push_back(Reduce(P.back()));
    W.push_back(Reduce(W.back()));
  }
  // Coarsest level: the mean colour where nothing is known.
  double mean[4] = {0.5, 0.5, 0.5, 0.5};
  {
    double sw = 0, sc[4] = {0, 0, 0, 0};
    for (size_t i = 0; i < W[0].pixels.size(); ++i) {
      sw += W[0].pixels[i];
      for (int c = 0; c < ch; ++c) sc[c] += P[0].pixels[i * ch + c];
    }
    if (sw > 0)
      for (int c = 0; c < ch; ++c) mean[c] = sc[c] / sw;
  }
  Image C = P.back();
  for (size_t i = 0; i < W.back().pixels.size(); ++i) {
    const float w = W.back().pixels[i];
    for (int c = 0; c < ch; ++c)
      C.pixels[i * ch + c] =
          w > 1e-6f ? P.back().pixels[i * ch + c] / w : static_cast<float>(mean[c]);
  }
  for (int l = static_cast<int>(P.size()) - 2; l >= 0; --l) {
    Image up = Expand(C, P[l].width, P[l].height);
    for (size_t i = 0; i < W[l].pixels.size(); ++i) {
      const float w = W[l].pixels[i];
      const float a = std::clamp(2.f * w, 0.f, 1.f);  // confident where half the footprint is known
      if (a <= 0) continue;
      for (int c = 0; c < ch; ++c) {
        const float known = P[l].pixels[i * ch + c] / std::max(w, 1e-6f);
        up.pixels[i * ch + c] = a * known + (1 - a) * up.pixels[i * ch + c];
      }
    }
    C = std::move(up);
  }
  tbb::parallel_for(0, image->height, [&](int y) {
    for (int x = 0; x < image->width; ++x) {
      if (weight.at(x, y, 0) > 0.5f) continue;
      for (int c = 0; c < ch; ++c) image->at(x, y, c) = C.Sample((x + 0.5) / f, (y + 0.5) / f, c);
    }
  });
}

// How far from the seam the side photo's colour correction reaches (Gaussian fall-off, mm):
// near the seam the side matches the front photo, far behind it keeps its own colour.
constexpr double kGainFalloffMm = 30.0;

// The two photos are lit differently. Scale each row of a side source so that its mean colour in
// a band of +-15 mm around the seam matches the front source's there (where both show the photo),
// the gains smoothed over +-15 mm of height, clamped to 0.5..2 and fading with the distance from
// the seam (falloff_mm). The spline then only has to
// hide what is left, and the pieces meet at one brightness on the head.
void MatchColourAtSeam(const Image& front_valid, const Image& front, const Image& side_valid,
                       const std::vector<double>& seam_s, double s0, double s1, double t_extent,
                       double falloff_mm, Image* side) {
  const int N = side->width;
  const double texel_s = (s1 - s0) / N, band = 15.0;
  std::vector<Eigen::Vector3d> gain(N, Eigen::Vector3d::Constant(-1));
  for (int j = 0; j < N; ++j) {
    const int c = static_cast<int>((seam_s[j] - s0) / texel_s);
    const int w = static_cast<int>(band / texel_s);
    Eigen::Vector3d sf = Eigen::Vector3d::Zero(), ss = Eigen::Vector3d::Zero();
    int n = 0;
    for (int i = std::max(0, c - w); i <= std::min(N - 1, c + w); ++i) {
      if (front_valid.at(i, j, 0) < 0.5f || side_valid.at(i, j, 0) < 0.5f) continue;
      for (int ch = 0; ch < 3; ++ch) sf[ch] += front.at(i, j, ch), ss[ch] += side->at(i, j, ch);
      ++n;
    }
    if (n >= 4 && ss.minCoeff() > 1e-3) gain[j] = sf.cwiseQuotient(ss).cwiseMax(0.5).cwiseMin(2.0);
  }
  const int r = std::max(1, static_cast<int>(band / (t_extent / N)));
  std::vector<Eigen::Vector3d> smooth(N, Eigen::Vector3d::Ones());
  int known = 0;
  for (int j = 0; j < N; ++j) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (int q = std::max(0, j - r); q <= std::min(N - 1, j + r); ++q)
      if (gain[q].x() >= 0) sum += gain[q], ++n;
    if (n > 0) smooth[j] = sum / n, ++known;
  }
  if (known == 0) return;
  // Rows without a measurement take the nearest measured row's gain.
  for (int j = 0, last = -1; j < N; ++j) {
    bool has = false;
    for (int q = std::max(0, j - r); q <= std::min(N - 1, j + r) && !has; ++q)
      has = gain[q].x() >= 0;
    if (has)
      last = j;
    else if (last >= 0)
      smooth[j] = smooth[last];
  }
  for (int j = N - 1, last = -1; j >= 0; --j) {
    bool has = false;
    for (int q = std::max(0, j - r); q <= std::min(N - 1, j + r) && !has; ++q)
      has = gain[q].x() >= 0;
    if (has)
      last = j;
    else if (last >= 0 && smooth[j] == Eigen::Vector3d::Ones())
      smooth[j] = smooth[last];
  }
  tbb::parallel_for(0, N, [&](int j) {
    for (int i = 0; i < N; ++i) {
      const double d = (s0 + (i + 0.5) * texel_s - seam_s[j]) / falloff_mm;
      const double f = std::exp(-d * d);
      for (int ch = 0; ch < 3; ++ch) {
        const double g = 1 + f * (smooth[j][ch] - 1);
        side->at(i, j, ch) = std::min(1.f, side->at(i, j, ch) * static_cast<float>(g));
      }
    }
  });
}

// Bilinear RGB sample (pixel centres at integer + 0.5, clamped at the borders).
inline void SampleRgb(const Image& im, double x, double y, float* out) {
  const double fx = std::clamp(x - 0.5, 0.0, static_cast<double>(im.width - 1));
  const double fy = std::clamp(y - 0.5, 0.0, static_cast<double>(im.height - 1));
  const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
  const int x1 = std::min(x0 + 1, im.width - 1), y1 = std::min(y0 + 1, im.height - 1);
  const float ax = static_cast<float>(fx - x0), ay = static_cast<float>(fy - y0);
  const int ch = im.channels;
  const float* p00 = &im.pixels[(static_cast<size_t>(y0) * im.width + x0) * ch];
  const float* p01 = &im.pixels[(static_cast<size_t>(y0) * im.width + x1) * ch];
  const float* p10 = &im.pixels[(static_cast<size_t>(y1) * im.width + x0) * ch];
  const float* p11 = &im.pixels[(static_cast<size_t>(y1) * im.width + x1) * ch];
  for (int c = 0; c < 3; ++c) {
    const float top = p00[c] + ax * (p01[c] - p00[c]);
    const float bot = p10[c] + ax * (p11[c] - p10[c]);
    out[c] = top + ay * (bot - top);
  }
}

// Calls fn(x, y, b) for every texel of rows [row_begin, row_end) whose centre lies inside the
// triangle q (texel units), b the centre's barycentric weights of q[0], q[1], q[2].
template <class Fn>
void RasterizeTriangle(const std::array<Eigen::Vector2d, 3>& q, int n, Fn&& fn, int row_begin = 0,
                       int row_end = std::numeric_limits<int>::max()) {
  const double area = (q[1] - q[0]).x() * (q[2] - q[0]).y() - (q[1] - q[0]).y() * (q[2] - q[0]).x();
  if (std::abs(area) < 1e-12) return;
  const int x0 =
      std::max(0, static_cast<int>(std::floor(std::min({q[0].x(), q[1].x(), q[2].x()}))));
  const int x1 =
      std::min(n - 1, static_cast<int>(std::ceil(std::max({q[0].x(), q[1].x(), q[2].x()}))));
  const int y0 =
      std::max(row_begin, static_cast<int>(std::floor(std::min({q[0].y(), q[1].y(), q[2].y()}))));
  const int y1 = std::min(std::min(n, row_end) - 1,
                          static_cast<int>(std::ceil(std::max({q[0].y(), q[1].y(), q[2].y()}))));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const Eigen::Vector2d c(x + 0.5, y + 0.5);
      auto edge = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
        return ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x()) / area;
      };
      const Eigen::Vector3d b(edge(q[1], q[2]), edge(q[2], q[0]), edge(q[0], q[1]));
      if (b.minCoeff() < 0) continue;
      fn(x, y, b);
    }
  }
}

// Bands of rows for rasterizing many triangles in parallel: each band draws every triangle in
// order, so a texel two triangles cover gets what one pass in that order would give it.
constexpr int kBandRows = 32;
int Bands(int n) { return (n + kBandRows - 1) / kBandRows; }

float Luma(const Image& im, int x, int y) {
  return 0.299f * im.at(x, y, 0) + 0.587f * im.at(x, y, 1) + 0.114f * im.at(x, y, 2);
}

}  // namespace

Status PhotoTexturer::Create(const GenericHead& head, const PhotoTextureOptions& options,
                             PhotoTexturer* texturer) {
  Status s = options.Check();
  if (!s.ok()) return s;
  PhotoTexturer t;
  t.head_ = &head;
  t.options_ = options;
  for (const std::string& name : kFeatureLinePoints) {
    const int i = head.FindPoint(name);
    if (i < 0) return Status::InvalidArgument("generic head lacks feature-line point " + name);
    const std::string& m = head.points[i].mirror;
    const int j = m.empty() ? i : head.FindPoint(m);
    if (j < 0) return Status::InvalidArgument("generic head lacks the mirror of " + name);
    t.line_points_[0].push_back(i);
    t.line_points_[1].push_back(j);
  }
  const int skin = head.mesh.FindPart("skin"), hair = head.mesh.FindPart("hair");
  if (skin < 0) return Status::InvalidArgument("generic head has no skin part");
  for (int f = 0; f < head.mesh.num_faces(); ++f) {
    const int p = head.mesh.face_part(f);
    if (p == skin || p == hair) t.textured_faces_.push_back(f);
  }
  *texturer = std::move(t);
  return Status::Ok();
}

Status PhotoTexturer::Apply(const NormalizedPhotos& photos, const Eigen::MatrixXd& points,
                            const Mesh& mesh, const Similarity& to_generic,
                            PhotoTextureResult* result) const {
  const auto t_start = std::chrono::steady_clock::now();
  const GenericHead& head = *head_;
  if (mesh.num_vertices() != head.mesh.num_vertices() || mesh.num_faces() != head.mesh.num_faces())
    return Status::InvalidArgument("texture: the head does not have the generic head's topology");
  if (points.rows() != static_cast<int>(head.points.size()) || points.cols() != 3)
    return Status::InvalidArgument("texture: expected one 3D point per feature point");
  if (photos.front.empty()) return Status::InvalidArgument("texture: no front photo");
  PhotoTextureResult r;
  const int N = options_.size;

  // The head in the photos' frame.
  const Eigen::MatrixXd P = to_generic.Invert(mesh.V);
  std::array<Line, 2> lines;
  for (int k = 0; k < 2; ++k) {
    std::vector<Eigen::Vector3d> pts;
    for (int i : line_points_[k]) pts.push_back(points.row(i).transpose());
    lines[k].Build(pts);
    if (lines[k].y.size() < 3)
      return Status::ProcessingError("texture: the feature line has fewer than 3 distinct heights");
  }

  // Pieces of the textured faces, and the mosaic rectangle that holds all their coordinates.
  std::vector<int> piece(textured_faces_.size());
  std::vector<int> uv_of(3 * static_cast<size_t>(mesh.num_vertices()), -1);  // 3 v + piece -> row
  std::vector<Eigen::Vector2d> st;
  for (size_t k = 0; k < textured_faces_.size(); ++k) {
    const int f = textured_faces_[k];
    const Eigen::Vector3d c =
        (P.row(mesh.F(f, 0)) + P.row(mesh.F(f, 1)) + P.row(mesh.F(f, 2))).transpose() / 3;
    piece[k] = ChoosePiece(c, lines);
    ++r.faces_per_piece[piece[k]];
  }
  const std::array<Line, 2> seam_lines = PieceSeams(P, mesh.F, textured_faces_, piece, lines);
  for (size_t k = 0; k < textured_faces_.size(); ++k) {
    const int f = textured_faces_[k];
    for (int j = 0; j < 3; ++j) {
      const int v = mesh.F(f, j);
      if (int& row = uv_of[3 * v + piece[k]]; row < 0) {
        row = static_cast<int>(st.size());
        const Eigen::Vector3d p = P.row(v).transpose();
        st.emplace_back(PieceS(piece[k], p, seam_lines), p.y());
      }
    }
  }
  double s0 = 1e300, s1 = -1e300, t0 = 1e300, t1 = -1e300;
  for (const auto& q : st) {
    s0 = std::min(s0, q.x()), s1 = std::max(s1, q.x());
    t0 = std::min(t0, q.y()), t1 = std::max(t1, q.y());
  }
  const double ms = 0.02 * (s1 - s0), mt = 0.02 * (t1 - t0);
  s0 -= ms, s1 += ms, t0 -= mt, t1 += mt;
  r.s_min = s0, r.s_max = s1, r.t_min = t0, r.t_max = t1;
  auto texel_s = [&](int i) { return s0 + (i + 0.5) / N * (s1 - s0); };
  auto texel_t = [&](int j) { return t1 - (j + 0.5) / N * (t1 - t0); };

  // Which piece covers each texel, and how squarely that piece's photo sees the surface there
  // (the cosine between the face normal and the view direction).
  std::vector<int8_t> texel_piece(static_cast<size_t>(N) * N, -1);
  std::vector<float> texel_cos(static_cast<size_t>(N) * N, 1.f);
  const Eigen::Vector3d view_dir[3] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(),
                                       -Eigen::Vector3d::UnitX()};
  std::vector<std::array<Eigen::Vector2d, 3>> texel_q(textured_faces_.size());
  std::vector<float> face_cos(textured_faces_.size());
  tbb::parallel_for(size_t{0}, textured_faces_.size(), [&](size_t k) {
    const int f = textured_faces_[k];
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector2d& a = st[uv_of[3 * mesh.F(f, j) + piece[k]]];
      texel_q[k][j] = {(a.x() - s0) / (s1 - s0) * N, (t1 - a.y()) / (t1 - t0) * N};
    }
    const Eigen::Vector3d e1 = (P.row(mesh.F(f, 1)) - P.row(mesh.F(f, 0))).transpose();
    const Eigen::Vector3d e2 = (P.row(mesh.F(f, 2)) - P.row(mesh.F(f, 0))).transpose();
    const double len = e1.cross(e2).norm();
    face_cos[k] = len > 0 ? static_cast<float>(e1.cross(e2).dot(view_dir[piece[k]]) / len) : 0.f;
  });
  tbb::parallel_for(0, Bands(N), [&](int band) {
    for (size_t k = 0; k < textured_faces_.size(); ++k) {
      RasterizeTriangle(
          texel_q[k], N,
          [&](int x, int y, const Eigen::Vector3d&) {
            const size_t i = static_cast<size_t>(y) * N + x;
            texel_piece[i] = static_cast<int8_t>(piece[k]);
            texel_cos[i] = face_cos[k];
          },
          band * kBandRows, (band + 1) * kBandRows);
    }
  });

  // The three sources resampled onto the whole mosaic, each with its validity. Surface the
  // photo sees at a grazing angle counts as not shown (filled instead of stretched).
  Image front_mask = RowMask(photos.front.width, photos.front.height, photos.front_m.left_edge,
                             photos.front_m.right_edge, options_.silhouette_erosion_px);
  IntersectCoverage(photos.front_coverage, options_.silhouette_erosion_px, &front_mask);
  Image side_mask;
  if (photos.has_side) {
    side_mask = RowMask(photos.side.width, photos.side.height, photos.side_m.front_edge,
                        photos.side_m.back_edge, options_.silhouette_erosion_px);
    IntersectCoverage(photos.side_coverage, options_.silhouette_erosion_px, &side_mask);
  }
  std::array<Image, 3> src, valid;
  for (int k = 0; k < 3; ++k) {
    src[k] = Image(N, N, 3, 0.f);
    valid[k] = Image(N, N, 1, 0.f);
  }
  std::vector<double> line_x[2], line_z[2];
  for (int k = 0; k < 2; ++k) {
    line_x[k].resize(N), line_z[k].resize(N);
    for (int j = 0; j < N; ++j) seam_lines[k].At(texel_t(j), &line_x[k][j], &line_z[k][j]);
  }
  tbb::parallel_for(0, N, [&](int j) {
    const double t = texel_t(j);
    for (int i = 0; i < N; ++i) {
      const double s = texel_s(i);
      if (texel_cos[static_cast<size_t>(j) * N + i] < options_.min_view_cosine) continue;
      for (int k = 0; k < 3; ++k) {
        const Image* photo;
        const Image* mask;
        Eigen::Vector2d px;
        if (k == kFrontPiece) {
          photo = &photos.front, mask = &front_mask;
          px = photos.front_frame.ToPixel({s, t});
        } else {
          if (!photos.has_side) continue;
          photo = &photos.side, mask = &side_mask;
          const int l = k - 1;
          const double z = k == kLeftPiece ? line_z[l][j] - (s - line_x[l][j])
                                           : line_z[l][j] + (s + line_x[l][j]);
          px = photos.side_frame.ToPixel({z, t});
        }
        if (!(px.x() >= 0 && px.y() >= 0 && px.x() < photo->width && px.y() < photo->height))
          continue;
        if (mask->at(static_cast<int>(px.x()), static_cast<int>(px.y()), 0) < 0.5f) continue;
        valid[k].at(i, j, 0) = 1.f;
        SampleRgb(*photo, px.x(), px.y(), &src[k].at(i, j, 0));
      }
    }
  });
  if (!photos.has_side) {
    // Front photo only: the sides show what the front photo knows between the seams, carried
    // outward by the fill (the front photo's own view of the sides would land on the wrong
    // surface points there).
    Image inside = src[kFrontPiece], inside_valid = valid[kFrontPiece];
    for (int j = 0; j < N; ++j)
      for (int i = 0; i < N; ++i) {
        const double s = texel_s(i);
        if (s > line_x[0][j] || s < -line_x[1][j]) inside_valid.at(i, j, 0) = 0;
      }
    FillFromNeighbours(&inside, inside_valid);
    src[kLeftPiece] = src[kRightPiece] = inside;
  }
  tbb::parallel_for(0, 3, [&](int k) {
    if (k != kFrontPiece && !photos.has_side) return;
    FillFromNeighbours(&src[k], valid[k]);
  });
  if (photos.has_side && options_.match_side_colour)
    for (int k : {kLeftPiece, kRightPiece}) {
      const int l = k - 1;
      std::vector<double> seam_s(N);
      for (int j = 0; j < N; ++j) seam_s[j] = k == kLeftPiece ? line_x[l][j] : -line_x[l][j];
      MatchColourAtSeam(valid[kFrontPiece], src[kFrontPiece], valid[k], seam_s, s0, s1, t1 - t0,
                        kGainFalloffMm, &src[k]);
    }

  // Across the piece boundary: near it, each piece's source shows for every surface point the
  // same blend of the two photos' views of it. The side photo's weight is a property of the
  // surface (per vertex: the share of side-piece faces around it, averaged over
  // `cross_blend_rings` rings of neighbours), so a point's colour does not depend on which
  // piece's face carries it, and the pieces meet without a step wherever the face boundary runs.
  if (photos.has_side && options_.cross_blend_rings > 0) {
    std::vector<double> w_vertex(mesh.num_vertices(), -1);
    std::vector<int> faces_at(mesh.num_vertices(), 0);
    std::vector<std::vector<int>> ring(mesh.num_vertices());
    for (size_t k = 0; k < textured_faces_.size(); ++k) {
      for (int j = 0; j < 3; ++j) {
        const int v = mesh.F(textured_faces_[k], j);
        w_vertex[v] = std::max(0.0, w_vertex[v]) + (piece[k] != kFrontPiece);
        ++faces_at[v];
        ring[v].push_back(mesh.F(textured_faces_[k], (j + 1) % 3));
      }
    }
    for (int v = 0; v < mesh.num_vertices(); ++v)
      if (faces_at[v] > 0) w_vertex[v] /= faces_at[v];
    for (int it = 0; it < options_.cross_blend_rings; ++it) {
      std::vector<double> next = w_vertex;
      for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (ring[v].empty()) continue;
        double sum = w_vertex[v];
        for (int u : ring[v]) sum += w_vertex[u];
        next[v] = sum / (ring[v].size() + 1);
      }
      w_vertex = std::move(next);
    }
    // The surface under each texel of each piece (the front-most face under a front texel,
    // s = x and t = y; the outermost behind a side texel, s = PieceS and t = y): its point and
    // the side weight there, by barycentric interpolation. Both are smooth: the maps are kept at
    // half the texture's resolution (M texels a side).
    constexpr float kNone = -std::numeric_limits<float>::infinity();
    const int M = (N + 1) / 2;
    std::array<std::vector<float>, 3> surface, weight;
    struct PieceFace {
      std::array<Eigen::Vector2d, 3> q;
      Eigen::Vector3d value, w;
    };
    const size_t nf = textured_faces_.size();
    std::vector<PieceFace> faces(3 * nf);  // piece k's view of face i at 3 i + k
    tbb::parallel_for(size_t{0}, nf, [&](size_t i) {
      const int f = textured_faces_[i];
      for (int k = 0; k < 3; ++k) {
        PieceFace& pf = faces[3 * i + k];
        for (int j = 0; j < 3; ++j) {
          const Eigen::Vector3d p = P.row(mesh.F(f, j)).transpose();
          pf.q[j] = {(PieceS(k, p, seam_lines) - s0) / (s1 - s0) * M, (t1 - p.y()) / (t1 - t0) * M};
          pf.value[j] = k == kFrontPiece ? p.z() : k == kLeftPiece ? p.x() : -p.x();
          pf.w[j] = w_vertex[mesh.F(f, j)];
        }
      }
    });
    for (int k = 0; k < 3; ++k) {
      surface[k].assign(static_cast<size_t>(M) * M, kNone);
      weight[k].assign(surface[k].size(), 0.f);
    }
    tbb::parallel_for(0, 3 * Bands(M), [&](int task) {
      const int k = task % 3, band = task / 3;
      std::vector<float>& d = surface[k];
      for (size_t i = 0; i < nf; ++i) {
        const PieceFace& pf = faces[3 * i + k];
        RasterizeTriangle(
            pf.q, M,
            [&](int x, int y, const Eigen::Vector3d& b) {
              const float v = static_cast<float>(b.dot(pf.value));
              const size_t t = static_cast<size_t>(y) * M + x;
              if (v <= d[t]) return;
              d[t] = v;
              weight[k][t] = static_cast<float>(b.dot(pf.w));
            },
            band * kBandRows, (band + 1) * kBandRows);
      }
    });
    std::array<Image, 3> blended = src;
    tbb::parallel_for(0, N, [&](int j) {
      const double t = texel_t(j);
      for (int i = 0; i < N; ++i) {
        const size_t idx = static_cast<size_t>(j / 2) * M + i / 2;
        const double s = texel_s(i);
        for (int k = 0; k < 3; ++k) {
          const double w_side = std::clamp(static_cast<double>(weight[k][idx]), 0.0, 1.0);
          if (surface[k][idx] == kNone || valid[k].at(i, j, 0) < 0.5f || w_side <= 1e-3 ||
              w_side >= 1 - 1e-3)
            continue;
          Eigen::Vector3d p;
          if (k == kFrontPiece) {
            p = {s, t, surface[k][idx]};
          } else {
            const int l = k - 1;
            const double z = k == kLeftPiece ? line_z[l][j] - (s - line_x[l][j])
                                             : line_z[l][j] + (s + line_x[l][j]);
            p = {k == kLeftPiece ? surface[k][idx] : -surface[k][idx], t, z};
            if ((k == kLeftPiece) != (p.x() >= 0)) continue;
          }
          // The same point in the other piece's source.
          const int other = k != kFrontPiece ? kFrontPiece : p.x() >= 0 ? kLeftPiece : kRightPiece;
          const double x = (PieceS(other, p, seam_lines) - s0) / (s1 - s0) * N;
          if (!(x >= 0 && x < N) || valid[other].at(static_cast<int>(x), j, 0) < 0.5f) continue;
          float there[3];
          SampleRgb(src[other], x, j + 0.5, there);
          const float w_here = static_cast<float>(k == kFrontPiece ? 1 - w_side : w_side);
          for (int c = 0; c < 3; ++c)
            blended[k].at(i, j, c) = w_here * src[k].at(i, j, c) + (1 - w_here) * there[c];
        }
      }
    });
    src = std::move(blended);
  }

  // Region masks along the feature lines, then the multiresolution spline.
  std::array<Image, 3> region;
  for (int k = 0; k < 3; ++k) region[k] = Image(N, N, 1, 0.f);
  for (int j = 0; j < N; ++j) {
    for (int i = 0; i < N; ++i) {
      const double s = texel_s(i);
      const int k = s > line_x[0][j] ? kLeftPiece : s < -line_x[1][j] ? kRightPiece : kFrontPiece;
      region[k].at(i, j, 0) = 1.f;
    }
  }
  int levels = options_.levels;
  if (levels == 0)
    for (int n = N; n > 16; n = (n + 1) / 2) ++levels;
  // The spline sum_k G(region_k) L(source_k), per level, is computed as
  // front + collapse(sum over the side pieces of G(region_k) L(source_k - front)): the regions'
  // Gaussian pyramids sum to one and the pyramids are linear, so two pyramids do the work of
  // three.
  std::array<std::vector<Image>, 2> weighted;
  tbb::parallel_for(0, 2, [&](int q) {
    const int k = q == 0 ? kLeftPiece : kRightPiece;
    Image difference = src[k];
    for (size_t p = 0; p < difference.pixels.size(); ++p)
      difference.pixels[p] -= src[kFrontPiece].pixels[p];
    weighted[q] = LaplacianPyramid(std::move(difference), levels + 1);
    const std::vector<Image> G = GaussianPyramid(std::move(region[k]), levels + 1);
    for (size_t l = 0; l < weighted[q].size(); ++l)
      for (size_t p = 0; p < weighted[q][l].pixels.size(); ++p)
        weighted[q][l].pixels[p] *= G[l].pixels[p / 3];
  });
  for (size_t l = 0; l < weighted[0].size(); ++l)
    for (size_t p = 0; p < weighted[0][l].pixels.size(); ++p)
      weighted[0][l].pixels[p] += weighted[1][l].pixels[p];
  r.image = CollapseLaplacian(weighted[0]);
  for (size_t p = 0; p < r.image.pixels.size(); ++p)
    r.image.pixels[p] = std::clamp(r.image.pixels[p] + src[kFrontPiece].pixels[p], 0.f, 1.f);

  // The textured mesh: new coordinates for skin and hair, the generic ones for eyes and teeth.
  Mesh& m = r.mesh;
  m = mesh;
  std::vector<Eigen::Vector2d> uv;
  std::map<int, int> old_uv;  // generic UV row -> new row (eyes, teeth)
  Eigen::MatrixXi FUV(mesh.num_faces(), 3);
  std::vector<bool> textured(mesh.num_faces(), false);
  for (int f : textured_faces_) textured[f] = true;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (textured[f]) continue;
    for (int j = 0; j < 3; ++j) {
      if (!mesh.has_uvs()) {
        FUV(f, j) = 0;
        continue;
      }
      const int o = mesh.FUV(f, j);
      auto [it, added] = old_uv.emplace(o, static_cast<int>(uv.size()));
      if (added) uv.emplace_back(mesh.UV(o, 0), mesh.UV(o, 1));
      FUV(f, j) = it->second;
    }
  }
  if (!mesh.has_uvs()) uv.emplace_back(0, 0);
  const int base = static_cast<int>(uv.size());
  for (const auto& q : st) uv.emplace_back((q.x() - s0) / (s1 - s0), (q.y() - t0) / (t1 - t0));
  for (size_t k = 0; k < textured_faces_.size(); ++k) {
    const int f = textured_faces_[k];
    for (int j = 0; j < 3; ++j) FUV(f, j) = base + uv_of[3 * mesh.F(f, j) + piece[k]];
  }
  m.UV.resize(static_cast<int>(uv.size()), 2);
  for (size_t i = 0; i < uv.size(); ++i) m.UV.row(static_cast<int>(i)) = uv[i].transpose();
  m.FUV = FUV;
  Material skin;
  skin.name = "skin";
  skin.base_color = {1.f, 1.f, 1.f};
  skin.texture = r.image;
  skin.texture_name = "texture.jpg";
  const int mat = static_cast<int>(m.materials.size());
  m.materials.push_back(std::move(skin));
  for (const char* name : {"skin", "hair"})
    if (const int p = m.FindPart(name); p >= 0) m.parts[p].material = mat;
  // Drop materials no part uses any more (the generic skin and hair colours).
  {
    std::vector<int> remap(m.materials.size(), -1);
    std::vector<Material> kept;
    for (auto& part : m.parts) {
      if (part.material < 0) continue;
      if (remap[part.material] < 0) {
        remap[part.material] = static_cast<int>(kept.size());
        kept.push_back(std::move(m.materials[part.material]));
      }
      part.material = remap[part.material];
    }
    m.materials = std::move(kept);
  }

  // Coverage: texels inside skin and hair faces, and how many of them show photo pixels.
  long sampled = 0, photo = 0;
  for (size_t i = 0; i < texel_piece.size(); ++i) {
    if (texel_piece[i] < 0) continue;
    ++sampled;
    photo += valid[texel_piece[i]].pixels[i] > 0.5f;
  }
  r.sampled_texels = static_cast<int>(sampled);
  r.photo_coverage = sampled > 0 ? static_cast<double>(photo) / sampled : 0;

  // Seams in texel coordinates, and how smooth the mosaic is across them.
  const double top = std::min(seam_lines[0].y.front(), seam_lines[1].y.front());
  const double bottom = std::max(seam_lines[0].y.back(), seam_lines[1].y.back());
  double across = 0, beside = 0;
  int n_across = 0, n_beside = 0;
  for (int j = 0; j < N; ++j) {
    const double t = texel_t(j);
    if (t > top || t < bottom) continue;
    for (int k = 0; k < 2; ++k) {
      const double s = k == 0 ? line_x[0][j] : -line_x[1][j];
      const double x = (s - s0) / (s1 - s0) * N;
      r.seams[k].emplace_back(x, j + 0.5);
      const int c = static_cast<int>(x);
      if (c < 10 || c + 10 >= N) continue;
      auto grad = [&](int cc) {
        return std::abs(Luma(r.image, cc + 1, j) - Luma(r.image, cc - 1, j)) / 2;
      };
      across += grad(c);
      ++n_across;
      beside += grad(c - 8) + grad(c + 8);
      n_beside += 2;
    }
  }
  r.seam_gradient_ratio =
      n_across > 0 && beside > 0 ? (across / n_across) / (beside / n_beside) : 0;

  // The step on the head: a vertex two pieces share, its two texture coordinates compared, against
  // the difference along an edge inside a piece.
  {
    auto luma_at = [&](const Eigen::Vector2d& q) {
      float c[3];
      SampleRgb(r.image, (q.x() - s0) / (s1 - s0) * N, (t1 - q.y()) / (t1 - t0) * N, c);
      return 0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2];
    };
    double step = 0, inside = 0;
    long n_step = 0, n_inside = 0;
    for (size_t v = 0; v < uv_of.size() / 3; ++v) {  // a vertex's rows, piece by piece
      int previous = -1;
      for (int k = 0; k < 3; ++k) {
        const int row = uv_of[3 * v + k];
        if (row < 0) continue;
        if (previous >= 0) {
          step += std::abs(luma_at(st[previous]) - luma_at(st[row]));
          ++n_step;
        }
        previous = row;
      }
    }
    for (size_t k = 0; k < textured_faces_.size(); ++k) {
      const int f = textured_faces_[k];
      for (int j = 0; j < 3; ++j) {
        const Eigen::Vector2d& a = st[uv_of[3 * mesh.F(f, j) + piece[k]]];
        const Eigen::Vector2d& b = st[uv_of[3 * mesh.F(f, (j + 1) % 3) + piece[k]]];
        inside += std::abs(luma_at(a) - luma_at(b));
        ++n_inside;
      }
    }
    r.boundary_vertices = static_cast<int>(n_step);
    r.boundary_step_ratio = n_step > 0 && inside > 0 ? (step / n_step) / (inside / n_inside) : 0;
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  *result = std::move(r);
  return Status::Ok();
}

ImageFidelity CompareImages(const Image& a, const Image& b, const Image& mask) {
  ImageFidelity out;
  if (a.width != b.width || a.height != b.height || mask.width != a.width ||
      mask.height != a.height)
    return out;
  double se = 0;
  long n = 0;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      if (mask.at(x, y, 0) <= 0.5f) continue;
      for (int c = 0; c < 3; ++c) {
        const double d =
            a.at(x, y, std::min(c, a.channels - 1)) - b.at(x, y, std::min(c, b.channels - 1));
        se += d * d;
      }
      ++n;
    }
  }
  out.pixels = static_cast<int>(n);
  if (n == 0) return out;
  const double mse = se / (3.0 * n);
  out.psnr_db = mse > 0 ? 10 * std::log10(1.0 / mse) : 99.0;
  // SSIM over 8x8 windows (stride 4) that lie inside the mask.
  const double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
  double ssim = 0;
  int windows = 0;
  for (int y = 0; y + 8 <= a.height; y += 4) {
    for (int x = 0; x + 8 <= a.width; x += 4) {
      bool inside = true;
      for (int yy = y; yy < y + 8 && inside; ++yy)
        for (int xx = x; xx < x + 8 && inside; ++xx) inside = mask.at(xx, yy, 0) > 0.5f;
      if (!inside) continue;
      double ma = 0, mb = 0, va = 0, vb = 0, cov = 0;
      for (int yy = y; yy < y + 8; ++yy)
        for (int xx = x; xx < x + 8; ++xx) ma += Luma(a, xx, yy), mb += Luma(b, xx, yy);
      ma /= 64, mb /= 64;
      for (int yy = y; yy < y + 8; ++yy) {
        for (int xx = x; xx < x + 8; ++xx) {
          const double da = Luma(a, xx, yy) - ma, db = Luma(b, xx, yy) - mb;
          va += da * da, vb += db * db, cov += da * db;
        }
      }
      va /= 63, vb /= 63, cov /= 63;
      ssim += ((2 * ma * mb + c1) * (2 * cov + c2)) / ((ma * ma + mb * mb + c1) * (va + vb + c2));
      ++windows;
    }
  }
  out.ssim = windows > 0 ? ssim / windows : 0;
  return out;
}

}  // namespace headclone
