#include "deform/dirichlet_ffd.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <vector>

#include "core/generic_head.h"
#include "deform/restore_parts.h"
#include "support/fixtures.h"

namespace headclone {
namespace {

Eigen::MatrixXd RandomPoints(int n, double scale, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::MatrixXd P(n, 3);
  for (int i = 0; i < n; ++i) P.row(i) << u(rng), u(rng), u(rng);
  return P;
}

TEST(DirichletFfd, OptionDefaultsPassTheirCheck) {
  EXPECT_TRUE(DirichletFfdOptions().Check().ok());
}

TEST(DirichletFfd, WeightsAreAPartitionOfUnity) {
  const Eigen::MatrixXd C = RandomPoints(40, 50, 1), P = RandomPoints(500, 60, 2);
  DirichletFfd ffd;
  DirichletFfdSummary summary;
  ASSERT_TRUE(DirichletFfd::Precompute(C, P, {}, DirichletFfdOptions(), &ffd, &summary).ok());
  EXPECT_EQ(summary.points, 500);
  EXPECT_GT(summary.mean_neighbours, 4);
  const auto& W = ffd.weights();
  for (int i = 0; i < W.rows(); ++i) {
    double sum = 0;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(W, i); it; ++it) {
      EXPECT_GE(it.value(), -1e-12);
      sum += it.value();
    }
    EXPECT_NEAR(sum, 1.0, 1e-9);
  }
  EXPECT_LE((ffd.Apply(Eigen::MatrixXd::Zero(40, 3)) - P).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(DirichletFfd, AffineMotionOfAllNodesIsReproducedExactly) {
  // Sibson coordinates have linear precision: sum_j w_j c_j = p.
  const Eigen::MatrixXd C = RandomPoints(60, 50, 3), P = RandomPoints(300, 45, 4);
  DirichletFfdOptions options;
  options.jitter = 0;  // random points are in general position already
  DirichletFfd ffd;
  ASSERT_TRUE(DirichletFfd::Precompute(C, P, {}, options, &ffd).ok());
  Eigen::Matrix3d A;
  A << 1.1, 0.05, 0, -0.02, 0.95, 0.1, 0.03, 0, 1.2;
  const Eigen::RowVector3d t(3, -2, 7);
  auto motion = [&](const Eigen::MatrixXd& X) -> Eigen::MatrixXd {
    return ((X * A.transpose()).rowwise() + t) - X;
  };
  const Eigen::MatrixXd box_d = motion(ffd.box_points());
  const Eigen::MatrixXd moved = ffd.Apply(motion(C), &box_d);
  EXPECT_LE((moved - (P + motion(P))).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(DirichletFfd, WeightsAreTheSameWhereverTheHeapPutsTheTriangulation) {
  // The generic head's own controls and vertices (symmetric: many cospherical points).
  GenericHead head;
  ASSERT_TRUE(LoadGenericHead(DefaultGenericModelsFolder(), &head).ok());
  Eigen::MatrixXd C(head.points.size(), 3);
  for (size_t i = 0; i < head.points.size(); ++i)
    C.row(static_cast<int>(i)) = head.PointPosition(static_cast<int>(i)).transpose();
  const Eigen::MatrixXd& P = head.mesh.V;
  DirichletFfd first, second;
  ASSERT_TRUE(DirichletFfd::Precompute(C, P, {}, DirichletFfdOptions(), &first).ok());
  // Holes of many sizes in the heap: the second triangulation's cells land elsewhere, in another
  // order of addresses.
  std::vector<std::vector<char>> blocks;
  for (int k = 0; k < 4000; ++k) blocks.emplace_back(48 + (k * 7919) % 3000, 'x');
  for (size_t k = 0; k < blocks.size(); k += 2) std::vector<char>().swap(blocks[k]);
  ASSERT_TRUE(DirichletFfd::Precompute(C, P, {}, DirichletFfdOptions(), &second).ok());
  const auto& a = first.weights();
  const auto& b = second.weights();
  ASSERT_EQ(a.nonZeros(), b.nonZeros());
  int differing = 0;
  for (int k = 0; k < a.nonZeros(); ++k)
    differing += a.valuePtr()[k] != b.valuePtr()[k] || a.innerIndexPtr()[k] != b.innerIndexPtr()[k];
  EXPECT_EQ(differing, 0) << "of " << a.nonZeros() << " weights";
}

TEST(DirichletFfd, BoundPointsFollowTheirControlExactly) {
  const Eigen::MatrixXd C = RandomPoints(30, 50, 5);
  Eigen::MatrixXd P(32, 3);
  P.topRows(30) = C;
  P.bottomRows(2) = RandomPoints(2, 40, 6);
  std::vector<int> bound(32, -1);
  for (int i = 0; i < 30; ++i) bound[i] = i;
  DirichletFfd ffd;
  DirichletFfdSummary summary;
  ASSERT_TRUE(DirichletFfd::Precompute(C, P, bound, DirichletFfdOptions(), &ffd, &summary).ok());
  EXPECT_EQ(summary.bound_points, 30);
  const Eigen::MatrixXd d = RandomPoints(30, 5, 7);
  const Eigen::MatrixXd moved = ffd.Apply(d);
  EXPECT_LE((moved.topRows(30) - (C + d)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(DirichletFfd, MovingOneControlIsLocal) {
  // A regular grid of controls; displace the centre one.
  Eigen::MatrixXd C(125, 3);
  for (int i = 0; i < 125; ++i) C.row(i) << (i % 5) * 10.0, ((i / 5) % 5) * 10.0, (i / 25) * 10.0;
  const Eigen::MatrixXd P = (RandomPoints(2000, 20, 8).array() + 20.0).matrix();
  // The grid's centre control sits exactly on the box lattice's centre: leave that one out.
  DirichletFfdOptions options;
  options.box_centre = false;
  DirichletFfd ffd;
  ASSERT_TRUE(DirichletFfd::Precompute(C, P, {}, options, &ffd).ok());
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(125, 3);
  const int centre = 62;  // (20, 20, 20)
  d(centre, 1) = 5.0;
  const Eigen::MatrixXd moved = ffd.Apply(d);
  for (int i = 0; i < P.rows(); ++i) {
    const double dist = (P.row(i) - C.row(centre)).norm();
    const double motion = (moved.row(i) - P.row(i)).norm();
    EXPECT_LE(motion, 5.0 + 1e-9);
    if (dist > 25.0) {
      EXPECT_LT(motion, 1e-9) << "point " << i << " at " << dist;
    }
  }
  // Right next to the control the point moves almost with it.
  DirichletFfd near;
  ASSERT_TRUE(DirichletFfd::Precompute(C, C.row(centre) + Eigen::RowVector3d(0.5, 0.3, 0.2), {},
                                       options, &near)
                  .ok());
  EXPECT_GT(near.Apply(d)(0, 1) - C(centre, 1), 3.5);
}

TEST(DirichletFfd, BadControlSetsAreRejected) {
  DirichletFfd ffd;
  EXPECT_EQ(DirichletFfd::Precompute(RandomPoints(3, 1, 9), RandomPoints(5, 1, 10), {},
                                     DirichletFfdOptions(), &ffd)
                .code(),
            StatusCode::kInvalidArgument);
  Eigen::MatrixXd C = RandomPoints(10, 10, 11);
  C.row(3) = C.row(7);
  DirichletFfdOptions exact;
  exact.jitter = 0;
  Status s = DirichletFfd::Precompute(C, RandomPoints(5, 5, 12), {}, exact, &ffd);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("coincide"), std::string::npos);
  // Jitter separates the duplicates (symmetric heads put many controls on common planes).
  EXPECT_TRUE(
      DirichletFfd::Precompute(C, RandomPoints(5, 5, 12), {}, DirichletFfdOptions(), &ffd).ok());
}

// The paper's use: the generic head's feature points move to a person's, and the DFFD carries
// every vertex along. A smooth known deformation must come back from the feature points alone.
TEST(DirichletFfd, RecoversASmoothDeformationOfTheGenericHeadFromItsFeaturePoints) {
  GenericHead head;
  ASSERT_TRUE(LoadGenericHead(DefaultGenericModelsFolder(), &head).ok());
  const Eigen::MatrixXd& V = head.mesh.V;
  // A broader, shorter face with a longer nose: a smooth non-affine field in mm.
  auto field = [](const Eigen::RowVector3d& p) -> Eigen::RowVector3d {
    const double fz = std::max(0.0, p.z()) / 100.0;
    return {0.08 * p.x() * (1 + 0.3 * std::sin(p.y() / 60.0)), -0.06 * p.y() + 2.0 * fz * fz,
            6.0 * fz * fz * fz + 0.03 * p.z()};
  };
  Eigen::MatrixXd C(head.points.size(), 3), D(head.points.size(), 3);
  std::vector<int> bound(V.rows(), -1);
  for (size_t i = 0; i < head.points.size(); ++i) {
    C.row(i) = V.row(head.points[i].vertex);
    D.row(i) = field(C.row(i));
    bound[head.points[i].vertex] = static_cast<int>(i);
  }
  // Every vertex of the skin-and-hair surface.
  const std::vector<int> surface = PartVertices(head.mesh, {"skin", "hair"});
  auto rms = [&](bool box_centre, Eigen::MatrixXd* moved, double* rms_motion) {
    DirichletFfdOptions options;
    options.box_centre = box_centre;
    DirichletFfd ffd;
    EXPECT_TRUE(DirichletFfd::Precompute(C, V, bound, options, &ffd).ok());
    *moved = ffd.Apply(D);
    double err2 = 0, mot2 = 0;
    int n = 0;
    for (int v : surface) {
      err2 += ((*moved).row(v) - (V.row(v) + field(V.row(v)))).squaredNorm();
      mot2 += field(V.row(v)).squaredNorm();
      ++n;
    }
    *rms_motion = std::sqrt(mot2 / n);
    return std::sqrt(err2 / n);
  };
  Eigen::MatrixXd moved, moved26;
  double rms_motion = 0;
  const double rms27 = rms(true, &moved, &rms_motion);
  const double rms26 = rms(false, &moved26, &rms_motion);
  RecordProperty("rms_error_mm_27", std::to_string(rms27));
  RecordProperty("rms_error_mm_26", std::to_string(rms26));
  std::printf("DFFD recovery: rms motion %.3f mm, error %.3f mm (27 box points), %.3f mm (26)\n",
              rms_motion, rms27, rms26);
  EXPECT_LT(std::min(rms27, rms26), 0.2 * rms_motion);
  for (size_t i = 0; i < head.points.size(); ++i)
    EXPECT_LT((moved.row(head.points[i].vertex) - (C.row(i) + D.row(i))).norm(), 1e-9);
}

TEST(RestorePartShape, KeepsTheShapeAndFollowsPositionAndSize) {
  Mesh ball = testing::MakeUvSphere(10, 8, 12, {30, 10, 70});
  std::vector<int> all(ball.num_vertices());
  for (int i = 0; i < ball.num_vertices(); ++i) all[i] = i;
  Eigen::MatrixXd squashed = ball.V;
  squashed.col(1) = (squashed.col(1).array() - 10.0) * 0.5 + 10.0;  // flattened...
  squashed.rowwise() += Eigen::RowVector3d(2, 3, 4);                // ...and moved
  const PlacedPart placed = RestorePartShape(ball.V, all, &squashed);
  EXPECT_GT(placed.scale, 0.6);
  EXPECT_LT(placed.scale, 1.0);
  const Eigen::RowVector3d centre = squashed.colwise().mean();
  EXPECT_LT((centre - Eigen::RowVector3d(32, 13, 74)).norm(), 1e-9);
  for (int i = 0; i < squashed.rows(); ++i)  // round again
    EXPECT_NEAR((squashed.row(i) - centre).norm(), 10 * placed.scale, 1e-9);
}

}  // namespace
}  // namespace headclone
