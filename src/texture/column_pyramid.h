#pragma once
// REDUCE and EXPAND (core/pyramid.h: Burt & Adelson, a = 0.4, reflect-101 borders) on a window
// of columns: the values are core/pyramid.h's, bit for bit, at the columns computed, and cost
// only those columns. The multiresolution mosaic (multiresolution_mosaic.cc) needs each side
// piece's pyramid only where that piece's region reaches. Internal to the texture module.

#include <vector>

#include "core/image.h"

namespace headclone::mosaic {

/// Inclusive column range [lo, hi] (empty when lo > hi).
struct Columns {
  int lo = 0, hi = -1;
  bool empty() const { return lo > hi; }
  int size() const { return empty() ? 0 : hi - lo + 1; }
  bool contains(int i) const { return i >= lo && i <= hi; }
  /// The smallest range holding both.
  Columns Hull(const Columns& o) const;
};

/// The columns `window` of an image `full_width` wide (all its rows): image.width is
/// window.size().
struct ColumnWindow {
  int full_width = 0;
  Columns window;
  Image image;
  /// Column x of the full image (window.contains(x)).
  const float* at(int x, int y) const {
    return &image.pixels[(static_cast<size_t>(y) * image.width + (x - window.lo)) * image.channels];
  }
};

/// The columns of a level n_in wide that REDUCE (reduce) or EXPAND (!reduce) reads to make the
/// columns `out` of a level n_out wide (reflected at the borders).
Columns SourceColumns(const Columns& out, bool reduce, int n_in, int n_out);

/// The columns of a level n_out wide whose REDUCE (reduce) or EXPAND (!reduce) reads a column
/// of `in` in a level n_in wide: where an image zero beyond `in` can be non-zero after it.
Columns ReachedColumns(const Columns& in, bool reduce, int n_in, int n_out);

/// The columns `out` of REDUCE of the full image `in` is a window of. `in` must hold every
/// column they read (SourceColumns), or, with zero_outside, the full image is zero beyond it.
ColumnWindow ReduceColumns(const ColumnWindow& in, const Columns& out, bool zero_outside = false);

/// The columns `out` of EXPAND of the full image `in` is a window of to width x height. `in` must
/// hold every column they read (SourceColumns).
ColumnWindow ExpandColumns(const ColumnWindow& in, int width, int height, const Columns& out);

}  // namespace headclone::mosaic
