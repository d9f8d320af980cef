#include "core/mesh_io.h"

#include <gtest/gtest.h>

#include <fstream>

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
  // glTF splits vertices at texture seams; the reader welds them again (same position, normal,
  // colour and morph offsets), so the mesh comes back with its own vertices.
  EXPECT_EQ(back.num_vertices(), mesh.num_vertices());
  EXPECT_LE((back.V - mesh.V).cwiseAbs().maxCoeff(), 1e-4);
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

TEST(MeshIo, SharedEncodingsWriteTheSameFilesEncodingEachTextureOnce) {
  testing::TempDir plain, shared;
  Mesh mesh = testing::MakeTwoPartTexturedMesh();
  mesh.materials[0].texture_name = "texture.jpg";
  MeshWriteOptions o;
  o.texture_names_from_materials = true;
  MeshWriteOptions with = o;
  TextureEncodings encodings;
  with.encodings = &encodings;
  for (const char* ext : {".glb", ".wrl", ".iv", ".obj"}) {
    const std::string name = std::string("m") + ext;
    ASSERT_TRUE(WriteMesh(plain.path(name), mesh, o).ok());
    ASSERT_TRUE(WriteMesh(shared.path(name), mesh, with).ok());
  }
  EXPECT_EQ(encodings.bytes.size(), 1u);  // one texture, one format: encoded once for four models
  EXPECT_EQ(encodings.files.size(), 1u);  // and its file beside the text models written once
  for (const char* name : {"m.glb", "m.wrl", "m.iv", "m.obj", "texture.jpg"})
    EXPECT_TRUE(testing::ReadText(plain.path(name)) == testing::ReadText(shared.path(name)))
        << name;
  // A changed image under the same name is encoded again, not taken from the cache.
  mesh.materials[0].texture.at(0, 0, 0) += 0.5f;
  ASSERT_TRUE(WriteMesh(shared.path("m2.obj"), mesh, with).ok());
  ASSERT_TRUE(WriteMesh(plain.path("m2.obj"), mesh, o).ok());
  EXPECT_EQ(encodings.bytes.size(), 2u);
  EXPECT_TRUE(testing::ReadText(plain.path("texture.jpg")) ==
              testing::ReadText(shared.path("texture.jpg")));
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
  // Its 9,279 glTF vertices, welded where they were split for texture seams: the scan's 8,844
  // distinct positions (the wrl copy keeps the 9,279 as they are).
  EXPECT_EQ(m.num_vertices(), 8844);
  EXPECT_EQ(m.num_faces(), 17684);
  EXPECT_TRUE(m.has_uvs());
}

}  // namespace
}  // namespace headclone

namespace headclone {
namespace {

TEST(Ply, AsciiWithColoursAndAQuadIsReadAndTriangulated) {
  testing::TempDir dir;
  testing::WriteText(dir.path("q.ply"),
                     "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 4\n"
                     "property float x\nproperty float y\nproperty float z\n"
                     "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                     "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                     "0 0 0 255 0 0\n1 0 0 0 255 0\n1 1 0 0 0 255\n0 1 0.5 255 255 255\n"
                     "4 0 1 2 3\n");
  Mesh m;
  Status s = ReadMesh(dir.path("q.ply"), &m);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.num_faces(), 2);
  EXPECT_DOUBLE_EQ(m.V(3, 2), 0.5);
  ASSERT_EQ(m.C.rows(), 4);
  EXPECT_FLOAT_EQ(m.C(1, 1), 1.f);
  EXPECT_FLOAT_EQ(m.C(1, 0), 0.f);
  EXPECT_EQ(m.F.row(1), Eigen::RowVector3i(0, 2, 3));
}

TEST(Ply, BinaryLittleEndianWithTextureCoordinatesAndTexture) {
  testing::TempDir dir;
  ASSERT_TRUE(WriteImage(dir.path("t.png"), Image(4, 4, 3, 0.5f)).ok());
  std::string bytes =
      "ply\nformat binary_little_endian 1.0\ncomment TextureFile t.png\nelement vertex 3\n"
      "property float x\nproperty float y\nproperty float z\nproperty float s\n"
      "property float t\nelement face 1\nproperty list uchar int vertex_indices\n"
      "element extra 1\nproperty double w\nend_header\n";
  auto put = [&](const void* p, size_t n) { bytes.append(static_cast<const char*>(p), n); };
  const float v[3][5] = {{0, 0, 0, 0, 0}, {2, 0, 0, 1, 0}, {0, 3, 0, 0, 1}};
  put(v, sizeof(v));
  const unsigned char three = 3;
  const int idx[3] = {0, 1, 2};
  put(&three, 1);
  put(idx, sizeof(idx));
  const double w = 7;
  put(&w, 8);
  {
    std::ofstream out(dir.path("b.ply"), std::ios::binary);
    out << bytes;
  }
  Mesh m;
  Status s = ReadMesh(dir.path("b.ply"), &m);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(m.num_faces(), 1);
  EXPECT_DOUBLE_EQ(m.V(2, 1), 3);
  ASSERT_TRUE(m.has_uvs());
  EXPECT_DOUBLE_EQ(m.UV(m.FUV(0, 1), 0), 1);
  ASSERT_EQ(m.materials.size(), 1u);
  EXPECT_EQ(m.materials[0].texture.width, 4);
  // Cut short: the reader says so instead of reading past the end.
  {
    std::ofstream out(dir.path("short.ply"), std::ios::binary);
    out << bytes.substr(0, bytes.size() - 10);
  }
  s = ReadMesh(dir.path("short.ply"), &m);
  EXPECT_EQ(s.code(), StatusCode::kInputError);
  EXPECT_NE(s.message().find("ends early"), std::string::npos) << s.message();
}

TEST(Ply, MalformedFilesNameTheFileAndTheProblem) {
  testing::TempDir dir;
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"notply.ply", "solid x\n"},
      {"range.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n"},
      {"nan.ply", head + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n"},
      {"word.ply", head + "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n"},
      {"format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n"},
      {"outside.ply",
       "ply\nformat ascii 1.0\ncomment TextureFile ../t.png\nelement vertex 3\n"
       "property float x\nproperty float y\nproperty float z\nproperty float u\n"
       "property float v\nelement face 1\nproperty list uchar int vertex_indices\n"
       "end_header\n0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n3 0 1 2\n"},
  };
  for (const auto& [name, text] : bad) {
    testing::WriteText(dir.path(name), text);
    Mesh m;
    const Status s = ReadMesh(dir.path(name), &m);
    EXPECT_EQ(s.code(), StatusCode::kInputError) << name;
    EXPECT_NE(s.message().find(name), std::string::npos) << s.message();
  }
}

}  // namespace
}  // namespace headclone
