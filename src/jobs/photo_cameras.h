#pragma once
// jobs: the cameras of a photo pair (PhotoCameras) from the user's --focal-mm, and what the
// photos' EXIF says of them, for report.json.
//
// The pinhole correction (ViewFrame::Orthographic) is applied only when the user asks for it:
// on the one pair with a known camera (shared/data/bench/lps-photo, 50 mm equivalent at 1 m) it
// made the face error worse (docs/photo_path.md), so the EXIF focal length is reported, not
// used, until the correction is shown to help.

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

/// Both photos take `focal_35mm` when given (0: orthographic), otherwise orthographic cameras;
/// the report gives each photo's EXIF focal length too. `side` may be empty. Errors name the
/// file.
Status ChoosePhotoCameras(const std::string& front, const std::string& side,
                          std::optional<double> focal_35mm, PhotoCameraChoice* choice);

}  // namespace headclone
