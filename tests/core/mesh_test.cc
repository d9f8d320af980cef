#include "core/mesh.h"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "support/fixtures.h"

namespace headclone {
namespace {

double PolygonArea2D(const Eigen::MatrixXd& V, const std::vector<std::array<int, 3>>& tris,
                     const std::vector<int>& poly) {
  double area = 0;
  for (const auto& t : tris) {
    const Eigen::Vector3d a = V.row(poly[t[0]]), b = V.row(poly[t[1]]), c = V.row(poly[t[2]]);
    area += 0.5 * (b - a).cross(c - a).z();
  }
  return area;
}

TEST(Mesh, BoundingBoxEnclosesBox) {
  Mesh box = testing::MakeBox({-1, -2, -3}, {4, 5, 6});
  BoundingBox b = ComputeBoundingBox(box.V);
  EXPECT_EQ(b.min, Eigen::Vector3d(-1, -2, -3));
  EXPECT_EQ(b.max, Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(b.center(), Eigen::Vector3d(1.5, 1.5, 1.5));
}

TEST(Mesh, VertexNormalsOfASpherePointOutward) {
  Mesh s = testing::MakeUvSphere(10, 16, 24);
  Eigen::MatrixXd N = ComputeVertexNormals(s.V, s.F);
  for (int v = 0; v < s.V.rows(); ++v) {
    EXPECT_GT(N.row(v).dot(s.V.row(v).normalized()), 0.99) << "vertex " << v;
  }
}

TEST(Mesh, ConcavePolygonIsTriangulatedWithoutChangingItsArea) {
  // An L shape (area 3) with a reflex corner: a fan from vertex 0 would leave the polygon.
  Eigen::MatrixXd V(6, 3);
  V << 0, 0, 0, 2, 0, 0, 2, 1, 0, 1, 1, 0, 1, 2, 0, 0, 2, 0;
  std::vector<int> poly = {0, 1, 2, 3, 4, 5};
  auto tris = TriangulatePolygon(V, poly);
  ASSERT_EQ(tris.size(), 4u);
  EXPECT_NEAR(PolygonArea2D(V, tris, poly), 3.0, 1e-12);
  for (const auto& t : tris) {  // every triangle keeps the polygon's orientation
    const Eigen::Vector3d a = V.row(t[0]), b = V.row(t[1]), c = V.row(t[2]);
    EXPECT_GT((b - a).cross(c - a).z(), 0);
  }
}

TEST(Mesh, ValidationNamesIndexOutOfRangeAndNaN) {
  Mesh m = testing::MakeBox({0, 0, 0}, {1, 1, 1});
  EXPECT_TRUE(ValidateMesh(m, "box").ok());
  Mesh bad = m;
  bad.F(3, 1) = 8;
  Status s = ValidateMesh(bad, "box.obj");
  EXPECT_EQ(s.code(), StatusCode::kInputError);
  EXPECT_NE(s.message().find("box.obj"), std::string::npos);
  EXPECT_NE(s.message().find("out of range"), std::string::npos);
  bad = m;
  bad.V(5, 2) = std::numeric_limits<double>::quiet_NaN();
  s = ValidateMesh(bad, "box.obj");
  EXPECT_NE(s.message().find("vertex 5"), std::string::npos);
}

TEST(Mesh, AppendKeepsPartsMaterialsAndOffsetsIndices) {
  Mesh m = testing::MakeTwoPartTexturedMesh();
  ASSERT_EQ(m.parts.size(), 2u);
  EXPECT_EQ(m.parts[0].name, "skin");
  EXPECT_EQ(m.parts[1].name, "eye");
  EXPECT_EQ(m.parts[1].material, 1);
  const int skin_v = (12 - 1) * 16 + 2;
  EXPECT_EQ(m.num_vertices(), skin_v + (6 - 1) * 8 + 2);
  EXPECT_TRUE(m.has_uvs());
  for (int f = 0; f < m.num_faces(); ++f) {
    if (m.face_part[f] == 1) {
      EXPECT_GE(m.F.row(f).minCoeff(), skin_v);
    }
  }
  EXPECT_TRUE(ValidateMesh(m, "two-part").ok());
}

TEST(Mesh, MergePartsKeepsTheTexturedMaterial) {
  Mesh m = testing::MakeTwoPartTexturedMesh();
  std::swap(m.parts[0].material, m.parts[1].material);  // untextured material first
  MergeParts(&m);
  ASSERT_EQ(m.parts.size(), 1u);
  EXPECT_FALSE(m.materials[m.parts[0].material].texture.empty());
  EXPECT_EQ(m.face_part.maxCoeff(), 0);
}

}  // namespace
}  // namespace headclone
