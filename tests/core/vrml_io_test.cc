// VRML97 reading: the node types, nesting and error cases range scans bring.
#include <gtest/gtest.h>

#include "core/mesh_io.h"
#include "support/fixtures.h"

namespace headclone {
namespace {

const char* kQuadShape = R"(
      Shape {
        geometry IndexedFaceSet {
          coord Coordinate { point [ 0 0 0, 1 0 0, 1 1 0, 0 1 0 ] }
          coordIndex [ 0, 1, 2, 3, -1 ]
        }
      })";

Status ReadVrmlText(const testing::TempDir& dir, const std::string& body, Mesh* mesh,
                    const MeshReadOptions& options = {}) {
  const std::string path = dir.path("scan.wrl");
  testing::WriteText(path, "#VRML V2.0 utf8\n" + body);
  return ReadMesh(path, mesh, options);
}

TEST(VrmlIo, PolygonsOfAnySizeAreTriangulated) {
  testing::TempDir dir;
  Mesh m;
  Status s = ReadVrmlText(dir, R"(
    Shape { geometry IndexedFaceSet {
      coord Coordinate { point [ 0 0 0, 2 0 0, 2 1 0, 1 1 0, 1 2 0, 0 2 0, 5 5 5, 6 5 5, 5 6 5 ] }
      coordIndex [ 0, 1, 2, 3, 4, 5, -1, 6, 7, 8 ]
    } })",
                          &m);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(m.num_vertices(), 9);
  EXPECT_EQ(m.num_faces(), 4 + 1);  // hexagon (L shape) + final triangle without -1
}

TEST(VrmlIo, TransformsNestAndUseInstancesAreCopied) {
  testing::TempDir dir;
  Mesh m;
  Status s = ReadVrmlText(dir,
                          std::string(R"(
    Transform { translation 10 0 0 children [
      Transform { scale 2 2 2 children [ DEF Q )") +
                              (kQuadShape + 7) + R"( ] }
    ] }
    Transform { translation 0 0 -5 children [ USE Q ] })",
                          &m);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(m.num_vertices(), 8);
  EXPECT_EQ(m.num_faces(), 4);
  // First instance: scaled by 2 then moved by +10 in x.
  EXPECT_EQ(m.V.row(2), Eigen::RowVector3d(12, 2, 0));
  // Second instance: moved to z = -5.
  EXPECT_EQ(m.V.row(6), Eigen::RowVector3d(1, 1, -5));
  ASSERT_EQ(m.parts.size(), 2u);
  EXPECT_NE(m.parts[0].name, m.parts[1].name);
  MeshReadOptions merged;
  merged.merge_parts = true;
  ASSERT_TRUE(ReadMesh(dir.path("scan.wrl"), &m, merged).ok());
  EXPECT_EQ(m.parts.size(), 1u);
}

TEST(VrmlIo, TextureCoordinatesIndexedOrPerVertex) {
  testing::TempDir dir;
  ASSERT_TRUE(WriteImage(dir.path("skin.png"), testing::MakeChecker(8, 8, 2)).ok());
  Mesh m;
  Status s = ReadVrmlText(dir, R"(
    Shape {
      appearance Appearance { texture ImageTexture { url "skin.png" } }
      geometry IndexedFaceSet {
        coord Coordinate { point [ 0 0 0, 1 0 0, 1 1 0 ] }
        texCoord TextureCoordinate { point [ 0.5 0.5, 0 0, 1 0, 1 1 ] }
        coordIndex [ 0, 1, 2, -1 ]
        texCoordIndex [ 1, 2, 3, -1 ]
      } }
    Shape {
      geometry IndexedFaceSet {
        coord Coordinate { point [ 0 0 1, 1 0 1, 1 1 1 ] }
        texCoord TextureCoordinate { point [ 0.1 0.1, 0.2 0.2, 0.3 0.3 ] }
        coordIndex [ 2, 1, 0, -1 ]
      } })",
                          &m);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_TRUE(m.has_uvs());
  EXPECT_EQ(m.UV.row(m.FUV(0, 2)), Eigen::RowVector2d(1, 1));
  EXPECT_NEAR(m.UV(m.FUV(1, 0), 0), 0.3, 1e-6);  // per-vertex: corner 0 is vertex 2
  ASSERT_GE(m.parts[0].material, 0);
  EXPECT_EQ(m.materials[m.parts[0].material].texture.width, 8);
  EXPECT_EQ(m.materials[m.parts[0].material].texture_name, "skin.png");
}

