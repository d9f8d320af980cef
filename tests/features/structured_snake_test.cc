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

TEST(StructuredSnake, KeepingTheShapeItDoesNotShrinkWhereThereIsNoEdge) {
  const Image flat(160, 160, 1, 0.5f);
  const Image field = ComputeEdgeField(flat);
  Snake plain = Circle(24, 80, 80, 40), kept = plain;
  SnakeOptions o;
  ASSERT_TRUE(RunSnake(field, o, &plain).ok());
  o.keep_shape = true;
  ASSERT_TRUE(RunSnake(field, o, &kept).ok());
  EXPECT_LT(MeanRadius(plain, 80, 80), 35.0);  // the membrane shrinks a free contour
  EXPECT_NEAR(MeanRadius(kept, 80, 80), 40.0, 1e-6);
  // With an edge nearby the shape-keeping snake still finds it.
  Snake near = Circle(24, 100, 100, 37);
  ASSERT_TRUE(RunSnake(ComputeEdgeField(Disk(200, 100, 100, 40)), o, &near).ok());
  EXPECT_NEAR(MeanRadius(near, 100, 100), 40.0, 1.0);
}

TEST(StructuredSnake, NodesStayWithinTheOffsetLimit) {
  Snake s = Circle(24, 128, 128, 56);
  SnakeOptions o;
  o.keep_shape = true;
  o.max_offset = 3;
  const Eigen::MatrixX2d start = s.nodes;
  ASSERT_TRUE(RunSnakeMultiresolution(Disk(256, 128, 128, 50), 3, o, &s).ok());
  EXPECT_LE((s.nodes - start).rowwise().norm().maxCoeff(), 3.0 + 1e-9);
  EXPECT_NEAR(MeanRadius(s, 128, 128), 53.0, 0.3);  // pulled toward the edge, held at 3 px
}

TEST(StructuredSnake, AQuantileKeepsAWeakEdgeBesideAStrongOne) {
  // A weak step (0.05) at x = 60 down the whole image, and a short strong one (0.8) at x = 140
  // over the top ten rows (a bit of silhouette in the corner of a crop).
  Image img(200, 100, 1);
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 200; ++x)
      img.at(x, y, 0) =
          static_cast<float>(0.05 / (1 + std::exp(-(x + 0.5 - 60) / 1.5)) +
                             (y < 10 ? 0.8 / (1 + std::exp(-(x + 0.5 - 140) / 1.5)) : 0.0));
  const Image by_max = ComputeEdgeField(img), by_quantile = ComputeEdgeField(img, 0.98);
  EXPECT_LT(by_max.at(60, 50, 0), 0.01f);
  EXPECT_GT(by_quantile.at(60, 50, 0), 0.5f);
  EXPECT_FLOAT_EQ(by_quantile.at(140, 5, 0), 1.0f);  // clamped
  SnakeOptions bad;
  bad.edge_quantile = 0;
  EXPECT_FALSE(bad.Check().ok());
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
