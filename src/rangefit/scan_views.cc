#include "rangefit/scan_views.h"

#include <cmath>

#include "render/studio_photos.h"

namespace headclone {

Eigen::Vector3d Unproject(const Camera& cam, const Eigen::Vector2d& px) {
  const Eigen::Vector3d right = cam.rotation.row(0).transpose(),
                        up = cam.rotation.row(1).transpose();
  return cam.center + (px.x() - cam.width / 2.0) / cam.pixels_per_unit * right -
         (px.y() - cam.height / 2.0) / cam.pixels_per_unit * up;
}

Status RenderScanViews(OffscreenRenderer* renderer, const Mesh& scan, int size, ScanViews* v) {
  const Eigen::Vector4i& box = v->box;
  const Eigen::Vector2d box_centre(box[0] + box[2] / 2.0, box[1] + box[3] / 2.0);
  v->face_width = box[2] / v->probe.pixels_per_unit;
  v->face_center = Unproject(v->probe, box_centre);
  const BoundingBox bb = ComputeBoundingBox(scan.V);
  // The framing of the studio photos the detectors were calibrated on: the head about half the
  // picture wide, the face a little below the centre.
  const double view = 2.5 * v->face_width;
  for (View which : {View::kFront, View::kSide}) {
    Camera cam = FrameBox(bb, which, size, size, 1.1);
    cam.pixels_per_unit = size / view;
    cam.center = {v->face_center.x(), v->face_center.y() + 0.05 * v->face_width,
                  bb.max.z() - 1.0 * v->face_width};
    (which == View::kFront ? v->front : v->side) = cam;
    RenderOptions lit = StudioLighting();
    lit.cull_back_faces = v->winding != 0;
    lit.albedo = true;  // the unlit colour of the same pass, for the texture
    // The side view without anti-aliasing: its texture is the sharper for it (the resolve blends
    // backdrop into the silhouette's and the profile's pixels: side PSNR 34.1 -> 36.7 dB on the
    // front scan) and the fit is as close. The front view keeps it: its landmarks and snakes
    // are the more exact for it (face median 0.205 mm against 0.217 mm).
    if (which == View::kSide) lit.samples = 1;
    Status s = renderer->Render(scan, cam, lit, which == View::kFront ? &v->front_rr : &v->side_rr);
    if (!s.ok()) return s;
  }
  return Status::Ok();
}

Eigen::Vector4i FaceBoxInFront(const ScanViews& v) {
  const Eigen::Vector4i& b = v.box;
  const Eigen::Vector2d a = v.front.Project(Unproject(v.probe, Eigen::Vector2d(b[0], b[1])));
  const Eigen::Vector2d c =
      v.front.Project(Unproject(v.probe, Eigen::Vector2d(b[0] + b[2], b[1] + b[3])));
  return Eigen::Vector4i(static_cast<int>(std::lround(a.x())), static_cast<int>(std::lround(a.y())),
                         static_cast<int>(std::lround(c.x() - a.x())),
                         static_cast<int>(std::lround(c.y() - a.y())));
}

void MatchSideFrame(NormalizedPhotos* photos) {
  const ViewFrame& ff = photos->front_frame;
  ViewFrame& sf = photos->side_frame;
  const Eigen::Vector2d nose = photos->side_m.nose_tip;
  const double z_nose = sf.ToModel(nose).x();
  sf.mm_per_pixel = ff.mm_per_pixel;
  sf.y0 = ff.y0;
  sf.origin.y() = ff.origin.y();
  sf.origin.x() = nose.x() - z_nose / (sf.h_sign * sf.mm_per_pixel);
}

Similarity ScanToFrame(const ScanViews& views, const NormalizedPhotos& photos) {
  auto to_frame = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d a = photos.front_frame.ToModel(views.front.Project(p));
    const Eigen::Vector2d b = photos.side_frame.ToModel(views.side.Project(p));
    return Eigen::Vector3d(a.x(), a.y(), b.x());
  };
  const Eigen::Vector3d o = to_frame(Eigen::Vector3d::Zero());
  Similarity out;
  out.scale = to_frame(Eigen::Vector3d::UnitX()).x() - o.x();
  out.translation = o;
  return out;
}

void UseUnlitViews(ScanViews* views, NormalizedPhotos* photos) {
  auto coverage = [](const RenderResult& rr) {
    Image c(rr.width, rr.height, 1, 0.f);
    for (int y = 0; y < rr.height; ++y)
      for (int x = 0; x < rr.width; ++x) c.at(x, y, 0) = rr.Covered(x, y) ? 1.f : 0.f;
    return c;
  };
  photos->front = std::move(views->front_rr.albedo);
  photos->front_coverage = coverage(views->front_rr);
  photos->side = std::move(views->side_rr.albedo);
  photos->side_coverage = coverage(views->side_rr);
}

}  // namespace headclone
