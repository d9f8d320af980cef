// The mosaic's layout (paper 2.4): the feature lines, the piece of each textured face, the seams
// the mosaic is cut along, every vertex's (s, t) in its pieces and the mosaic rectangle.
#include <algorithm>
#include <cmath>

#include "texture/mosaic.h"

namespace headclone::mosaic {

void FeatureLine::Build(const std::vector<Eigen::Vector3d>& pts) {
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

void FeatureLine::At(double t, double* xo, double* zo) const {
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

double PieceS(int piece, const Eigen::Vector3d& p, const std::array<FeatureLine, 2>& lines) {
  if (piece == kFrontPiece) return p.x();
  double xl, zl;
  lines[piece - 1].At(p.y(), &xl, &zl);
  return piece == kLeftPiece ? xl + (zl - p.z()) : -xl - (zl - p.z());
}

namespace {

// Positive in front of the feature line (toward the face) and inside it (toward the midline):
// a 45-degree split through the line at the point's height.
double FrontScore(const Eigen::Vector3d& c, const std::array<FeatureLine, 2>& lines) {
  double xl, zl;
  lines[c.x() >= 0 ? 0 : 1].At(c.y(), &xl, &zl);
  return (c.z() - zl) - (std::abs(c.x()) - xl);
}

int ChoosePiece(const Eigen::Vector3d& c, const std::array<FeatureLine, 2>& lines) {
  return FrontScore(c, lines) >= 0 ? kFrontPiece : c.x() >= 0 ? kLeftPiece : kRightPiece;
}

// The seams the mosaic is cut along, one point per 2 mm of height on each side: x is the widest
// |x| of the front piece's vertices there and z the most forward z of the side piece's, both
// dilated over 7 bins, then averaged over 7 bins. The front piece then never reaches past x in the
// mosaic, and the side piece (s = x + z - z_vertex) never comes inside it: every texel belongs to
// one piece. On the boundary between the pieces both give nearly the same s, so the mosaic is
// continuous there.
std::array<FeatureLine, 2> PieceSeams(const Eigen::MatrixXd& P, const Eigen::MatrixXi& F,
                                      const std::vector<int>& faces, const std::vector<int>& piece,
                                      const std::array<FeatureLine, 2>& feature) {
  std::array<FeatureLine, 2> out = feature;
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
      FeatureLine l;
      l.Build(pts);
      out[k] = l;
    }
  }
  return out;
}

}  // namespace

Status LayOutMosaic(const Eigen::MatrixXd& P, const Eigen::MatrixXi& F,
                    const std::vector<int>& textured_faces,
                    const std::array<std::vector<int>, 2>& line_points,
                    const Eigen::MatrixXd& points, int n, MosaicLayout* layout) {
  std::array<FeatureLine, 2> lines;
  for (int k = 0; k < 2; ++k) {
    std::vector<Eigen::Vector3d> pts;
    for (int i : line_points[k]) pts.push_back(points.row(i).transpose());
    lines[k].Build(pts);
    if (lines[k].y.size() < 3)
      return Status::ProcessingError("texture: the feature line has fewer than 3 distinct heights");
  }

  // Pieces of the textured faces, and the mosaic rectangle that holds all their coordinates.
  MosaicLayout l;
  l.n = n;
  l.piece.resize(textured_faces.size());
  l.uv_of.assign(3 * static_cast<size_t>(P.rows()), -1);
  for (size_t k = 0; k < textured_faces.size(); ++k) {
    const int f = textured_faces[k];
    const Eigen::Vector3d c = (P.row(F(f, 0)) + P.row(F(f, 1)) + P.row(F(f, 2))).transpose() / 3;
    l.piece[k] = ChoosePiece(c, lines);
    ++l.faces_per_piece[l.piece[k]];
  }
  l.seams = PieceSeams(P, F, textured_faces, l.piece, lines);
  for (size_t k = 0; k < textured_faces.size(); ++k) {
    const int f = textured_faces[k];
    for (int j = 0; j < 3; ++j) {
      const int v = F(f, j);
      if (int& row = l.uv_of[3 * v + l.piece[k]]; row < 0) {
        row = static_cast<int>(l.st.size());
        const Eigen::Vector3d p = P.row(v).transpose();
        l.st.emplace_back(PieceS(l.piece[k], p, l.seams), p.y());
      }
    }
  }
  double s0 = 1e300, s1 = -1e300, t0 = 1e300, t1 = -1e300;
  for (const auto& q : l.st) {
    s0 = std::min(s0, q.x()), s1 = std::max(s1, q.x());
    t0 = std::min(t0, q.y()), t1 = std::max(t1, q.y());
  }
  const double ms = 0.02 * (s1 - s0), mt = 0.02 * (t1 - t0);
  s0 -= ms, s1 += ms, t0 -= mt, t1 += mt;
  l.s0 = s0, l.s1 = s1, l.t0 = t0, l.t1 = t1;
  for (int k = 0; k < 2; ++k) {
    l.line_x[k].resize(n), l.line_z[k].resize(n);
    for (int j = 0; j < n; ++j) l.seams[k].At(l.TexelT(j), &l.line_x[k][j], &l.line_z[k][j]);
  }
  *layout = std::move(l);
  return Status::Ok();
}

}  // namespace headclone::mosaic
