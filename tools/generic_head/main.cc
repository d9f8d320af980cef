// make_generic_head: writes headclone's generic animatable head into generic_models/.
//
// The head is built from numbers, not from any scan: horizontal cross-sections (a polar
// superellipse per height, lofted from midline profile curves, as the sketch-based seeds build
// surfaces from profiles and sections) carry the skull, face, jaw and neck (surface.h); local
// relief adds the brow ridge, eye sockets, nose, lips, cheeks, chin and ears (relief.h); the eye
// openings and the mouth line are slits cut along grid rows (skin.h). The eyeballs and teeth
// (parts.h) with their textures (textures.h) join the skin in one mesh (assembly.h); the feature
// points (feature_points.h), wireframes (wireframes.h) and the animation structure
// (animation.h) are bound to its vertices. Landmark heights, depths and widths are adult means
// from anthropometry (anthropometry.h; docs/generic_head.md cites them). Everything is
// deterministic: running the tool twice writes the same bytes.
//
// Usage: make_generic_head OUTPUT_FOLDER

#include <cstdio>
#include <filesystem>
#include <string>

#include "animation.h"
#include "assembly.h"
#include "core/generic_head.h"
#include "core/mesh_io.h"
#include "feature_points.h"
#include "wireframes.h"

int main(int argc, char** argv) {
  using namespace headclone;
  using namespace headclone::head_builder;
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_generic_head OUTPUT_FOLDER\n");
    return 2;
  }
  const std::string out = argv[1];
  std::filesystem::create_directories(out);
  const Assembly a = Assemble();
  GenericHead head;
  head.mesh = a.mesh;
  head.points = BuildFeaturePoints(a);
  BuildWireframes(&head);
  BuildFapu(&head);
  BuildMpas(a, &head);
  BuildFapMappings(&head);
  MeshWriteOptions wo;
  wo.generator = "headclone make_generic_head (generated; do not edit by hand)";
  Status s = WriteMesh((std::filesystem::path(out) / kGenericMeshFile).string(), a.mesh, wo);
  if (s.ok()) s = WriteGenericHeadTables(out, head);
  if (!s.ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    return 5;
  }
  std::printf("generic head: %d vertices (%d skin), %d triangles, %zu feature points, %zu MPAs\n",
              a.mesh.num_vertices(), a.skin_vertices, a.mesh.num_faces(), head.points.size(),
              head.mpas.size());
  return 0;
}
