// A photo's geometry: turned about a point (roll and pitch corrections), and its camera's focal
// length in pixels.
#include <cmath>

#include "normalize/normalize_steps.h"

namespace headclone::normalize {

// The photo turned by -degrees about `center` (bilinear; outside pixels repeat the border, which
// is backdrop in a head photo).
Image Rotate(const Image& img, const Eigen::Vector2d& center, double degrees) {
  const double a = degrees * M_PI / 180, c = std::cos(a), s = std::sin(a);
  Image out(img.width, img.height, img.channels);
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      // Output pixel p comes from R(theta) (p - center) + center in the input.
      const double dx = x + 0.5 - center.x(), dy = y + 0.5 - center.y();
      const double sx = center.x() + c * dx - s * dy, sy = center.y() + s * dx + c * dy;
      for (int ch = 0; ch < img.channels; ++ch) out.at(x, y, ch) = img.Sample(sx, sy, ch);
    }
  }
  return out;
}

// Where the input's point q lands in Rotate(img, center, degrees): Rotate samples the input at
// center + M (p - center), so p = center + M^T (q - center).
Eigen::Vector2d Turned(const Eigen::Vector2d& q, const Eigen::Vector2d& center, double degrees) {
  const double a = degrees * M_PI / 180, c = std::cos(a), s = std::sin(a);
  const Eigen::Vector2d d = q - center;
  return center + Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
}

double FocalPixels(double focal_35mm, int width, int height) {
  return focal_35mm * std::hypot(width, height) / 43.2666;
}

}  // namespace headclone::normalize
