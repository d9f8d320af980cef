#include "features/photo_features.h"

#include <gtest/gtest.h>

#include <utility>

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

TEST(PointSources, TheirNamesAreFeaturesJsonsAndReadBack) {
  const std::pair<PointSource, const char*> names[] = {
      {PointSource::kLandmark, "landmark"},     {PointSource::kLandmarkContour, "landmark_contour"},
      {PointSource::kSilhouette, "silhouette"}, {PointSource::kProfile, "profile"},
      {PointSource::kSnake, "snake"},           {PointSource::kWireframe, "wireframe"},
      {PointSource::kOperator, "operator"},     {PointSource::kSketch, "sketch"}};
  for (const auto& [source, name] : names) {
    EXPECT_STREQ(PointSourceName(source), name);
    PointSource read = PointSource::kNone;
    EXPECT_TRUE(ParsePointSource(name, &read)) << name;
    EXPECT_EQ(read, source) << name;
    EXPECT_EQ(OperatorSource(source),
              source == PointSource::kOperator || source == PointSource::kSketch);
  }
  EXPECT_STREQ(PointSourceName(PointSource::kNone), "");
  PointSource read = PointSource::kSnake;
  EXPECT_FALSE(ParsePointSource("", &read));
  EXPECT_FALSE(ParsePointSource("Snake", &read));
  EXPECT_EQ(read, PointSource::kSnake);  // left as it was
}

// A flat grey front photo, 1 mm a pixel, with every front point placed on a grid (as a wireframe
// prediction): enough for a contour snake to run.
struct SnakeScene {
  GenericHead head;
  NormalizedPhotos photos;
  DetectedFeatures features;
  SnakeScene() {
    EXPECT_TRUE(LoadGenericHead(DefaultGenericModelsFolder(), &head).ok());
    photos.front = Image(256, 256, 3, 0.5f);
    photos.front_frame.width = photos.front_frame.height = 256;
    features.points.assign(head.points.size(), {});
    for (size_t i = 0; i < head.points.size(); ++i) {
      ViewPoint& d = features.points[i].front;
      d.seen = true;
      d.px = {100.0 + 4 * (i % 16), 100.0 + 4 * ((i / 16) % 16)};
      d.source = PointSource::kWireframe;
    }
  }
};

TEST(ContourSnakes, ASnakeThatRunsReportsNoFailure) {
  SnakeScene scene;
  Status failure = Status::InvalidArgument("not set");
  EXPECT_TRUE(RefineContourWithSnake(scene.head, scene.photos, View::kFront, "brow_l",
                                     FeatureDetectionOptions(), &scene.features, &failure));
  EXPECT_TRUE(failure.ok()) << failure.message();
}

TEST(ContourSnakes, ASnakeThatFailsSaysWhy) {
  SnakeScene scene;
  for (Contour& c : scene.head.front.contours) {
    if (c.name != "brow_l") continue;
    c.nodes.resize(2);  // a closed snake needs 3 nodes
    c.closed = true;
  }
  Status failure;
  EXPECT_FALSE(RefineContourWithSnake(scene.head, scene.photos, View::kFront, "brow_l",
                                      FeatureDetectionOptions(), &scene.features, &failure));
  EXPECT_EQ(failure.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(failure.message().find("nodes"), std::string::npos) << failure.message();
  // A contour the snake does not apply to is no failure.
  EXPECT_FALSE(RefineContourWithSnake(scene.head, scene.photos, View::kFront, "no_such_contour",
                                      FeatureDetectionOptions(), &scene.features, &failure));
  EXPECT_TRUE(failure.ok());
}

}  // namespace
}  // namespace headclone
