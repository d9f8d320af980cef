#include "synth/turned_mesh.h"

#include <gtest/gtest.h>

namespace headclone {
namespace {

TEST(TurnedMesh, AQuarterTurnAboutXCarriesUpToOutOfTheFaceAndKeepsTheFaces) {
  Mesh m;
  m.V = (Eigen::MatrixXd(3, 3) << 0, 1, 0, 0, 0, 1, 1, 0, 0).finished();
  m.F = (Eigen::MatrixXi(1, 3) << 0, 1, 2).finished();
  const Mesh t = Turned(m, Eigen::Vector3d::UnitX(), 90);
  EXPECT_TRUE(t.V.row(0).isApprox(Eigen::RowVector3d(0, 0, 1), 1e-12));   // +y to +z
  EXPECT_TRUE(t.V.row(1).isApprox(Eigen::RowVector3d(0, -1, 0), 1e-12));  // +z to -y
  EXPECT_TRUE(t.V.row(2).isApprox(Eigen::RowVector3d(1, 0, 0), 1e-12));   // on the axis
  EXPECT_EQ(t.F, m.F);
}

}  // namespace
}  // namespace headclone
