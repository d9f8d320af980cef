#include "eval/texture_fidelity.h"

#include <algorithm>

#include "eval/image_fidelity.h"

namespace headclone {

Status TextureFidelity(OffscreenRenderer* renderer, const GenericHead& head, const PhotoHead& r,
                       nlohmann::json* out) {
  for (View v : {View::kFront, View::kSide}) {
    const bool is_front = v == View::kFront;
    const Camera pc = PhotoCamera(r, v);
    Image render, mask;
    Status st = RerenderInPhotoView(renderer, r, v, &render, &mask);
    if (!st.ok()) return st;
    auto px = [&](const char* name) {
      return pc.Project(r.points3d.points.row(head.FindPoint(name)).transpose());
    };
    const double top = px("hairline_mid").y(), bottom = px("chin_bottom").y();
    double left = px("face_cheekbone_r").x(), right = px("face_cheekbone_l").x();
    if (!is_front) left = px("nose_tip").x(), right = px("tragus_l").x();
    for (int y = 0; y < mask.height; ++y)
      for (int x = 0; x < mask.width; ++x)
        if (y < top || y > bottom || x < std::min(left, right) || x > std::max(left, right))
          mask.at(x, y, 0) = 0;
    // Where the photo is a scan's view, only what the scan covers.
    const Image& coverage = is_front ? r.photos.front_coverage : r.photos.side_coverage;
    if (coverage.width == mask.width && coverage.height == mask.height)
      for (size_t i = 0; i < mask.pixels.size(); ++i) mask.pixels[i] *= coverage.pixels[i];
    const ImageFidelity fid =
        CompareImages(render, is_front ? r.photos.front : r.photos.side, mask);
    (*out)[is_front ? "front" : "side"] = {
        {"psnr_db", fid.psnr_db}, {"ssim", fid.ssim}, {"pixels", fid.pixels}};
  }
  return Status::Ok();
}

}  // namespace headclone
