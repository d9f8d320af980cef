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

class GltfValidator : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const std::string why = testing::GltfValidatorMissing(); !why.empty()) GTEST_SKIP() << why;
  }
};

TEST_F(GltfValidator, TexturedMeshWithMorphTargetsAndAnimationHasNoErrors) {
  testing::TempDir dir;
  Mesh mesh = testing::MakeTwoPartTexturedMesh();
  testing::AddTestMorphAnimation(&mesh);
  ASSERT_TRUE(WriteMesh(dir.path("m.glb"), mesh).ok());
  const nlohmann::json r = testing::ValidateGlb(dir.path("m.glb"));
  ASSERT_TRUE(r.is_object()) << "validator output is not JSON";
  EXPECT_EQ(r["errors"], 0) << r["messages"].dump(1);
}

TEST_F(GltfValidator, TheGenericHeadAsGlbHasNoErrors) {
  testing::TempDir dir;
  GenericHead head;
  ASSERT_TRUE(LoadGenericHead(DefaultGenericModelsFolder(), &head).ok());
  ASSERT_TRUE(WriteMesh(dir.path("generic.glb"), head.mesh).ok());
  const nlohmann::json r = testing::ValidateGlb(dir.path("generic.glb"));
  ASSERT_TRUE(r.is_object());
  EXPECT_EQ(r["errors"], 0) << r["messages"].dump(1);
  EXPECT_EQ(r["warnings"], 0) << r["messages"].dump(1);
}

}  // namespace
}  // namespace headclone
