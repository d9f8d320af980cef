// make_calibration GENERIC_MODELS OUT: the calibration on the generic head's own photos
// (PhotoPipeline::Create photographs the generic head and runs the detection on it), measured
// once for the photo path's default options and once for the scan path's (ScanFitOptions), and
// written to OUT (pipeline/calibration_file.h). The build runs it; a process with those options
// then loads OUT instead of measuring it again (a few seconds).

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "core/generic_head.h"
#include "pipeline/calibration_file.h"
#include "pipeline/photo_pipeline.h"
#include "rangefit/range_fit.h"

int main(int argc, char** argv) {
  using namespace headclone;
  if (argc != 3) {
    std::fprintf(stderr, "usage: make_calibration GENERIC_MODELS OUT\n");
    return 2;
  }
  const std::string folder = argv[1];
  const std::filesystem::path out = argv[2];
  GenericHead head;
  Status s = LoadGenericHead(folder, &head);
  std::vector<CalibrationEntry> entries;
  for (PhotoPipelineOptions options : {PhotoPipelineOptions(), ScanFitOptions().pipeline}) {
    if (!s.ok()) break;
    options.calibration_file.clear();  // measured here, never read
    std::unique_ptr<PhotoPipeline> pipeline;
    if (!(s = PhotoPipeline::Create(head, options, &pipeline)).ok()) break;
    entries.push_back({pipeline->calibration_key(), pipeline->calibration()});
  }
  if (s.ok()) {
    std::error_code ec;
    if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path(), ec);
    s = WriteCalibrationFile(out.string(), head, entries);
  }
  if (!s.ok()) {
    std::fprintf(stderr, "make_calibration: %s\n", s.message().c_str());
    return 1;
  }
  return 0;
}
