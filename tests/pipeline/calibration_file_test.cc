// The calibration on the generic head's own photos as the build writes it
// (pipeline/calibration_file.h): loaded exactly as measured, and refused when it is not the
// generic head's, not these options' or not a calibration file at all.
#include "pipeline/calibration_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "pipeline/photo_pipeline.h"
#include "support/fixtures.h"

namespace headclone {
namespace {

class CalibrationFile : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    head_ = new GenericHead;
    ASSERT_TRUE(LoadGenericHead(DefaultGenericModelsFolder(), head_).ok());
    ASSERT_TRUE(PhotoPipeline::Create(*head_, PhotoPipelineOptions(), &pipeline_).ok());
  }
  static void TearDownTestSuite() {
    pipeline_.reset();
    delete head_;
  }
  static GenericHead* head_;
  static std::unique_ptr<PhotoPipeline> pipeline_;
};
GenericHead* CalibrationFile::head_ = nullptr;
std::unique_ptr<PhotoPipeline> CalibrationFile::pipeline_;

TEST_F(CalibrationFile, TheBuildsFileHoldsThePhotoPathsCalibration) {
  ASSERT_TRUE(std::filesystem::exists(DefaultCalibrationFile())) << DefaultCalibrationFile();
  EXPECT_TRUE(pipeline_->calibration_loaded());
  EXPECT_EQ(pipeline_->calibration().detection.front.size(), head_->points.size());
}

TEST_F(CalibrationFile, AStaleFileIsRefusedAndTheCalibrationMeasuredIsTheLoadedOneExactly) {
  // The file written for the generic head with one vertex moved is not the generic head's.
  GenericHead moved = *head_;
  moved.mesh.V(0, 0) += 1e-9;
  EXPECT_NE(GenericHeadFingerprint(moved), GenericHeadFingerprint(*head_));
  testing::TempDir dir;
  const std::string path = dir.path("stale.json");
  ASSERT_TRUE(
      WriteCalibrationFile(path, moved, {{pipeline_->calibration_key(), pipeline_->calibration()}})
          .ok());
  PhotoCalibration c;
  bool found = true;
  const Status s = ReadCalibrationFile(path, *head_, pipeline_->calibration_key(), &c, &found);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find(path + ": made for another generic head"), std::string::npos)
      << s.message();
  EXPECT_FALSE(found);
  // Given that file the pipeline measures the calibration itself: the very numbers the build's
  // file holds.
  PhotoPipelineOptions o;
  o.calibration_file = path;
  std::unique_ptr<PhotoPipeline> measured;
  ASSERT_TRUE(PhotoPipeline::Create(*head_, o, &measured).ok());
  EXPECT_FALSE(measured->calibration_loaded());
  EXPECT_GT(measured->create_seconds().at("calibration"), 0);
  EXPECT_TRUE(measured->calibration() == pipeline_->calibration());
  EXPECT_FALSE(measured->calibration().normalize.side_height_bias_mm.empty());
  EXPECT_NE(measured->calibration().yaw_bias_degrees, 0);
}

TEST_F(CalibrationFile, WrittenNumbersReadBackExactly) {
  PhotoCalibration c = pipeline_->calibration();
  c.yaw_bias_degrees = 0.1 + 0.2;  // not 0.3: every digit counts
  c.detection.front[0] = {1.0 / 3, -2.0 / 7};
  c.normalize.side_height_bias_mm["chin"] = 5e-324;
  testing::TempDir dir;
  const std::string path = dir.path("c.json");
  const std::string key = pipeline_->calibration_key();
  ASSERT_TRUE(WriteCalibrationFile(path, *head_, {{key, c}}).ok());
  PhotoCalibration r;
  bool found = false;
  ASSERT_TRUE(ReadCalibrationFile(path, *head_, key, &r, &found).ok());
  EXPECT_TRUE(found);
  EXPECT_TRUE(r == c);
}

TEST_F(CalibrationFile, OtherOptionsAreNotFoundAndTheScanPathsAre) {
  PhotoCalibration c;
  bool found = true;
  PhotoPipelineOptions o;
  o.features.snakes = false;
  const std::string renderer = pipeline_->renderer()->RendererName();
  std::string key = CalibrationKey(renderer, o.normalize, o.features);
  ASSERT_TRUE(ReadCalibrationFile(DefaultCalibrationFile(), *head_, key, &c, &found).ok());
  EXPECT_FALSE(found);
  // The options that do not change the measurement leave the key as it is.
  o = PhotoPipelineOptions();
  o.normalize.require_side = true;
  o.texture.size = 512;
  o.cameras.front_focal_35mm = 50;
  EXPECT_EQ(CalibrationKey(renderer, o.normalize, o.features), pipeline_->calibration_key());
  // The scan path's defaults (rangefit/range_fit.h: no profile detector, 45 degree corrections).
  o.normalize.roll_correction_degrees = 45;
  o.normalize.pitch_correction_degrees = 45;
  o.normalize.profile_detector = false;
  key = CalibrationKey(renderer, o.normalize, o.features);
  ASSERT_TRUE(ReadCalibrationFile(DefaultCalibrationFile(), *head_, key, &c, &found).ok());
  EXPECT_TRUE(found);
}

TEST_F(CalibrationFile, MissingAndBrokenFilesAreNamed) {
  testing::TempDir dir;
  const std::string key = pipeline_->calibration_key();
  PhotoCalibration c;
  bool found = true;
  Status s = ReadCalibrationFile(dir.path("none.json"), *head_, key, &c, &found);
  EXPECT_NE(s.message().find(dir.path("none.json") + ": cannot open"), std::string::npos)
      << s.message();
  std::ofstream(dir.path("broken.json")) << "{\"format\": ";
  s = ReadCalibrationFile(dir.path("broken.json"), *head_, key, &c, &found);
  EXPECT_NE(s.message().find(dir.path("broken.json") + ": malformed"), std::string::npos)
      << s.message();
  std::ofstream(dir.path("v1.json"))
      << R"({"format": "headclone detection calibration", "version": 1})";
  s = ReadCalibrationFile(dir.path("v1.json"), *head_, key, &c, &found);
  EXPECT_NE(s.message().find(": not a version 2 headclone detection calibration file"),
            std::string::npos)
      << s.message();
  EXPECT_FALSE(found);
  // Not finite: refused when written.
  c = pipeline_->calibration();
  c.yaw_bias_degrees = std::nan("");
  EXPECT_FALSE(WriteCalibrationFile(dir.path("nan.json"), *head_, {{key, c}}).ok());
}

}  // namespace
}  // namespace headclone
