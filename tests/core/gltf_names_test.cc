// Names in the glb headclone writes: a mesh and a node per part, named as the part (what
// three.js, Blender and Unity show), read back as parts, older files with the parts in
// primitive extras still read; names that are not UTF-8 (an OBJ group in Latin-1) written as
// UTF-8 instead of failing.
#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>

#include "core/generic_head.h"
#include "core/mesh_io.h"
#include "support/fixtures.h"

namespace headclone {
namespace {

nlohmann::json GlbJson(const std::string& path) {
  const std::string bytes = testing::ReadText(path);
  uint32_t size = 0;
  std::memcpy(&size, bytes.data() + 12, 4);
  return nlohmann::json::parse(bytes.substr(20, size));
}

TEST(GltfNames, EachPartIsAMeshAndANodeNamedAsThePartUnderOneHeadNode) {
  GenericHead generic;
  ASSERT_TRUE(LoadGenericHead(DefaultGenericModelsFolder(), &generic).ok());
  Mesh head = generic.mesh;
  testing::AddTestMorphAnimation(&head);
  testing::TempDir dir;
  ASSERT_TRUE(WriteMesh(dir.path("head.glb"), head).ok());
  const nlohmann::json j = GlbJson(dir.path("head.glb"));
  ASSERT_EQ(j["scenes"][0]["nodes"], nlohmann::json::array({0}));
  const nlohmann::json& root = j["nodes"][0];
  EXPECT_EQ(root["name"], "head");
  EXPECT_FALSE(root.contains("mesh"));
  ASSERT_EQ(root["children"].size(), head.parts.size());
  for (size_t p = 0; p < head.parts.size(); ++p) {
    const nlohmann::json& node = j["nodes"][root["children"][p].get<int>()];
    const nlohmann::json& mesh = j["meshes"][node["mesh"].get<int>()];
    EXPECT_EQ(node["name"], head.parts[p].name);
    EXPECT_EQ(mesh["name"], head.parts[p].name);
    ASSERT_EQ(mesh["primitives"].size(), 1u);
    // Every part mesh has every target, named alike.
    EXPECT_EQ(mesh["extras"]["targetNames"], nlohmann::json::array({"raise", "inflate"}));
    EXPECT_EQ(mesh["primitives"][0]["targets"].size(), 2u);
  }
  // The clip drives every part node's weights through one sampler.
  ASSERT_EQ(j["animations"].size(), 1u);
  EXPECT_EQ(j["animations"][0]["channels"].size(), head.parts.size());
  EXPECT_EQ(j["animations"][0]["samplers"].size(), 1u);

  Mesh back;
  ASSERT_TRUE(ReadMesh(dir.path("head.glb"), &back).ok());
  ASSERT_EQ(back.num_vertices(), head.num_vertices());  // the parts share their vertices
  EXPECT_EQ(back.num_faces(), head.num_faces());
  ASSERT_EQ(back.parts.size(), head.parts.size());
  for (size_t p = 0; p < head.parts.size(); ++p) {
    EXPECT_EQ(back.parts[p].name, head.parts[p].name);
    EXPECT_EQ(back.PartFaceCount(static_cast<int>(p)), head.PartFaceCount(static_cast<int>(p)));
  }
  ASSERT_EQ(back.morph_targets.size(), 2u);
  EXPECT_EQ(back.morph_targets[1].name, "inflate");
  ASSERT_EQ(back.animations.size(), 1u);
}

TEST(GltfNames, AFileWithThePartsInPrimitiveExtrasStillReadsItsParts) {
  // The layout headclone wrote before part meshes: one mesh "head", a primitive per part, the
  // part's name in the primitive's extras.
  const float p[12] = {0, 0, 0, 0.1f, 0, 0, 0, 0.1f, 0, 0.1f, 0.1f, 0};
  const uint16_t idx[6] = {0, 1, 2, 1, 3, 2};
  std::string bin(reinterpret_cast<const char*>(p), sizeof(p));
  bin.append(reinterpret_cast<const char*>(idx), sizeof(idx));
  auto prim = [](int indices, const char* part) {
    return nlohmann::json{
        {"attributes", {{"POSITION", 0}}}, {"indices", indices}, {"extras", {{"part", part}}}};
  };
  const nlohmann::json doc = {
      {"asset", {{"version", "2.0"}, {"generator", "headclone"}, {"extras", {{"unit", "m"}}}}},
      {"buffers", {{{"byteLength", bin.size()}}}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 48}},
        {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 6}},
        {{"buffer", 0}, {"byteOffset", 54}, {"byteLength", 6}}}},
      {"accessors",
       {{{"bufferView", 0},
         {"componentType", 5126},
         {"count", 4},
         {"type", "VEC3"},
         {"min", {0, 0, 0}},
         {"max", {0.1, 0.1, 0}}},
        {{"bufferView", 1}, {"componentType", 5123}, {"count", 3}, {"type", "SCALAR"}},
        {{"bufferView", 2}, {"componentType", 5123}, {"count", 3}, {"type", "SCALAR"}}}},
      {"meshes", {{{"name", "head"}, {"primitives", {prim(1, "skin"), prim(2, "hair")}}}}},
      {"nodes", {{{"mesh", 0}, {"name", "head"}}}},
      {"scenes", {{{"nodes", {0}}}}},
      {"scene", 0}};
  testing::TempDir dir;
  testing::WriteText(dir.path("old.glb"), testing::MakeGlb(doc, bin));
  Mesh m;
  ASSERT_TRUE(ReadMesh(dir.path("old.glb"), &m).ok());
  EXPECT_EQ(m.num_vertices(), 4);
  ASSERT_EQ(m.parts.size(), 2u);
  EXPECT_EQ(m.parts[0].name, "skin");
  EXPECT_EQ(m.parts[1].name, "hair");
}

TEST(GltfNames, ALatin1PartNameFromAnObjIsWrittenAsUtf8) {
  testing::TempDir dir;
  // "Gesicht" + a-umlaut in Latin-1 (0xE4), then a valid UTF-8 o-umlaut (0xC3 0xB6), and a stray
  // continuation byte (0x80, not valid alone).
  testing::WriteText(dir.path("latin1.obj"),
                     "v 0 0 0\nv 10 0 0\nv 0 10 0\ng Gesicht\xE4_\xC3\xB6_\x80\nf 1 2 3\n");
  Mesh m;
  ASSERT_TRUE(ReadMesh(dir.path("latin1.obj"), &m).ok());
  ASSERT_EQ(m.parts.size(), 1u);
  const Status s = WriteMesh(dir.path("latin1.glb"), m);
  ASSERT_TRUE(s.ok()) << s.message();
  Mesh back;
  ASSERT_TRUE(ReadMesh(dir.path("latin1.glb"), &back).ok());
  ASSERT_EQ(back.parts.size(), 1u);
  EXPECT_EQ(back.parts[0].name, "Gesicht\xC3\xA4_\xC3\xB6_\xC2\x80");
}

}  // namespace
}  // namespace headclone
