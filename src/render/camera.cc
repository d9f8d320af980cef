#include "render/camera.h"

#include <Eigen/Geometry>
#include <cmath>

namespace headclone {

bool ParseView(const std::string& name, View* view) {
  if (name == "front")
    *view = View::kFront;
  else if (name == "side" || name == "left")
    *view = View::kSide;
  else if (name == "right")
    *view = View::kRightSide;
  else if (name == "three-quarter" || name == "3/4")
    *view = View::kThreeQuarter;
  else if (name == "back")
    *view = View::kBack;
  else
    return false;
  return true;
}

std::string ViewName(View view) {
  switch (view) {
    case View::kFront:
      return "front";
    case View::kSide:
      return "side";
    case View::kRightSide:
      return "right";
    case View::kThreeQuarter:
      return "three-quarter";
    case View::kBack:
      return "back";
  }
  return "front";
}

Eigen::Matrix3d ViewRotation(View view) {
  // Camera position direction (backward axis) for each view; up is always +y.
  Eigen::Vector3d back(0, 0, 1);
  switch (view) {
    case View::kFront:
      back = {0, 0, 1};
      break;
    case View::kSide:
      back = {1, 0, 0};
      break;
    case View::kRightSide:
      back = {-1, 0, 0};
      break;
    case View::kThreeQuarter:
      back = Eigen::Vector3d(1, 0, 1).normalized();
      break;
    case View::kBack:
      back = {0, 0, -1};
      break;
  }
  const Eigen::Vector3d up(0, 1, 0);
  const Eigen::Vector3d right = up.cross(back).normalized();
  Eigen::Matrix3d R;
  R.row(0) = right;
  R.row(1) = back.cross(right);
  R.row(2) = back;
  return R;
}

Eigen::Vector2d Camera::Project(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = rotation * (p - center);
  double s = pixels_per_unit;
  if (!orthographic) {
    const double f = 0.5 * height / std::tan(0.5 * fov_y_degrees * M_PI / 180.0);
    s = f / (distance - q.z());
  }
  return {0.5 * width + s * q.x(), 0.5 * height - s * q.y()};
}

double Camera::Depth(const Eigen::Vector3d& p) const {
  return distance - (rotation.row(2).dot(p - center));
}

Eigen::Matrix4f Camera::ViewMatrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = rotation;
  m.topRightCorner<3, 1>() = -rotation * Eye();
  return m.cast<float>();
}

Eigen::Matrix4f Camera::ProjectionMatrix(double n, double f) const {
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  if (orthographic) {
    const double hw = 0.5 * width / pixels_per_unit, hh = 0.5 * height / pixels_per_unit;
    P(0, 0) = 1.0 / hw;
    P(1, 1) = 1.0 / hh;
    P(2, 2) = -2.0 / (f - n);
    P(2, 3) = -(f + n) / (f - n);
    P(3, 3) = 1.0;
  } else {
    const double t = 1.0 / std::tan(0.5 * fov_y_degrees * M_PI / 180.0);
    P(0, 0) = t * height / width;
    P(1, 1) = t;
    P(2, 2) = -(f + n) / (f - n);
    P(2, 3) = -2.0 * f * n / (f - n);
    P(3, 2) = -1.0;
  }
  return P.cast<float>();
}

Camera FrameBox(const BoundingBox& box, View view, int width, int height, double margin,
                bool perspective) {
  Camera cam;
  cam.width = width;
  cam.height = height;
  cam.rotation = ViewRotation(view);
  cam.center = box.center();
  // Extent of the box's corners in the image plane.
  double hx = 0, hy = 0, hz = 0;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d c((i & 1) ? box.max.x() : box.min.x(),
                            (i & 2) ? box.max.y() : box.min.y(),
                            (i & 4) ? box.max.z() : box.min.z());
    const Eigen::Vector3d q = cam.rotation * (c - cam.center);
    hx = std::max(hx, std::abs(q.x()));
    hy = std::max(hy, std::abs(q.y()));
    hz = std::max(hz, std::abs(q.z()));
  }
  hx = std::max(hx, 1e-9);
  hy = std::max(hy, 1e-9);
  cam.pixels_per_unit = std::min(0.5 * width / (margin * hx), 0.5 * height / (margin * hy));
  cam.orthographic = !perspective;
  if (perspective) {
    const double half_h = 0.5 * height / cam.pixels_per_unit;
    cam.distance = hz + half_h / std::tan(0.5 * cam.fov_y_degrees * M_PI / 180.0);
  } else {
    cam.distance = 2.0 * std::max({hx, hy, hz}) + 1.0;
  }
  return cam;
}

Camera OrbitCamera(const BoundingBox& box, int width, int height, double yaw, double pitch,
                   double zoom) {
  Camera c = FrameBox(box, View::kFront, width, height, 1.15);
  const Eigen::Vector3d back(std::sin(yaw) * std::cos(pitch), std::sin(pitch),
                             std::cos(yaw) * std::cos(pitch));
  const Eigen::Vector3d right = Eigen::Vector3d::UnitY().cross(back).normalized();
  const Eigen::Vector3d up = back.cross(right);
  c.rotation.row(0) = right.transpose();
  c.rotation.row(1) = up.transpose();
  c.rotation.row(2) = back.transpose();
  c.pixels_per_unit *= zoom;
  return c;
}

}  // namespace headclone
