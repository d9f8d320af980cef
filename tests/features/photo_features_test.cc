#include "features/photo_features.h"

#include <gtest/gtest.h>

namespace headclone {
namespace {

TEST(FeatureDetectionOptions, DefaultsPassTheirCheck) {
  EXPECT_TRUE(FeatureDetectionOptions().Check().ok());
}

TEST(FeatureDetectionOptions, TheContourSnakesKeepTheirShapeOnTheStrongEdgesQuantile) {
  const FeatureDetectionOptions o;
  EXPECT_TRUE(o.snake.keep_shape);
  EXPECT_EQ(o.snake.edge_quantile, 0.98);
  EXPECT_EQ(o.snake.max_offset, 0.0);
  EXPECT_EQ(o.snake.alpha, SnakeOptions().alpha);
}

TEST(FeatureDetectionOptions, ChecksRefuseABadSnakeAndAFixedPixelOffset) {
  FeatureDetectionOptions o;
  o.snake.gamma = 0;
  EXPECT_EQ(o.Check().code(), StatusCode::kInvalidArgument);
  o = FeatureDetectionOptions();
  o.snake.edge_quantile = 1.5;
  EXPECT_EQ(o.Check().code(), StatusCode::kInvalidArgument);
  o = FeatureDetectionOptions();
  o.snake.max_offset = 3;  // set per photo from snake_max_offset_mm
  EXPECT_EQ(o.Check().code(), StatusCode::kInvalidArgument);
  o = FeatureDetectionOptions();
  o.snake_max_offset_mm = 0;
  EXPECT_EQ(o.Check().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace headclone
