// Lengths in the files headclone writes: glTF and VRML97 in metres, Inventor through its Units
// node, read back as headclone's millimetres; files in millimetres from an older headclone read
// as they were written (docs/formats.md, "Units"). And the glb's sparse morph targets.
#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>

#include "core/generic_head.h"
#include "core/mesh_io.h"
#include "support/fixtures.h"

namespace headclone {
namespace {

// A .glb's JSON chunk, and the float triple at `element` of buffer view `view` in its BIN chunk.
struct Glb {
  explicit Glb(const std::string& path) : bytes(testing::ReadText(path)) {
    std::memcpy(&json_size, bytes.data() + 12, 4);
    json = nlohmann::json::parse(bytes.substr(20, json_size));
  }
  Eigen::Vector3d Vec3(int view, int element) const {
    const size_t bin = 20 + json_size + 8;
    const size_t at = bin + json["bufferViews"][view].value("byteOffset", 0) + element * 12;
    float v[3];
    std::memcpy(v, bytes.data() + at, 12);
    return Eigen::Vector3d(v[0], v[1], v[2]);
  }
  uint32_t Index(int view, int element, int component_type) const {
    const size_t at = 20 + json_size + 8 + json["bufferViews"][view].value("byteOffset", 0);
    if (component_type == 5123) {
      uint16_t u;
      std::memcpy(&u, bytes.data() + at + element * 2, 2);
      return u;
    }
    uint32_t u;
    std::memcpy(&u, bytes.data() + at + element * 4, 4);
    return u;
  }
  std::string bytes;
  uint32_t json_size = 0;
  nlohmann::json json;
};

Mesh GenericHeadMesh() {
  GenericHead head;
  EXPECT_TRUE(LoadGenericHead(DefaultGenericModelsFolder(), &head).ok());
  return head.mesh;
}

TEST(Units, GlbIsInMetresAtHumanSizeAndReadsBackInMillimetres) {
  testing::TempDir dir;
  const Mesh head = GenericHeadMesh();
  const BoundingBox box = ComputeBoundingBox(head.V);
  ASSERT_TRUE(WriteMesh(dir.path("head.glb"), head).ok());
  const Glb glb(dir.path("head.glb"));
  EXPECT_EQ(glb.json["asset"]["extras"]["unit"], "m");
  // Every primitive shares the POSITION accessor; its bounds are what three.js, Blender and
  // Unity size the head by.
  const nlohmann::json& pos =
      glb.json["accessors"]
              [glb.json["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<int>()];
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(pos["min"][c].get<double>(), box.min[c] / 1000, 1e-7);
    EXPECT_NEAR(pos["max"][c].get<double>(), box.max[c] / 1000, 1e-7);
  }
  const double height = pos["max"][1].get<double>() - pos["min"][1].get<double>();
  EXPECT_GT(height, 0.2);  // a head, in metres
  EXPECT_LT(height, 0.4);
  Mesh back;
  ASSERT_TRUE(ReadMesh(dir.path("head.glb"), &back).ok());
  ASSERT_EQ(back.num_vertices(), head.num_vertices());
  const BoundingBox back_box = ComputeBoundingBox(back.V);  // float precision, in mm
  EXPECT_LE((back_box.min - box.min).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LE((back_box.max - box.max).cwiseAbs().maxCoeff(), 1e-4);
}

// One triangle 100 mm (or 0.1 m) a side, with the given asset object.
std::string TriangleGlb(const nlohmann::json& asset, float side) {
  const float p[9] = {0, 0, 0, side, 0, 0, 0, side, 0};
  const nlohmann::json doc = {
      {"asset", asset},
      {"buffers", {{{"byteLength", 36}}}},
      {"bufferViews", {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}}}},
      {"accessors",
       {{{"bufferView", 0},
         {"componentType", 5126},
         {"count", 3},
         {"type", "VEC3"},
         {"min", {0, 0, 0}},
         {"max", {side, side, 0}}}}},
      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"scenes", {{{"nodes", {0}}}}},
      {"scene", 0}};
  return testing::MakeGlb(doc, std::string(reinterpret_cast<const char*>(p), sizeof(p)));
}

TEST(Units, GlbFromAnOlderHeadcloneIsInMillimetresAndEveryOtherInMetres) {
  testing::TempDir dir;
  auto side_mm = [&](const nlohmann::json& asset, float side) {
    testing::WriteText(dir.path("t.glb"), TriangleGlb(asset, side));
    Mesh m;
    EXPECT_TRUE(ReadMesh(dir.path("t.glb"), &m).ok());
    return m.V.col(0).maxCoeff();
  };
  // An older headclone wrote millimetres and no unit: read as written, to the bit.
  EXPECT_EQ(side_mm({{"version", "2.0"}, {"generator", "headclone"}}, 100.f), 100.0);
  // headclone now, Blender, or no generator at all: metres.
  EXPECT_NEAR(
      side_mm({{"version", "2.0"}, {"generator", "headclone"}, {"extras", {{"unit", "m"}}}}, 0.1f),
      100.0, 1e-5);
  EXPECT_NEAR(
      side_mm({{"version", "2.0"}, {"generator", "Khronos Blender glTF 2.0 exporter"}}, 0.1f),
      100.0, 1e-5);
  EXPECT_NEAR(side_mm({{"version", "2.0"}}, 0.1f), 100.0, 1e-5);
}

TEST(Units, GlbMorphTargetsAreSparseWithNormalDeltas) {
  testing::TempDir dir;
  Mesh mesh = testing::MakeUvSphere(10, 8, 12);
  // One vertex off the seam pushed out by 1 mm: its normal and its neighbours' change.
  const int v = 3 * 12 + 5;
  MorphTarget bump{"bump", Eigen::MatrixXd::Zero(mesh.V.rows(), 3)};
  bump.dV.row(v) = 0.1 * mesh.V.row(v);
  mesh.morph_targets = {bump};
  ASSERT_TRUE(WriteMesh(dir.path("bump.glb"), mesh).ok());
  const Glb glb(dir.path("bump.glb"));
  const nlohmann::json& prim = glb.json["meshes"][0]["primitives"][0];
  const nlohmann::json& pos = glb.json["accessors"][prim["targets"][0]["POSITION"].get<int>()];
  const nlohmann::json& nrm = glb.json["accessors"][prim["targets"][0]["NORMAL"].get<int>()];
  const int count = glb.json["accessors"][prim["attributes"]["POSITION"].get<int>()]["count"];
  for (const nlohmann::json* a : {&pos, &nrm}) {
    EXPECT_FALSE(a->contains("bufferView"));  // all zeros but the sparse elements
    EXPECT_EQ((*a)["count"], count);
  }
  ASSERT_EQ(pos["sparse"]["count"], 1);
  const Eigen::Vector3d d = glb.Vec3(pos["sparse"]["values"]["bufferView"], 0);
  EXPECT_LE((d - bump.dV.row(v).transpose() / 1000).norm(), 1e-9);  // metres
  // The normal deltas: the vertex and its ring, each the change of the computed normal.
  const int changed = nrm["sparse"]["count"];
  EXPECT_GE(changed, 5);
  EXPECT_LE(changed, 9);
  const Eigen::MatrixXd N0 = ComputeVertexNormals(mesh.V, mesh.F);
  const Eigen::MatrixXd N1 = ComputeVertexNormals(mesh.V + bump.dV, mesh.F);
  const int type = nrm["sparse"]["indices"]["componentType"];
  EXPECT_EQ(type, 5123);  // 16-bit indices for a small mesh
  const Eigen::MatrixXd dN = N1 - N0;
  for (int k = 0; k < changed; ++k) {
    // (glTF numbers its vertices in the order the faces reach them: found by value.)
    const Eigen::Vector3d dn = glb.Vec3(nrm["sparse"]["values"]["bufferView"], k);
    double closest = 1e9;
    for (int u = 0; u < mesh.num_vertices(); ++u)
      if (dN.row(u).norm() > 0) closest = std::min(closest, (dN.row(u).transpose() - dn).norm());
    EXPECT_LE(closest, 1e-6) << k;
    EXPECT_LT(glb.Index(nrm["sparse"]["indices"]["bufferView"], k, type),
              static_cast<uint32_t>(count));
  }
  Mesh back;
  ASSERT_TRUE(ReadMesh(dir.path("bump.glb"), &back).ok());
  ASSERT_EQ(back.morph_targets.size(), 1u);
  EXPECT_NEAR(back.morph_targets[0].dV.rowwise().norm().maxCoeff(), bump.dV.row(v).norm(), 1e-5);
  EXPECT_NEAR(back.morph_targets[0].dV.rowwise().norm().sum(), bump.dV.row(v).norm(), 1e-5);
}

// `text` with `marker` and, when given, the line that closes it removed.
std::string Without(std::string text, const std::string& marker, const std::string& close = "") {
  const size_t at = text.find(marker);
  EXPECT_NE(at, std::string::npos) << marker;
  text.erase(at, marker.size());
  if (!close.empty()) text.erase(text.rfind(close), close.size());
  return text;
}

TEST(Units, VrmlAndInventorAreMetresForViewersAndReadBackExactly) {
  testing::TempDir dir;
  const Mesh head = GenericHeadMesh();
  const BoundingBox box = ComputeBoundingBox(head.V);
  struct Case {
    const char* ext;
    std::string unit_node, close;
  };
  for (const Case& c :
       {Case{".wrl", "DEF HC_MILLIMETRES Transform {\n  scale 0.001 0.001 0.001\n  children [\n",
             "  ]\n}\n"},
        Case{".iv", "  DEF HC_MILLIMETRES Units { units MILLIMETERS }\n", ""}}) {
    const std::string path = dir.path(std::string("head") + c.ext);
    ASSERT_TRUE(WriteMesh(path, head).ok());
    const std::string text = testing::ReadText(path);
    Mesh back, other, plain;
    ASSERT_TRUE(ReadMesh(path, &back).ok());
    // What another program sees (Coin without headclone's reading of the unit node): metres.
    std::string renamed = text;
    renamed.replace(renamed.find("HC_MILLIMETRES"), 14, "SOME_UNIT_NODE");
    testing::WriteText(dir.path(std::string("other") + c.ext), renamed);
    ASSERT_TRUE(ReadMesh(dir.path(std::string("other") + c.ext), &other).ok());
    const BoundingBox seen = ComputeBoundingBox(other.V);
    EXPECT_LE((seen.min - box.min / 1000).cwiseAbs().maxCoeff(), 1e-6) << c.ext;
    EXPECT_LE((seen.max - box.max / 1000).cwiseAbs().maxCoeff(), 1e-6) << c.ext;
    // headclone reads the millimetres exactly as the file without the unit node (an older
    // headclone's file) reads.
    testing::WriteText(dir.path(std::string("plain") + c.ext), Without(text, c.unit_node, c.close));
    ASSERT_TRUE(ReadMesh(dir.path(std::string("plain") + c.ext), &plain).ok());
    EXPECT_TRUE(back.V == plain.V) << c.ext;
    EXPECT_LE((back.V - head.V).cwiseAbs().maxCoeff(), 1e-3) << c.ext;  // 7 digits in the text
  }
}

}  // namespace
}  // namespace headclone
