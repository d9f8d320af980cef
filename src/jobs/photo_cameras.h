#pragma once
// jobs: the cameras of a photo pair (PhotoCameras): the user's --focal-mm, else each photo's
// EXIF focal length, else orthographic; what was chosen and why goes into report.json.
//
// A pinhole camera's perspective is undone to first order (ViewFrame::Orthographic). On
// synthetic subjects photographed from 1 m the clone's error is about half of what the
// orthographic assumption gives (bench/photo_matrix_bench, docs/photo_path.md); without a focal
// length the cameras stay orthographic, which is right for studio renders and long lenses.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "normalize/photo_normalize.h"

namespace headclone {

struct PhotoCameraChoice {
  PhotoCameras cameras;
  nlohmann::json report;  ///< per photo: focal_35mm used, its source, and the EXIF's
};

/// Both photos take `focal_35mm` when given (0: orthographic); otherwise each photo its EXIF's
/// 35 mm-equivalent focal length when the EXIF gives one, else an orthographic camera. The
/// report gives each photo's choice, its source and the EXIF's figure. `side` may be empty.
/// Errors name the file.
Status ChoosePhotoCameras(const std::string& front, const std::string& side,
                          std::optional<double> focal_35mm, PhotoCameraChoice* choice);

}  // namespace headclone
