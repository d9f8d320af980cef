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
  const double f = focal_35mm.value_or(0);
  const std::string source =
      focal_35mm ? "--focal-mm" : "orthographic (the default; --focal-mm sets a pinhole camera)";
  choice->cameras.front_focal_35mm = f;
  choice->cameras.side_focal_35mm = side.empty() ? 0 : f;
  st = choice->cameras.Check();
  if (!st.ok()) return Status::InvalidArgument("--focal-mm: " + st.message());
  choice->report["front"] = CameraReport(f, source, fi);
  if (!side.empty()) choice->report["side"] = CameraReport(f, source, si);
  return Status::Ok();
}

}  // namespace headclone
