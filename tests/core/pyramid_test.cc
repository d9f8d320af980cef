#include "core/pyramid.h"

#include <gtest/gtest.h>

#include <cmath>

#include "support/fixtures.h"

namespace headclone {
namespace {

Image Smooth(int w, int h) {
  Image img(w, h, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      img.at(x, y, 0) = 0.5f + 0.3f * std::sin(x / 17.0f) * std::cos(y / 23.0f) + 0.001f * x;
  return img;
}

TEST(Pyramid, PaperKernelSumsToOneWithEqualContribution) {
  const auto k = PyramidKernel(0.4);
  EXPECT_FLOAT_EQ(k[0], 0.05f);
  EXPECT_FLOAT_EQ(k[1], 0.25f);
  EXPECT_FLOAT_EQ(k[2], 0.4f);
  EXPECT_NEAR(k[0] + k[1] + k[2] + k[3] + k[4], 1.0f, 1e-7);
  EXPECT_NEAR(k[0] + k[2] + k[4], 0.5f, 1e-7);  // even taps
  EXPECT_NEAR(k[1] + k[3], 0.5f, 1e-7);         // odd taps
}

TEST(Pyramid, ReduceThenExpandOfASmoothImageIsNearlyTheIdentity) {
  for (auto [w, h] : {std::pair{128, 96}, std::pair{127, 95}, std::pair{65, 33}}) {
    const Image img = Smooth(w, h);
    const Image r = Reduce(img);
    EXPECT_EQ(r.width, (w + 1) / 2);
    EXPECT_EQ(r.height, (h + 1) / 2);
    const Image e = Expand(r, w, h);
    ASSERT_EQ(e.width, w);
    ASSERT_EQ(e.height, h);
    // Inside, only the kernel's slight low-pass shows; at the borders reflect-101 folds the
    // image's slope back, which the low-pass then rounds a little more.
    float inner = 0, border = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const float d = std::abs(img.at(x, y, 0) - e.at(x, y, 0));
        const bool in = x >= 4 && y >= 4 && x < w - 4 && y < h - 4;
        (in ? inner : border) = std::max(in ? inner : border, d);
      }
    EXPECT_LT(inner, 0.004f) << w << "x" << h;
    EXPECT_LT(border, 0.03f) << w << "x" << h;
  }
}

TEST(Pyramid, ConstantImagesStayConstantAtEveryLevelAndBorder) {
  Image c(37, 21, 3, 0.7f);
  for (const Image& g : GaussianPyramid(c, 5)) {
    for (float v : g.pixels) EXPECT_NEAR(v, 0.7f, 1e-5);
  }
  const Image e = Expand(Reduce(c), 37, 21);
  for (float v : e.pixels) EXPECT_NEAR(v, 0.7f, 1e-5);
}

TEST(Pyramid, LaplacianCollapsesBackExactly) {
  const Image img = testing::MakeChecker(101, 77, 7);
  const auto l = LaplacianPyramid(img, 5);
  ASSERT_EQ(l.size(), 5u);
  EXPECT_EQ(l[4].width, 7);  // 101 -> 51 -> 26 -> 13 -> 7
  EXPECT_LT(testing::MaxAbsDifference(CollapseLaplacian(l), img), 1e-5f);
}

TEST(Pyramid, StopsAtOnePixel) {
  const auto g = GaussianPyramid(Image(4, 3, 1, 0.2f), 10);
  EXPECT_EQ(g.back().width, 1);
  EXPECT_EQ(g.back().height, 1);
  EXPECT_EQ(g.size(), 3u);
}

}  // namespace
}  // namespace headclone
