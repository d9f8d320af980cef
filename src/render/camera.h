#pragma once
// Cameras for the offscreen renderer and for everything that projects model points to pixels.
// Pixel convention everywhere in headclone: x to the right, y down, origin at the top-left corner
// of the image, pixel centres at integer + 0.5.

#include <Eigen/Core>
#include <string>

#include "core/mesh.h"

namespace headclone {

/// Named views of a head in the MPEG-4 frame (+x subject's left, +y up, +z out of the face).
enum class View {
  kFront,  ///< camera on +z looking at the face
  kSide,   ///< camera on +x (the subject's left side): nose toward image left, -z to the right
  kThreeQuarter,  ///< camera 45 degrees between front and the subject's left
  kBack,          ///< camera on -z
  kRightSide,     ///< camera on -x (the subject's right side): nose toward image right
};

/// Parses "front", "side", "left", "right", "three-quarter", "back". Returns false when unknown.
bool ParseView(const std::string& name, View* view);
std::string ViewName(View view);

struct Camera {
  int width = 512;
  int height = 512;
  bool orthographic = true;
  /// Rows are the camera axes in model coordinates: right, up, backward (camera looks along -row
  /// 2).
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< model point that lands on the image centre
  double pixels_per_unit = 1.0;                      ///< orthographic scale (pixels per model unit)
  double distance = 1000.0;     ///< eye distance from `center` along the backward axis
  double fov_y_degrees = 30.0;  ///< perspective only

  /// Projects a model point to continuous pixel coordinates.
  Eigen::Vector2d Project(const Eigen::Vector3d& p) const;
  /// Distance in front of the camera plane (model units): what the depth readback returns.
  double Depth(const Eigen::Vector3d& p) const;
  Eigen::Vector3d Eye() const { return center + distance * rotation.row(2).transpose(); }
  /// OpenGL matrices (column-major use), view and projection for near/far chosen to enclose `box`.
  Eigen::Matrix4f ViewMatrix() const;
  Eigen::Matrix4f ProjectionMatrix(double near_plane, double far_plane) const;
};

/// Rotation for a named view (rows: right, up, backward).
Eigen::Matrix3d ViewRotation(View view);

/// A camera that frames `box` in a `width` x `height` image from `view`, with `margin` (>1) of
/// room around it. Orthographic unless `perspective`.
Camera FrameBox(const BoundingBox& box, View view, int width, int height, double margin = 1.15,
                bool perspective = false);

/// An interactive view's camera: the box framed from the front (margin 1.15), then turned about
/// it by `yaw` (radians, about the vertical) and `pitch` (about the horizontal), and magnified
/// by `zoom`.
Camera OrbitCamera(const BoundingBox& box, int width, int height, double yaw, double pitch,
                   double zoom);

}  // namespace headclone
