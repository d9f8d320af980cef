#pragma once
// The calibration PhotoPipeline::Create measures on the generic head's own photos (the detectors
// against the generic head's point definitions), kept in a file so that a process loads it
// instead of photographing and detecting the generic head again. The build writes the file
// (tools/make_calibration, for the photo path's and the scan path's default options) and
// installs it beside the face detector; docs/photo_path.md ("The calibration file") describes it.
//
// Format (JSON, version 1; doubles as JSON numbers with the digits that read back to the same
// double, so a loaded calibration is exactly the computed one):
//   {"format": "headclone detection calibration", "version": 1,
//    "generic_head": "<GenericHeadFingerprint>",
//    "calibrations": [{"key": {<CalibrationKey>}, "yaw_bias_degrees": d,
//                      "side_height_bias_mm": {"<mark>": d, ...},
//                      "points": [{"name": "<feature point>", "front": [x, y],
//                                  "side": [z, y]}, ...]}, ...]}
// "points" follow GenericHead::points in order.

#include <string>
#include <vector>

#include "core/generic_head.h"
#include "features/photo_features.h"
#include "normalize/photo_normalize.h"
#include "pipeline/pixel_frame.h"

namespace headclone {

/// What the generic head's own photos measure (PhotoPipeline::Create): the side frame's height
/// bias per profile mark, the detectors' offsets per feature point and the yaw measure's reading.
struct PhotoCalibration {
  NormalizeCalibration normalize;
  DetectionCalibration detection;
  double yaw_bias_degrees = 0;
  /// Where the frames' millimetres truly are in the generic head's own photos (pixel_frame.h).
  FrameCorrection front_frame, side_frame;
  bool operator==(const PhotoCalibration& o) const {
    return normalize.side_height_bias_mm == o.normalize.side_height_bias_mm &&
           detection.front == o.detection.front && detection.side == o.detection.side &&
           yaw_bias_degrees == o.yaw_bias_degrees && front_frame == o.front_frame &&
           side_frame == o.side_frame;
  }
};

/// The calibration file the build writes (tools/make_calibration): the installed copy
/// (share/headclone/models beside the executable's bin/) when there is one, else the build
/// tree's (core/data_folder.h).
std::string DefaultCalibrationFile();

/// A hash (FNV-1a, 64 bits, as 16 hex digits) of everything of `head` the calibration reads:
/// the mesh as rendered (positions, faces, UVs, normals, colours, materials with their
/// textures, parts), the feature points and the wireframes. Another generic head, or the same
/// one changed in memory, has another fingerprint.
std::string GenericHeadFingerprint(const GenericHead& head);

/// What a calibration depends on besides the generic head, as a JSON object's text: the
/// renderer that photographed it (OffscreenRenderer::RendererName) and every option of the
/// normalization and the detection that can change what they measure on the generic head's
/// photos. A model file counts by its file name and size (the installed copy and the build
/// tree's are the same file); NormalizeOptions::require_side does not count (it only refuses a
/// side photo that would otherwise be left out, and the generic head's is never left out).
std::string CalibrationKey(const std::string& renderer_name, const NormalizeOptions& normalize,
                           const FeatureDetectionOptions& features);

struct CalibrationEntry {
  std::string key;  ///< CalibrationKey
  PhotoCalibration calibration;
};

/// Writes the calibrations of `head` (atomically). Errors: a non-finite number, entries whose
/// sizes are not the head's point count, an output error naming the file.
Status WriteCalibrationFile(const std::string& path, const GenericHead& head,
                            const std::vector<CalibrationEntry>& entries);

/// Reads the calibration for `key` from `path`: *found false (and *calibration untouched) when
/// the file is fine but holds none for that key. Errors, naming the file: a missing or
/// malformed file, another format or version, a file made for another generic head (its
/// fingerprint, or its points, differ from `head`'s).
Status ReadCalibrationFile(const std::string& path, const GenericHead& head, const std::string& key,
                           PhotoCalibration* calibration, bool* found);

}  // namespace headclone
