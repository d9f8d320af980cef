#pragma once
// jobs: one range scan converted into an output folder: read, fit (rangefit), write the head's
// outputs (jobs/head_outputs.h) with the scan's figures in report.json. `headclone scan` runs one,
// jobs/scan_batch.h many.

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "jobs/head_outputs.h"
#include "rangefit/range_fit.h"

namespace headclone {

struct ScanJobOptions {
  ScanFitOptions fit;        ///< the fit (rangefit/range_fit.h)
  HeadOutputOptions output;  ///< the written files
  Status Check() const;
};

/// The effective options as report.json and batch.json record them: every option of the scan fit's
/// own steps (views, depths, fine fit, refinement, parts), the texture's size and the output's
/// JPEG quality, and head.glb's blendshape set when not the default; the photo path's other options
/// are that release's defaults.
nlohmann::json OptionsJson(const ScanJobOptions& options);

struct ScanJobSummary {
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

/// Fits `scan` (read from `input`) by `fitter` (made once, ScanFitter::Create, and used for many
/// scans) and writes the outputs into `folder` (created when missing; all files or none). Errors
/// name the input file.
Status ConvertScan(const ScanFitter& fitter, const GenericHead& head, const std::string& input,
                   const Mesh& scan, const std::string& folder, const HeadOutputOptions& output,
                   ScanJobSummary* result);

/// The whole job for one scan: reads `input` (first: a bad file is refused before the models
/// load), loads the generic head, makes the fitter, and converts the scan into `folder` (created
/// when missing; one batch or scan at a time on a folder, a second one is refused at once; a
/// folder this call created goes again when the job fails).
Status RunScanJob(const std::string& input, const std::string& folder,
                  const ScanJobOptions& options, ScanJobSummary* summary);

}  // namespace headclone
