#include "features/structured_snake.h"

#include <gtest/gtest.h>

#include <cmath>

namespace headclone {
namespace {

// A bright disk on a dark background with a soft (1.5 px) edge.
Image Disk(int size, double cx, double cy, double r) {
  Image img(size, size, 1);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double d = std::hypot(x + 0.5 - cx, y + 0.5 - cy) - r;
      img.at(x, y, 0) = static_cast<float>(0.1 + 0.8 / (1 + std::exp(d / 1.5)));
    }
  return img;
}

Snake Circle(int n, double cx, double cy, double r) {
  Snake s;
  s.closed = true;
  s.nodes.resize(n, 2);
  for (int i = 0; i < n; ++i)
    s.nodes.row(i) << cx + r * std::cos(2 * M_PI * i / n), cy + r * std::sin(2 * M_PI * i / n);
  return s;
}

double MeanRadius(const Snake& s, double cx, double cy) {
  double r = 0;
  for (int i = 0; i < s.nodes.rows(); ++i) r += std::hypot(s.nodes(i, 0) - cx, s.nodes(i, 1) - cy);
  return r / s.nodes.rows();
}

TEST(StructuredSnake, OptionDefaultsPassTheirCheck) { EXPECT_TRUE(SnakeOptions().Check().ok()); }

TEST(StructuredSnake, ClosedSnakeLocksOntoANearbyEdge) {
  const Image field = ComputeEdgeField(Disk(200, 100, 100, 40));
  for (double start : {37.0, 43.0}) {  // from inside and from outside
    Snake s = Circle(24, 100, 100, start);
    SnakeSummary summary;
    ASSERT_TRUE(RunSnake(field, SnakeOptions(), &s, &summary).ok());
    EXPECT_TRUE(summary.converged) << "from " << start;
    EXPECT_EQ(s.nodes.rows(), 24);
    EXPECT_NEAR(MeanRadius(s, 100, 100), 40.0, 1.0) << "from " << start;
  }
}

TEST(StructuredSnake, CoarseToFineWidensTheCaptureRange) {
  const Image disk = Disk(256, 128, 128, 50);
  Snake single = Circle(32, 128, 128, 62), multi = single;
  ASSERT_TRUE(RunSnake(ComputeEdgeField(disk), SnakeOptions(), &single).ok());
  SnakeSummary summary;
  ASSERT_TRUE(RunSnakeMultiresolution(disk, 3, SnakeOptions(), &multi, &summary).ok());
  EXPECT_NEAR(MeanRadius(multi, 128, 128), 50.0, 1.0);
  EXPECT_GT(std::abs(MeanRadius(single, 128, 128) - 50.0),
            std::abs(MeanRadius(multi, 128, 128) - 50.0));
}

TEST(StructuredSnake, OpenSnakeFindsAStepEdgeAndAnchorsHold) {
  // Dark above y = 100, bright below.
  Image img(200, 200, 1);
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x)
      img.at(x, y, 0) = static_cast<float>(0.2 + 0.6 / (1 + std::exp(-(y + 0.5 - 100) / 1.5)));
  Snake s;
  s.nodes.resize(9, 2);
  for (int i = 0; i < 9; ++i) s.nodes.row(i) << 40 + 15 * i, 97.0;
  s.anchored.assign(9, false);
  s.anchored[0] = true;
  s.nodes.row(8) << 160, 103.0;
  s.anchored[8] = true;
  const Eigen::MatrixX2d before = s.nodes;
  ASSERT_TRUE(RunSnake(ComputeEdgeField(img), SnakeOptions(), &s).ok());
  EXPECT_EQ(s.nodes.row(0), before.row(0));
  EXPECT_EQ(s.nodes.row(8), before.row(8));
  for (int i = 2; i < 7; ++i) EXPECT_NEAR(s.nodes(i, 1), 100.0, 1.0) << "node " << i;
  // Nodes move along the normal only: x stays near where it started (correspondence kept).
  for (int i = 1; i < 8; ++i) EXPECT_NEAR(s.nodes(i, 0), before(i, 0), 2.0) << "node " << i;
}

TEST(StructuredSnake, ColourBlendingSeparatesHairFromSkin) {
  Image rgb(4, 1, 3);
  const float hair[3] = {0.25f, 0.17f, 0.12f}, skin[3] = {0.86f, 0.68f, 0.57f};
  for (int c = 0; c < 3; ++c) {
    rgb.at(0, 0, c) = hair[c];
    rgb.at(1, 0, c) = skin[c];
  }
  const Image i = BlendColours(rgb, {0.5f, 0.3f, 0.2f}, 0.2f, 0.6f);
  EXPECT_NEAR(i.at(0, 0, 0), 0.0f, 0.05f);  // hair clamps to dark
  EXPECT_NEAR(i.at(1, 0, 0), 1.0f, 0.05f);  // skin clamps to bright
}

TEST(StructuredSnake, BadInputsAreRejected) {
  const Image field = ComputeEdgeField(Disk(32, 16, 16, 8));
  Snake s = Circle(2, 16, 16, 8);
  EXPECT_EQ(RunSnake(field, SnakeOptions(), &s).code(), StatusCode::kInvalidArgument);
  s = Circle(8, 16, 16, 8);
  s.anchored = {true};
  EXPECT_EQ(RunSnake(field, SnakeOptions(), &s).code(), StatusCode::kInvalidArgument);
  SnakeOptions bad;
  bad.gamma = 0;
  EXPECT_FALSE(bad.Check().ok());
}

}  // namespace
}  // namespace headclone
