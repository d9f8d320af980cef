#include "render/studio_photos.h"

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

}  // namespace headclone
