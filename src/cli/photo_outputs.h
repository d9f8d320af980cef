#pragma once
// Writing the outputs of the photo path into a folder: the textured head (head.glb, head.wrl,
// head.iv, head.obj + head.mtl, texture.jpg), features.json, report.json, preview.png
// (docs/cli.md lists them).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pipeline/photo_pipeline.h"
#include "render/offscreen_renderer.h"

namespace headclone::cli {

struct PhotoOutputOptions {
  int jpeg_quality = 92;  ///< texture.jpg (1..100)
};

/// The files WritePhotoOutputs writes, in order.
extern const std::vector<std::string> kPhotoOutputFiles;

/// Writes every output file (each atomically); `report_extra` is merged into report.json.
Status WritePhotoOutputs(const std::string& folder, const GenericHead& head,
                         const PhotoHead& result, OffscreenRenderer* renderer,
                         const PhotoOutputOptions& options, const nlohmann::json& report_extra,
                         nlohmann::json* report);

}  // namespace headclone::cli
