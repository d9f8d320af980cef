// Every .glb headclone writes must pass the Khronos glTF validator (tools/gltf_validator, installed
// by tools/run_tests.sh when npm is available; the test skips with a message otherwise).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/generic_head.h"
#include "core/mesh_io.h"
#include "support/fixtures.h"

namespace headclone {
namespace {
namespace fs = std::filesystem;

nlohmann::json Validate(const std::string& glb) {
  const std::string dir = std::string(HEADCLONE_SOURCE_DIR) + "/tools/gltf_validator";
  const std::string cmd = "node " + dir + "/validate.mjs " + glb + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  pclose(pipe);
  return nlohmann::json::parse(out, nullptr, false);
}

class GltfValidator : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::system("node --version > /dev/null 2>&1") != 0)
      GTEST_SKIP() << "node is not installed";
    if (!fs::exists(std::string(HEADCLONE_SOURCE_DIR) +
                    "/tools/gltf_validator/node_modules/gltf-validator")) {
      GTEST_SKIP() << "gltf-validator is not installed (cd tools/gltf_validator && npm ci)";
    }
  }
};

TEST_F(GltfValidator, TexturedMeshWithMorphTargetsAndAnimationHasNoErrors) {
  testing::TempDir dir;
  Mesh mesh = testing::MakeTwoPartTexturedMesh();
  testing::AddTestMorphAnimation(&mesh);
  ASSERT_TRUE(WriteMesh(dir.path("m.glb"), mesh).ok());
  const nlohmann::json r = Validate(dir.path("m.glb"));
  ASSERT_TRUE(r.is_object()) << "validator output is not JSON";
  EXPECT_EQ(r["errors"], 0) << r["messages"].dump(1);
}

TEST_F(GltfValidator, TheGenericHeadAsGlbHasNoErrors) {
  testing::TempDir dir;
  GenericHead head;
  ASSERT_TRUE(LoadGenericHead(DefaultGenericModelsFolder(), &head).ok());
  ASSERT_TRUE(WriteMesh(dir.path("generic.glb"), head.mesh).ok());
  const nlohmann::json r = Validate(dir.path("generic.glb"));
  ASSERT_TRUE(r.is_object());
  EXPECT_EQ(r["errors"], 0) << r["messages"].dump(1);
  EXPECT_EQ(r["warnings"], 0) << r["messages"].dump(1);
}

}  // namespace
}  // namespace headclone
