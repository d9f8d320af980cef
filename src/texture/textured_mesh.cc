// The textured head: new texture coordinates for skin and hair (split where pieces meet), the
// generic ones for eyes and teeth, and one "skin" material with the mosaic for skin and hair.
#include <map>

#include "texture/mosaic.h"

namespace headclone::mosaic {
namespace {

// Drops materials no part uses any more (the generic skin and hair colours).
void DropUnusedMaterials(Mesh* m) {
  std::vector<int> remap(m->materials.size(), -1);
  std::vector<Material> kept;
  for (auto& part : m->parts) {
    if (part.material < 0) continue;
    if (remap[part.material] < 0) {
      remap[part.material] = static_cast<int>(kept.size());
      kept.push_back(std::move(m->materials[part.material]));
    }
    part.material = remap[part.material];
  }
  m->materials = std::move(kept);
}

}  // namespace

Mesh TexturedMesh(const Mesh& mesh, const std::vector<int>& textured_faces,
                  const MosaicLayout& layout, const Image& image) {
  const double s0 = layout.s0, s1 = layout.s1, t0 = layout.t0, t1 = layout.t1;
  Mesh m = mesh;
  std::vector<Eigen::Vector2d> uv;
  std::map<int, int> old_uv;  // generic UV row -> new row (eyes, teeth)
  Eigen::MatrixXi FUV(mesh.num_faces(), 3);
  std::vector<bool> textured(mesh.num_faces(), false);
  for (int f : textured_faces) textured[f] = true;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (textured[f]) continue;
    for (int j = 0; j < 3; ++j) {
      if (!mesh.has_uvs()) {
        FUV(f, j) = 0;
        continue;
      }
      const int o = mesh.FUV(f, j);
      auto [it, added] = old_uv.emplace(o, static_cast<int>(uv.size()));
      if (added) uv.emplace_back(mesh.UV(o, 0), mesh.UV(o, 1));
      FUV(f, j) = it->second;
    }
  }
  if (!mesh.has_uvs()) uv.emplace_back(0, 0);
  const int base = static_cast<int>(uv.size());
  for (const auto& q : layout.st)
    uv.emplace_back((q.x() - s0) / (s1 - s0), (q.y() - t0) / (t1 - t0));
  for (size_t k = 0; k < textured_faces.size(); ++k) {
    const int f = textured_faces[k];
    for (int j = 0; j < 3; ++j) FUV(f, j) = base + layout.uv_of[3 * mesh.F(f, j) + layout.piece[k]];
  }
  m.UV.resize(static_cast<int>(uv.size()), 2);
  for (size_t i = 0; i < uv.size(); ++i) m.UV.row(static_cast<int>(i)) = uv[i].transpose();
  m.FUV = FUV;
  Material skin;
  skin.name = "skin";
  skin.base_color = {1.f, 1.f, 1.f};
  skin.texture = image;
  skin.texture_name = "texture.jpg";
  const int mat = static_cast<int>(m.materials.size());
  m.materials.push_back(std::move(skin));
  for (const char* name : {"skin", "hair"})
    if (const int p = m.FindPart(name); p >= 0) m.parts[p].material = mat;
  DropUnusedMaterials(&m);
  return m;
}

}  // namespace headclone::mosaic
