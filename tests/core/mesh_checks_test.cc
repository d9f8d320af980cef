#include "core/mesh_checks.h"

#include <gtest/gtest.h>

#include "support/fixtures.h"

namespace headclone {
namespace {

TEST(MeshChecks, ClosedBoxIsManifoldOrientedAndHasNoBoundary) {
  Mesh box = testing::MakeBox({0, 0, 0}, {2, 3, 4});
  TopologyReport r = AnalyzeTopology(box.F);
  EXPECT_TRUE(r.manifold());
  EXPECT_TRUE(r.oriented());
  EXPECT_TRUE(r.boundary_loops.empty());
  EXPECT_EQ(r.components, 1);
  EXPECT_NEAR(SignedVolume(box.V, box.F), 24.0, 1e-9);
}

TEST(MeshChecks, FlippedFaceAndMissingFaceAreFound) {
  Mesh box = testing::MakeBox({0, 0, 0}, {1, 1, 1});
  Eigen::MatrixXi F = box.F;
  std::swap(F(3, 1), F(3, 2));
  EXPECT_EQ(AnalyzeTopology(F).inconsistent_edges, 3);
  Eigen::MatrixXi open = box.F.topRows(11);
  TopologyReport r = AnalyzeTopology(open);
  ASSERT_EQ(r.boundary_loops.size(), 1u);
  EXPECT_EQ(r.boundary_loops[0].size(), 3u);
}

TEST(MeshChecks, EdgeSharedByThreeFacesIsNonManifold) {
  Eigen::MatrixXi F(3, 3);
  F << 0, 1, 2, 1, 0, 3, 0, 1, 4;
  EXPECT_EQ(AnalyzeTopology(F).non_manifold_edges, 1);
}

TEST(MeshChecks, InterpenetratingBoxesIntersectAndSeparateOnesDoNot) {
  Mesh a = testing::MakeBox({0, 0, 0}, {1, 1, 1});
  AppendMesh(testing::MakeBox({0.4, 0.3, 0.45}, {1.4, 1.3, 1.45}), &a);
  EXPECT_FALSE(FindSelfIntersections(a.V, a.F).empty());
  Mesh b = testing::MakeBox({0, 0, 0}, {1, 1, 1});
  AppendMesh(testing::MakeBox({2, 0, 0}, {3, 1, 1}), &b);
  EXPECT_TRUE(FindSelfIntersections(b.V, b.F).empty());
  EXPECT_TRUE(
      FindSelfIntersections(testing::MakeUvSphere(5, 20, 30).V, testing::MakeUvSphere(5, 20, 30).F)
          .empty());
}

}  // namespace
}  // namespace headclone
