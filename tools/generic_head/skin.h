#pragma once
// The grid of the skin surface: rows of constant height and columns of constant polar angle over
// the base surface (surface.h), a pole vertex at the top, the eye openings and the mouth line cut
// as slits along grid rows (the vertices inside a slit get a lower-side copy), the lids opened
// and laid onto the lid sphere, and the hairline snapped onto its curve.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <map>
#include <vector>

#include "head_math.h"

namespace headclone::head_builder {

struct Skin {
  std::vector<double> rows, cols;
  int R = 0, C = 0;
  std::vector<Eigen::Vector3d> V;   // all skin vertices
  std::vector<int> row_of, col_of;  // grid position of each vertex (-1 for the pole)
  std::vector<char> lower_copy;     // vertex is the lower-side copy of a slit vertex
  std::vector<int> grid;            // R*C -> vertex (upper / original)
  std::map<int, int> lower;         // grid index -> lower-side copy (slit interiors)
  int pole = -1;
  int eye_row = -1, mouth_row = -1;
  std::array<int, 2> eye_cols_l{}, mouth_cols{};  // corner columns (left eye; mouth left corner..)
  int Vid(int r, int c) const { return grid[r * C + c]; }
  int VidBelow(int r, int c) const {  // the vertex faces below row r use
    auto it = lower.find(r * C + c);
    return it == lower.end() ? Vid(r, c) : it->second;
  }
  int MirrorCol(int c) const {  // column at -theta
    const double t = cols[c];
    if (std::abs(t) < 1e-12 || std::abs(t - kPi) < 1e-12) return c;
    for (int k = 0; k < C; ++k)
      if (std::abs(cols[k] + t) < 1e-9) return k;
    return c;
  }
  int ColAt(double theta) const {
    int best = 0;
    for (int k = 1; k < C; ++k)
      if (std::abs(cols[k] - theta) < std::abs(cols[best] - theta)) best = k;
    return best;
  }
  int RowAt(double y) const {
    int best = 0;
    for (int k = 1; k < R; ++k)
      if (std::abs(rows[k] - y) < std::abs(rows[best] - y)) best = k;
    return best;
  }
};

/// The skin grid with its openings (deterministic).
Skin BuildSkin();

}  // namespace headclone::head_builder
