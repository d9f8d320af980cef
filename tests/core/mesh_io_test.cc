#include "core/mesh_io.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "support/fixtures.h"

namespace headclone {
namespace {
namespace fs = std::filesystem;

// Every face corner must carry the same position and texture coordinate in both meshes.
void ExpectSameCorners(const Mesh& a, const Mesh& b, double tol) {
  ASSERT_EQ(a.num_faces(), b.num_faces());
  for (int f = 0; f < a.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_LE((a.V.row(a.F(f, k)) - b.V.row(b.F(f, k))).norm(), tol) << "face " << f;
      if (a.has_uvs()) {
        ASSERT_TRUE(b.has_uvs());
        ASSERT_LE((a.UV.row(a.FUV(f, k)) - b.UV.row(b.FUV(f, k))).norm(), 1e-6) << "face " << f;
      }
    }
  }
}

class RoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(RoundTrip, KeepsVerticesTrianglesUvsPartsAndTexture) {
  testing::TempDir dir;
  const Mesh mesh = testing::MakeTwoPartTexturedMesh();
  const std::string path = dir.path("mesh" + GetParam());
  ASSERT_TRUE(WriteMesh(path, mesh).ok());
  Mesh back;
  Status s = ReadMesh(path, &back);
  ASSERT_TRUE(s.ok()) << s.message();
  if (GetParam() == ".glb") {
    // glTF splits seam vertices; the corners are what must survive.
    EXPECT_GT(back.num_vertices(), mesh.num_vertices());
  } else {
    EXPECT_EQ(back.num_vertices(), mesh.num_vertices());
    EXPECT_LE((back.V - mesh.V).cwiseAbs().maxCoeff(), 1e-4);
  }
  ExpectSameCorners(mesh, back, 1e-4);
  ASSERT_EQ(back.parts.size(), 2u);
  EXPECT_EQ(back.parts[0].name, "skin");
  EXPECT_EQ(back.parts[1].name, "eye");
  EXPECT_EQ(back.PartFaceCount(0), mesh.PartFaceCount(0));
  ASSERT_GE(back.parts[0].material, 0);
  const Material& skin = back.materials[back.parts[0].material];
  if (GetParam() != ".iv") {  // Inventor files keep the look but not the material's name
    EXPECT_EQ(skin.name, "skin");
  }
  ASSERT_FALSE(skin.texture.empty());
  EXPECT_LE(testing::MaxAbsDifference(skin.texture, mesh.materials[0].texture), 0.51f / 255);
  ASSERT_GE(back.parts[1].material, 0);
  EXPECT_NEAR(back.materials[back.parts[1].material].base_color.z(), 0.9f, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(AllFormats, RoundTrip, ::testing::Values(".wrl", ".iv", ".obj", ".glb"),
                         [](const auto& info) { return info.param.substr(1); });

TEST(MeshIo, WritingIsDeterministic) {
  testing::TempDir a, b;
  const Mesh mesh = testing::MakeTwoPartTexturedMesh();
  for (const char* ext : {".wrl", ".iv", ".obj", ".glb"}) {
    const std::string name = std::string("m") + ext;
    ASSERT_TRUE(WriteMesh(a.path(name), mesh).ok());
    ASSERT_TRUE(WriteMesh(b.path(name), mesh).ok());
    EXPECT_TRUE(testing::ReadText(a.path(name)) == testing::ReadText(b.path(name))) << ext;
  }
}

TEST(MeshIo, GlbKeepsNamedMorphTargetsAndWeightAnimations) {
  testing::TempDir dir;
  Mesh mesh = testing::MakeUvSphere(10, 8, 12);
  testing::AddTestMorphAnimation(&mesh);
  const MorphTarget out = mesh.morph_targets[1];
  const MorphAnimation anim = mesh.animations[0];
  const std::string path = dir.path("m.glb");
  ASSERT_TRUE(WriteMesh(path, mesh).ok());
  Mesh back;
  ASSERT_TRUE(ReadMesh(path, &back).ok());
  ASSERT_EQ(back.morph_targets.size(), 2u);
  EXPECT_EQ(back.morph_targets[0].name, "raise");
  EXPECT_EQ(back.morph_targets[1].name, "inflate");
  // Check the deltas corner by corner (vertices were split at the seam).
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(back.morph_targets[0].dV(back.F(f, k), 1), 2.0, 1e-6);
      EXPECT_LE((back.morph_targets[1].dV.row(back.F(f, k)) - out.dV.row(mesh.F(f, k))).norm(),
                1e-5);
    }
  }
  ASSERT_EQ(back.animations.size(), 1u);
  EXPECT_EQ(back.animations[0].name, "clip");
  EXPECT_LE((back.animations[0].times - anim.times).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LE((back.animations[0].weights - anim.weights).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(MeshIo, GlbWithoutSeamsKeepsTheVertexCount) {
  testing::TempDir dir;
  Mesh quad = testing::MakeQuad(1.0);
  ASSERT_TRUE(WriteMesh(dir.path("q.glb"), quad).ok());
  Mesh back;
  ASSERT_TRUE(ReadMesh(dir.path("q.glb"), &back).ok());
  EXPECT_EQ(back.num_vertices(), 4);
  ExpectSameCorners(quad, back, 1e-6);
}

TEST(MeshIo, ObjKeepsVertexColours) {
  testing::TempDir dir;
  Mesh box = testing::MakeBox({0, 0, 0}, {1, 1, 1});
  box.C = Eigen::MatrixXf::Random(8, 3).cwiseAbs();
  ASSERT_TRUE(WriteMesh(dir.path("c.obj"), box).ok());
  Mesh back;
  ASSERT_TRUE(ReadMesh(dir.path("c.obj"), &back).ok());
  ASSERT_EQ(back.C.rows(), 8);
  EXPECT_LE((back.C - box.C).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(MeshIo, ObjErrorsNameTheLine) {
  testing::TempDir dir;
  Mesh m;
  const std::string p = dir.path("bad.obj");
  testing::WriteText(p, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
  Status s = ReadMesh(p, &m);
  EXPECT_EQ(s.code(), StatusCode::kInputError);
  EXPECT_NE(s.message().find("bad.obj:4"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("out of range"), std::string::npos);
  testing::WriteText(p, "v 0 0 0\nv nan 0 0\n");
  s = ReadMesh(p, &m);
  EXPECT_NE(s.message().find("bad.obj:2"), std::string::npos) << s.message();
  testing::WriteText(p, "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3\n");
  s = ReadMesh(p, &m);
  EXPECT_NE(s.message().find("bad.obj:5"), std::string::npos) << s.message();
  testing::WriteText(p, "");
  EXPECT_EQ(ReadMesh(p, &m).code(), StatusCode::kInputError);
}

TEST(MeshIo, ObjMissingTextureIsAnError) {
  testing::TempDir dir;
  testing::WriteText(dir.path("m.mtl"), "newmtl skin\nKd 1 1 1\nmap_Kd gone.png\n");
  testing::WriteText(dir.path("m.obj"),
                     "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl skin\nf 1 2 3\n");
  Mesh m;
  Status s = ReadMesh(dir.path("m.obj"), &m);
  EXPECT_EQ(s.code(), StatusCode::kInputError);
  EXPECT_NE(s.message().find("gone.png"), std::string::npos) << s.message();
  MeshReadOptions no_tex;
  no_tex.load_textures = false;
  EXPECT_TRUE(ReadMesh(dir.path("m.obj"), &m, no_tex).ok());
}

TEST(MeshIo, TruncatedOrGarbageGlbIsAnError) {
  testing::TempDir dir;
  ASSERT_TRUE(WriteMesh(dir.path("ok.glb"), testing::MakeTwoPartTexturedMesh()).ok());
  const std::string bytes = testing::ReadText(dir.path("ok.glb"));
  testing::WriteText(dir.path("cut.glb"), bytes.substr(0, bytes.size() * 2 / 3));
  Mesh m;
  Status s = ReadMesh(dir.path("cut.glb"), &m);
  EXPECT_EQ(s.code(), StatusCode::kInputError);
  EXPECT_NE(s.message().find("cut.glb"), std::string::npos);
  testing::WriteText(dir.path("junk.glb"), "glTF but not really");
  EXPECT_EQ(ReadMesh(dir.path("junk.glb"), &m).code(), StatusCode::kInputError);
}

TEST(MeshIo, UnknownExtensionsAreRefused) {
  testing::TempDir dir;
  Mesh m = testing::MakeBox({0, 0, 0}, {1, 1, 1});
  EXPECT_EQ(WriteMesh(dir.path("a.stl"), m).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ReadMesh(dir.path("a.stl"), &m).code(), StatusCode::kInputError);
  EXPECT_TRUE(fs::is_empty(dir.dir()));
}

TEST(MeshIo, FailedWriteLeavesNoFiles) {
  testing::TempDir dir;
  Mesh m = testing::MakeTwoPartTexturedMesh();
  m.F(0, 0) = 1'000'000;  // invalid mesh: nothing may be written
  for (const char* ext : {".wrl", ".iv", ".obj", ".glb"}) {
    EXPECT_FALSE(WriteMesh(dir.path(std::string("m") + ext), m).ok());
  }
  EXPECT_TRUE(fs::is_empty(dir.dir()));
  EXPECT_EQ(WriteMesh(dir.path("missing/m.obj"), testing::MakeTwoPartTexturedMesh()).code(),
            StatusCode::kOutputError);
  EXPECT_TRUE(fs::is_empty(dir.dir()));
}

TEST(MeshIo, TextureReferencesOutsideTheModelFolderAreRefused) {
  std::string r;
  EXPECT_TRUE(ResolveTextureReference("/data/scan.wrl", "tex/skin.jpg", &r).ok());
  EXPECT_EQ(r, "/data/tex/skin.jpg");
  for (const char* bad : {"/etc/passwd", "../secret.png", "tex/../../x.png", "http://host/a.png",
                          "file:///etc/passwd", "//host/share/a.png", "C:/a.png"}) {
    Status s = ResolveTextureReference("/data/scan.wrl", bad, &r);
    EXPECT_EQ(s.code(), StatusCode::kInputError) << bad;
    EXPECT_NE(s.message().find("scan.wrl"), std::string::npos);
  }
}

// ----------------------------------------------------------------- real data (../shared/data)

class SharedData : public ::testing::Test {
 protected:
  void SetUp() override {
    data_ = testing::SharedDataDir();
    if (data_.empty()) GTEST_SKIP() << "../shared/data is absent: real-scan checks skipped";
  }
  std::string Lps(const std::string& f) const { return data_ + "/scans/lee-perry-smith/" + f; }
  std::string data_;
};

TEST_F(SharedData, FrontScanHasTheDocumentedCounts) {
  Mesh m;
  Status s = ReadMesh(Lps("lps_front_scan.wrl"), &m);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(m.num_vertices(), 4742);
  EXPECT_EQ(m.num_faces(), 7581);
  EXPECT_TRUE(m.has_uvs());
  EXPECT_TRUE(m.has_texture());
}

TEST_F(SharedData, FullScanConvertedToGlbKeepsVerticesAndUvs) {
  testing::TempDir dir;
  Mesh m;
  ASSERT_TRUE(ReadMesh(Lps("lps_full_scan.wrl"), &m).ok());
  ASSERT_TRUE(WriteMesh(dir.path("full.glb"), m).ok());
  Mesh back;
  ASSERT_TRUE(ReadMesh(dir.path("full.glb"), &back).ok());
  EXPECT_EQ(back.num_vertices(), 9279);
  EXPECT_EQ(back.num_faces(), 17684);
  ASSERT_TRUE(back.has_uvs());
  ExpectSameCorners(m, back, 1e-5);
  EXPECT_TRUE(back.has_texture());
}

TEST_F(SharedData, ScanGlbReads) {
  Mesh m;
  ASSERT_TRUE(ReadMesh(Lps("LeePerrySmith.glb"), &m).ok());
  EXPECT_EQ(m.num_vertices(), 9279);
  EXPECT_EQ(m.num_faces(), 17684);
  EXPECT_TRUE(m.has_uvs());
}

}  // namespace
}  // namespace headclone
