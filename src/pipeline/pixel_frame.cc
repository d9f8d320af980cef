#include "pipeline/pixel_frame.h"

#include <Eigen/Dense>

namespace headclone {

ViewFrame PixelFrame(const ViewFrame& frame, const FrameCorrection& c) {
  // ToPixel(m) = origin + (h_sign m_h, y0 - m_y) / mm. With (1 + s) m + o in place of m:
  // mm' = mm / (1 + s), origin_h' = origin_h + h_sign o_h / mm and
  // origin_v' = origin_v - (o_y + s y0) / mm.
  ViewFrame f = frame;
  f.mm_per_pixel = frame.mm_per_pixel / (1 + c.scale);
  f.origin.x() += frame.h_sign * c.offset_mm.x() / frame.mm_per_pixel;
  f.origin.y() -= (c.offset_mm.y() + c.scale * frame.y0) / frame.mm_per_pixel;
  return f;
}

FrameCorrection FitFrameCorrection(const std::vector<Eigen::Vector2d>& model,
                                   const std::vector<Eigen::Vector2d>& seen) {
  // seen - model = s model + o: unknowns (s, o_h, o_y), both coordinates sharing the scale.
  FrameCorrection fc;
  if (model.size() != seen.size() || model.size() < 3) return fc;
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < model.size(); ++i)
    for (int c = 0; c < 2; ++c) {
      const Eigen::Vector3d row(model[i][c], c == 0, c == 1);
      A += row * row.transpose();
      b += (seen[i][c] - model[i][c]) * row;
    }
  const Eigen::Vector3d x = A.ldlt().solve(b);
  if (!x.allFinite()) return fc;
  fc.scale = x[0];
  fc.offset_mm = {x[1], x[2]};
  return fc;
}

}  // namespace headclone
