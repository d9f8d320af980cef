#include "features/eye_aperture.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace headclone {
namespace {

// A pixel belongs to the eye, not the skin, when it is darker than both skin bands by this
// (iris, pupil, lashes; Y in 0..1), brighter than both by kBrighter (sclera), or less red than
// both by kLessRed (the chroma Cr over Y, which shading leaves alone: skin about 0.14, sclera and
// iris under 0.1).
constexpr double kDarker = 0.15, kBrighter = 0.08, kLessRed = 0.05;

Eigen::Vector3d YCrCb(const Image& im, int x, int y) {
  const double r = im.at(x, y, 0), g = im.channels > 1 ? im.at(x, y, 1) : r,
               b = im.channels > 2 ? im.at(x, y, 2) : r;
  const double Y = 0.299 * r + 0.587 * g + 0.114 * b;
  return {Y, 0.713 * (r - Y), 0.564 * (b - Y)};
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// y at x of the polyline through four points, x monotonic along it (clamped at its ends).
double Along(const std::array<Eigen::Vector2d, 4>& p, double x) {
  const double sgn = p[3].x() >= p[0].x() ? 1.0 : -1.0;
  if (sgn * (x - p[0].x()) <= 0) return p[0].y();
  for (int k = 0; k < 3; ++k) {
    if (sgn * (x - p[k + 1].x()) > 0) continue;
    const double dx = p[k + 1].x() - p[k].x();
    return std::abs(dx) < 1e-9 ? p[k].y()
                               : p[k].y() + (p[k + 1].y() - p[k].y()) * (x - p[k].x()) / dx;
  }
  return p[3].y();
}

// The colour of a band of skin: the medians of its luminance and of its redness (Cr / Y).
struct SkinBand {
  double y = 0, red = 0;
};

double Redness(const Eigen::Vector3d& c) { return c(0) > 0.02 ? c(1) / c(0) : 0.0; }

// The band between rows y0(x) and y1(x) for columns xa..xb.
template <typename Y0, typename Y1>
SkinBand Band(const Image& im, int xa, int xb, Y0 y0, Y1 y1) {
  std::vector<double> ys, reds;
  for (int x = xa; x <= xb; ++x)
    for (int y = static_cast<int>(y0(x)); y <= static_cast<int>(y1(x)); ++y)
      if (y >= 0 && y < im.height) {
        const Eigen::Vector3d c = YCrCb(im, x, y);
        ys.push_back(c(0));
        reds.push_back(Redness(c));
      }
  return {Median(ys), Median(reds)};
}

}  // namespace

EyeAperture MeasureEyeAperture(const Image& im, const std::array<Eigen::Vector2d, 6>& e) {
  EyeAperture a;
  a.width_px = (e[3] - e[0]).norm();
  const double w = a.width_px;
  if (w < 8) return a;
  // The eye's middle: from 30 % to 70 % of the way between the corners.
  const double x0 = e[0].x() + 0.3 * (e[3].x() - e[0].x()),
               x1 = e[0].x() + 0.7 * (e[3].x() - e[0].x());
  const int xa = static_cast<int>(std::floor(std::min(x0, x1))),
            xb = static_cast<int>(std::ceil(std::max(x0, x1)));
  const std::array<Eigen::Vector2d, 4> upper_lid = {e[0], e[1], e[2], e[3]},
                                       lower_lid = {e[0], e[5], e[4], e[3]};
  auto upper = [&](double x) { return Along(upper_lid, x); };
  auto lower = [&](double x) { return Along(lower_lid, x); };
  // The window: from a tenth of the width above dlib's upper lid to a twentieth below its
  // lower lid. The skin: the lid skin from 0.12 to 0.22 widths above the upper lid, and the skin
  // from 0.15 to 0.3 widths below the lower lid (often in the eye's shadow).
  const int top = static_cast<int>(std::floor(std::min(upper(xa), upper(xb)) - 0.22 * w)),
            bottom = static_cast<int>(std::ceil(std::max(lower(xa), lower(xb)) + 0.3 * w));
  if (xa < 0 || top < 0 || xb >= im.width || bottom >= im.height) return a;
  const SkinBand above = Band(
                     im, xa, xb, [&](int x) { return upper(x) - 0.22 * w; },
                     [&](int x) { return upper(x) - 0.12 * w; }),
                 below = Band(
                     im, xa, xb, [&](int x) { return lower(x) + 0.15 * w; },
                     [&](int x) { return lower(x) + 0.3 * w; });
  const double darkest = std::min(above.y, below.y) - kDarker,
               brightest = std::max(above.y, below.y) + kBrighter,
               least_red = std::min(above.red, below.red) - kLessRed;
  auto is_skin = [&](int x, int y) {
    const Eigen::Vector3d c = YCrCb(im, x, y);
    return c(0) >= darkest && c(0) <= brightest && (c(0) < 0.05 || Redness(c) >= least_red);
  };
  std::vector<double> heights;
  std::vector<std::pair<double, Eigen::Vector3d>> eye_pixels;  // luminance, RGB; middle columns
  std::array<std::vector<double>, 3> line_rows;  // per lid point, the eye rows near its column
  const std::array<double, 3> at = {e[1].x(), 0.5 * (e[1].x() + e[2].x()), e[2].x()};
  const int reach = std::max(1, static_cast<int>(0.05 * w));
  for (int x = static_cast<int>(std::floor(std::min(e[1].x(), e[2].x()))) - reach;
       x <= static_cast<int>(std::ceil(std::max(e[1].x(), e[2].x()))) + reach; ++x) {
    if (x < 0 || x >= im.width) continue;
    int count = 0;
    double sum = 0;
    const int y0 = std::max(0, static_cast<int>(upper(x) - 0.1 * w)),
              y1 = std::min(im.height - 1, static_cast<int>(lower(x) + 0.05 * w));
    for (int y = y0; y <= y1; ++y) {
      if (is_skin(x, y)) continue;
      ++count;
      sum += y;
      if (x >= xa && x <= xb && im.channels >= 3)
        eye_pixels.emplace_back(YCrCb(im, x, y)(0),
                                Eigen::Vector3d(im.at(x, y, 0), im.at(x, y, 1), im.at(x, y, 2)));
    }
    if (x >= xa && x <= xb) heights.push_back(count);
    if (count == 0) continue;
    for (int k = 0; k < 3; ++k)
      if (std::abs(x - at[k]) <= reach) line_rows[k].push_back(sum / count);
  }
  a.opening_px = Median(heights);
  a.closed = a.opening_px < kClosedEyeOpening * w;
  if (!a.closed) {
    std::sort(eye_pixels.begin(), eye_pixels.end(),
              [](const auto& p, const auto& q) { return p.first < q.first; });
    const size_t lo = eye_pixels.size() * 15 / 100, hi = eye_pixels.size() * 55 / 100;
    if (hi - lo < 20) return a;
    std::array<std::vector<double>, 3> ch;
    for (size_t k = lo; k < hi; ++k)
      for (int c = 0; c < 3; ++c) ch[c].push_back(eye_pixels[k].second(c));
    for (int c = 0; c < 3; ++c) a.iris_rgb(c) = Median(ch[c]);
    a.iris_seen = true;
    return a;
  }
  for (int k = 0; k < 3; ++k) {
    const double fallback = k == 0 ? e[5].y() : k == 2 ? e[4].y() : 0.5 * (e[4].y() + e[5].y());
    a.lid_line_y[k] = line_rows[k].empty() ? fallback : Median(line_rows[k]);
  }
  return a;
}

}  // namespace headclone
