#include "render/studio_photos.h"

#include <cmath>

namespace headclone {

RenderOptions StudioLighting() {
  RenderOptions o;
  o.background = {0.93f, 0.93f, 0.91f};
  o.light_direction = {-0.4f, 0.45f, 0.8f};
  return o;
}

Status RenderSubjectPhotos(OffscreenRenderer* renderer, const Mesh& mesh, int size,
                           SubjectPhotos* photos, const RenderOptions& o) {
  if (size < 128 || size > 4096) return Status::InvalidArgument("photo size must be in 128..4096");
  const BoundingBox box = ComputeBoundingBox(mesh.V);
  SubjectPhotos p;
  p.front_camera = FrameBox(box, View::kFront, size, size, 1.12);
  p.side_camera = FrameBox(box, View::kSide, size, size, 1.12);
  // One scale for both photos, as a fixed studio camera would give.
  p.side_camera.pixels_per_unit = p.front_camera.pixels_per_unit =
      std::min(p.front_camera.pixels_per_unit, p.side_camera.pixels_per_unit);
  RenderResult r;
  Status s = renderer->Render(mesh, p.front_camera, o, &r);
  if (!s.ok()) return s;
  p.front = r.color;
  if (!(s = renderer->Render(mesh, p.side_camera, o, &r)).ok()) return s;
  p.side = r.color;
  *photos = std::move(p);
  return Status::Ok();
}

Camera PhotoSetupCamera(const BoundingBox& box, double yaw_degrees, double distance_mm, int size) {
  Camera cam = FrameBox(box, View::kFront, size, size, 1.12);
  const double t = yaw_degrees * M_PI / 180;
  cam.rotation.row(0) = Eigen::Vector3d(std::cos(t), 0, -std::sin(t));
  cam.rotation.row(1) = Eigen::Vector3d(0, 1, 0);
  cam.rotation.row(2) = Eigen::Vector3d(std::sin(t), 0, std::cos(t));
  if (distance_mm > 0) {
    const Eigen::Vector3d half = 0.5 * (box.max - box.min);
    const double to_surface = std::abs(std::cos(t)) * half.z() + std::abs(std::sin(t)) * half.x();
    cam.orthographic = false;
    cam.distance = distance_mm + to_surface;
    const double f = cam.pixels_per_unit * cam.distance;  // the same scale at the centre
    cam.fov_y_degrees = 2 * std::atan(0.5 * size / f) * 180 / M_PI;
  }
  return cam;
}

double Focal35mm(const Camera& cam) {
  if (cam.orthographic) return 0;
  const double f = 0.5 * cam.height / std::tan(0.5 * cam.fov_y_degrees * M_PI / 180);
  return f * 43.2666 / std::hypot(cam.width, cam.height);
}

}  // namespace headclone
