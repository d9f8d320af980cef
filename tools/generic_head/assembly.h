#pragma once
// The generic head's mesh assembled from its parts: the skin grid (skin.h) triangulated with its
// texture coordinates and split into the skin and hair parts along the hairline, the eyeballs and
// the tooth rows (parts.h), the materials with their textures (textures.h), and the mirror map
// that pairs every vertex with its reflection across x = 0.

#include <array>
#include <vector>

#include "core/mesh.h"
#include "skin.h"

namespace headclone::head_builder {

struct Assembly {
  Mesh mesh;
  Skin skin;
  int skin_vertices = 0;
  std::array<int, 2> eye_first{}, eye_count{};      // eyeball vertex ranges (left, right)
  std::array<int, 2> eye_front{};                   // front pole (pupil) of each eyeball
  std::array<int, 2> teeth_first{}, teeth_count{};  // upper, lower
  std::vector<int> mirror;                          // vertex -> mirror vertex
};

/// The whole head mesh (deterministic).
Assembly Assemble();

}  // namespace headclone::head_builder
