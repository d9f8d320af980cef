#pragma once
// One scan converted into an output folder: read, fit (rangefit), write the photo path's outputs
// with the scan's figures in report.json. Shared by `headclone scan` and `headclone batch`.

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/photo_outputs.h"
#include "rangefit/range_fit.h"

namespace headclone::cli {

struct ScanJobResult {
  nlohmann::json report;                  ///< what report.json holds
  std::map<std::string, double> seconds;  ///< read, per fitting stage, write
  std::vector<std::string> warnings;
};

/// A scan's texture may have at most 8192 x 8192 pixels (decoded as floats: 805 MB) and is
/// reduced (halved with the pyramid's filter) until it has at most 4096 a side.
constexpr int64_t kMaxScanTexturePixels = int64_t{8192} * 8192;
constexpr int kMaxScanTextureSide = 4096;

/// Reads a scan (any mesh format) and checks that it has faces; large textures are reduced (see
/// kMaxScanTextureSide, with a warning). Errors name the file.
Status ReadScan(const std::string& input, Mesh* scan);

/// Fits `scan` (read from `input`) and writes the outputs into `folder` (created when missing).
/// Errors name the input file.
Status ConvertScan(const ScanFitter& fitter, const GenericHead& head, const std::string& input,
                   const Mesh& scan, const std::string& folder, const PhotoOutputOptions& output,
                   ScanJobResult* result);

}  // namespace headclone::cli
