// REDUCE and EXPAND on windows of columns (texture/column_pyramid.h) against core/pyramid.h's
// whole-image ones: the same values bit for bit on every column computed.
#include "texture/column_pyramid.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "core/pyramid.h"

namespace headclone::mosaic {
namespace {

Image RandomImage(int w, int h, int ch, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  Image im(w, h, ch);
  for (float& v : im.pixels) v = u(rng);
  return im;
}

ColumnWindow Window(const Image& full, const Columns& cols) {
  ColumnWindow w{full.width, cols, Image(cols.size(), full.height, full.channels)};
  for (int y = 0; y < full.height; ++y)
    for (int x = cols.lo; x <= cols.hi; ++x)
      for (int c = 0; c < full.channels; ++c) w.image.at(x - cols.lo, y, c) = full.at(x, y, c);
  return w;
}

// Every computed column of `w` equals `full`'s, bit for bit.
void ExpectSameColumns(const ColumnWindow& w, const Image& full) {
  ASSERT_EQ(w.image.height, full.height);
  ASSERT_EQ(w.full_width, full.width);
  ASSERT_EQ(w.image.width, w.window.size());
  for (int y = 0; y < full.height; ++y)
    for (int x = w.window.lo; x <= w.window.hi; ++x)
      for (int c = 0; c < full.channels; ++c)
        ASSERT_EQ(
            std::memcmp(w.at(x, y) + c,
                        &full.pixels[(static_cast<size_t>(y) * full.width + x) * full.channels + c],
                        sizeof(float)),
            0)
            << x << " " << y << " " << c;
}

TEST(ColumnPyramidTest, WindowsEqualWholeImagePyramids) {
  for (const int ch : {1, 3}) {
    for (const int n : {37, 64, 101}) {
      const Image full = RandomImage(n, n - 5, ch, 7u * n + ch);
      const Image reduced = Reduce(full);
      const Image expanded = Expand(full, 2 * n - 1, 2 * (n - 5));
      for (const Columns out :
           {Columns{0, 3}, Columns{5, reduced.width / 2},
            Columns{reduced.width - 4, reduced.width - 1}, Columns{0, reduced.width - 1}}) {
        const Columns src = SourceColumns(out, true, n, reduced.width);
        ExpectSameColumns(ReduceColumns(Window(full, src), out), reduced);
      }
      for (const Columns out : {Columns{0, 2}, Columns{7, n}, Columns{2 * n - 6, 2 * n - 2}}) {
        const Columns src = SourceColumns(out, false, n, expanded.width);
        ExpectSameColumns(ExpandColumns(Window(full, src), expanded.width, expanded.height, out),
                          expanded);
      }
    }
  }
}

TEST(ColumnPyramidTest, ZeroBeyondTheWindowAsTheWholeImage) {
  // An image zero beyond columns 20..30: its REDUCE, from the window alone, on the columns it
  // reaches, and zero beyond them.
  Image full = RandomImage(64, 40, 1, 3);
  const Columns nonzero{20, 30};
  for (int y = 0; y < full.height; ++y)
    for (int x = 0; x < full.width; ++x)
      if (!nonzero.contains(x)) full.at(x, y, 0) = 0.f;
  const Image reduced = Reduce(full);
  const Columns reached = ReachedColumns(nonzero, true, full.width, reduced.width);
  EXPECT_EQ(reached.lo, 9);
  EXPECT_EQ(reached.hi, 16);
  ExpectSameColumns(ReduceColumns(Window(full, nonzero), reached, true), reduced);
  for (int y = 0; y < reduced.height; ++y)
    for (int x = 0; x < reduced.width; ++x)
      if (!reached.contains(x)) {
        EXPECT_EQ(reduced.at(x, y, 0), 0.f);
      }
}

}  // namespace
}  // namespace headclone::mosaic
