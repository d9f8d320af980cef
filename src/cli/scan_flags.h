#pragma once
// The fitting and output flags `headclone scan` and `headclone batch` share (defined in
// cmd_scan.cc).

#include <CLI/CLI.hpp>

#include "jobs/scan_job.h"

namespace headclone::cli {

/// --texture-size, --texture-quality, --blendshapes, --render-size, --depth-neighbours,
/// --no-fine-fit and
/// --no-refine, bound to `fit` and `output` (the two flags to `no_fine` and `no_refine`).
void AddScanFitOptions(CLI::App* cmd, ScanFitOptions* fit, HeadOutputOptions* output, bool* no_fine,
                       bool* no_refine);

}  // namespace headclone::cli
