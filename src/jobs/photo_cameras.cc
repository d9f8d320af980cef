#include "jobs/photo_cameras.h"

namespace headclone {

namespace {

nlohmann::json CameraReport(double focal_35mm, const std::string& source,
                            const PhotoCameraInfo& exif) {
  nlohmann::json j{{"focal_35mm", focal_35mm}, {"source", source}, {"exif", exif.exif}};
  if (exif.focal_35mm > 0) {
    j["exif_focal_35mm"] = exif.focal_35mm;
    j["exif_focal_source"] = exif.focal_source;
  }
  return j;
}

}  // namespace

Status ChoosePhotoCameras(const std::string& front, const std::string& side,
                          std::optional<double> focal_35mm, PhotoCameraChoice* choice) {
  *choice = PhotoCameraChoice();
  PhotoCameraInfo fi, si;
  Status st = ReadPhotoCameraInfo(front, &fi);
  if (st.ok() && !side.empty()) st = ReadPhotoCameraInfo(side, &si);
  if (!st.ok()) return st;
  auto choose = [&](const PhotoCameraInfo& exif, double* f) -> std::string {
    if (focal_35mm) return *f = *focal_35mm, "--focal-mm";
    if (exif.focal_35mm > 0) return *f = exif.focal_35mm, "EXIF " + exif.focal_source;
    *f = 0;
    return "orthographic (the photo's EXIF gives no focal length; --focal-mm sets one)";
  };
  double ff = 0, sf = 0;
  const std::string front_source = choose(fi, &ff);
  choice->cameras.front_focal_35mm = ff;
  choice->report["front"] = CameraReport(ff, front_source, fi);
  if (!side.empty()) {
    const std::string side_source = choose(si, &sf);
    choice->cameras.side_focal_35mm = sf;
    choice->report["side"] = CameraReport(sf, side_source, si);
  }
  st = choice->cameras.Check();
  if (!st.ok()) return Status::InvalidArgument("--focal-mm: " + st.message());
  return Status::Ok();
}

}  // namespace headclone