TEST(VrmlIo, PointSetsAddVertices) {
  testing::TempDir dir;
  Mesh m;
  Status s = ReadVrmlText(dir, R"(
    Shape { geometry PointSet { coord Coordinate { point [ 0 0 0, 1 2 3 ] } } })",
                          &m);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(m.num_vertices(), 2);
  EXPECT_EQ(m.num_faces(), 0);
}

struct BadCase {
  std::string name, body, expect;
};
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class MalformedVrml : public ::testing::TestWithParam<BadCase> {};

TEST_P(MalformedVrml, IsReportedWithWhatIsWrong) {
  testing::TempDir dir;
  Mesh m;
  Status s = ReadVrmlText(dir, GetParam().body, &m);
  EXPECT_EQ(s.code(), StatusCode::kInputError);
  EXPECT_NE(s.message().find("scan.wrl"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find(GetParam().expect), std::string::npos) << s.message();
  EXPECT_EQ(m.num_vertices(), 0);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, MalformedVrml,
    ::testing::Values(
        BadCase{"Truncated",
                "Shape { geometry IndexedFaceSet {\n coord Coordinate { point [ 0 0 0, 1 0 0,\n",
                "line"},
        BadCase{"IndexOutOfRange", R"(Shape { geometry IndexedFaceSet {
          coord Coordinate { point [ 0 0 0, 1 0 0, 1 1 0 ] } coordIndex [ 0, 1, 7, -1 ] } })",
                "out of range"},
        BadCase{"NaNCoordinate", R"(Shape { geometry IndexedFaceSet {
          coord Coordinate { point [ 0 0 0, nan 0 0, 1 1 0 ] } coordIndex [ 0, 1, 2, -1 ] } })",
                ""},
        BadCase{"MismatchedIndexLists", R"(Shape { geometry IndexedFaceSet {
          coord Coordinate { point [ 0 0 0, 1 0 0, 1 1 0, 0 1 0 ] }
          texCoord TextureCoordinate { point [ 0 0, 1 0, 1 1 ] }
          coordIndex [ 0, 1, 2, -1, 0, 2, 3, -1 ] texCoordIndex [ 0, 1, 2, -1 ] } })",
                "mismatched"},
        BadCase{"MissingTexture", R"(Shape {
          appearance Appearance { texture ImageTexture { url "nothere.jpg" } }
          geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0, 1 0 0, 1 1 0 ] }
          coordIndex [ 0, 1, 2 ] } })",
                "nothere.jpg"},
        BadCase{"AbsoluteTexturePath", R"(Shape {
          appearance Appearance { texture ImageTexture { url "/etc/passwd" } }
          geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0, 1 0 0, 1 1 0 ] }
          coordIndex [ 0, 1, 2 ] } })",
                "absolute"},
        BadCase{"EscapingTexturePath", R"(Shape {
          appearance Appearance { texture ImageTexture { url "../../x.jpg" } }
          geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0, 1 0 0, 1 1 0 ] }
          coordIndex [ 0, 1, 2 ] } })",
                ".."},
        BadCase{"NetworkTexture", R"(Shape {
          appearance Appearance { texture ImageTexture { url "http://example.org/x.jpg" } }
          geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0, 1 0 0, 1 1 0 ] }
          coordIndex [ 0, 1, 2 ] } })",
                "URL"},
        BadCase{"NoGeometry", "WorldInfo { title \"empty\" }\n", "no IndexedFaceSet"}),
    [](const auto& info) { return info.param.name; });

TEST(VrmlIo, EmptyAndNonVrmlFilesAreReported) {
  testing::TempDir dir;
  Mesh m;
  testing::WriteText(dir.path("empty.wrl"), "");
  Status s = ReadMesh(dir.path("empty.wrl"), &m);
  EXPECT_EQ(s.code(), StatusCode::kInputError);
  EXPECT_NE(s.message().find("empty"), std::string::npos);
  testing::WriteText(dir.path("text.wrl"), "hello world\n");
  s = ReadMesh(dir.path("text.wrl"), &m);
  EXPECT_EQ(s.code(), StatusCode::kInputError);
  EXPECT_NE(s.message().find("text.wrl"), std::string::npos);
  EXPECT_EQ(ReadMesh(dir.path("missing.wrl"), &m).code(), StatusCode::kInputError);
}

}  // namespace
}  // namespace headclone
