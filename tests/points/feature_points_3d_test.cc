#include "points/feature_points_3d.h"

#include <gtest/gtest.h>

#include <cmath>

#include "support/generic_head_suite.h"
#include "synth/random_subject.h"

namespace headclone {
namespace {

class Points3d : public testing::GenericHeadSuite {
 protected:
  // What perfect detectors would report on photos of `truth` normalized into view frames with
  // scale `s` and offsets: the front sees front/both points, the side the subject's left side.
  static std::vector<FeatureObservation> Observe(const Eigen::MatrixXd& truth, double s,
                                                 bool with_side) {
    std::vector<FeatureObservation> obs(head_->points.size());
    for (size_t i = 0; i < obs.size(); ++i) {
      const FeaturePoint& p = head_->points[i];
      const Eigen::Vector3d q = truth.row(i).transpose();
      if (p.view != FeatureView::kSide) {
        obs[i].in_front = true;
        obs[i].front = {s * q.x() + 400, s * q.y() - 30};
      }
      if (with_side && p.view != FeatureView::kFront && !p.name.ends_with("_r")) {
        obs[i].in_side = true;
        obs[i].side = {s * q.z() + 120, s * q.y() - 30};
      }
    }
    return obs;
  }
};

TEST_F(Points3d, PointsSeenInBothViewsAreRecoveredExactly) {
  RandomSubject subject;
  ASSERT_TRUE(generator_->Make(11, {}, &subject).ok());
  FeaturePoints3dResult r;
  ASSERT_TRUE(
      BuildFeaturePoints3d(*head_, Observe(subject.feature_points, 2.0, true), {}, &r).ok());
  EXPECT_TRUE(r.side_used);
  EXPECT_TRUE(r.warnings.empty());
  // Back into the subject's frame: undo the view frames' scale and offsets.
  const Similarity back = FitScaleTranslation(r.points, subject.feature_points);
  EXPECT_NEAR(back.scale, 0.5, 0.01);
  const Eigen::MatrixXd P = back.Apply(r.points);
  double front_only_z2 = 0;
  int front_only = 0;
  for (size_t i = 0; i < head_->points.size(); ++i) {
    const FeaturePoint& p = head_->points[i];
    const Eigen::Vector3d e = (P.row(i) - subject.feature_points.row(i)).transpose();
    if (p.view == FeatureView::kBoth && !p.name.ends_with("_r")) {
      EXPECT_LT(e.norm(), 0.6) << p.name << " (" << r.source[i] << ")";  // mm
    }
    if (p.view == FeatureView::kFront) {
      EXPECT_LT(std::hypot(e.x(), e.y()), 0.6) << p.name;  // x, y are measured
      front_only_z2 += e.z() * e.z();
      ++front_only;
    }
  }
  // Front-only depth comes from the typical-face relation: right on average, not exactly.
  EXPECT_LT(std::sqrt(front_only_z2 / front_only), 4.0);
}

TEST_F(Points3d, RightPointsTakeTheirDepthFromTheLeftSideView) {
  RandomSubject subject;
  ASSERT_TRUE(generator_->Make(5, {}, &subject).ok());
  FeaturePoints3dResult r;
  ASSERT_TRUE(
      BuildFeaturePoints3d(*head_, Observe(subject.feature_points, 1.0, true), {}, &r).ok());
  const int l = head_->FindPoint("eye_outer_corner_l"), rr = head_->FindPoint("eye_outer_corner_r");
  EXPECT_DOUBLE_EQ(r.points(l, 2), r.points(rr, 2));
  EXPECT_NE(r.source[rr].find("mirror"), std::string::npos);
  // Ears: y from the side view.
  const int ear = head_->FindPoint("ear_top_l");
  EXPECT_NE(r.source[ear].find("side y"), std::string::npos);
}

TEST_F(Points3d, WithoutASideViewDepthComesFromTheRelationAndSaysSo) {
  RandomSubject subject;
  ASSERT_TRUE(generator_->Make(12, {}, &subject).ok());
  FeaturePoints3dResult r;
  ASSERT_TRUE(
      BuildFeaturePoints3d(*head_, Observe(subject.feature_points, 1.0, false), {}, &r).ok());
  EXPECT_FALSE(r.side_used);
  ASSERT_EQ(r.warnings.size(), 1u);
  const Similarity back = FitScaleTranslation(r.points, subject.feature_points);
  const Eigen::MatrixXd P = back.Apply(r.points);
  const double rms = std::sqrt((P - subject.feature_points).rowwise().squaredNorm().mean());
  EXPECT_LT(rms, 8.0);  // mm: a plausible head, not the subject's profile
}

TEST_F(Points3d, AFullerMouthInTheProfileBringsTheMouthBesideItForward) {
  // The generic head with its mouth region 6 mm further forward: the profile shows it at the
  // mouth's heights; the front-only points beside the midline follow it, fading outward.
  Eigen::MatrixXd truth(head_->points.size(), 3);
  for (size_t i = 0; i < head_->points.size(); ++i)
    truth.row(i) = head_->PointPosition(static_cast<int>(i)).transpose();
  const double mouth_y = truth(head_->FindPoint("lip_upper_mid"), 1);
  for (int i = 0; i < truth.rows(); ++i) {
    const double dy = truth(i, 1) - mouth_y;
    truth(i, 2) +=
        6.0 *
        std::exp(-0.5 * (dy * dy / (12.0 * 12.0) + truth(i, 0) * truth(i, 0) / (40.0 * 40.0)));
  }
  FeaturePoints3dOptions relief, plain;
  plain.profile_relief_mm = 0;
  FeaturePoints3dResult with, without;
  const auto obs = Observe(truth, 1.0, true);
  ASSERT_TRUE(BuildFeaturePoints3d(*head_, obs, relief, &with).ok());
  ASSERT_TRUE(BuildFeaturePoints3d(*head_, obs, plain, &without).ok());
  for (const char* name : {"lip_upper_side_l", "lip_inner_corner_l", "lip_inner_upper_side_l"}) {
    const int i = head_->FindPoint(name);
    const double z_true = truth(i, 2) + 120;  // the side frame's offset
    EXPECT_LT(std::abs(with.points(i, 2) - z_true), std::abs(without.points(i, 2) - z_true) - 0.5)
        << name << " with " << with.points(i, 2) - z_true << " without "
        << without.points(i, 2) - z_true;
  }
  // Far from the midline nothing changes.
  const int ear = head_->FindPoint("jaw_angle_l");
  EXPECT_NEAR(with.points(ear, 2), without.points(ear, 2), 0.05);
  FeaturePoints3dOptions bad;
  bad.profile_relief_mm = -1;
  EXPECT_FALSE(bad.Check().ok());
}

TEST_F(Points3d, TooFewFrontPointsIsAnError) {
  std::vector<FeatureObservation> obs(head_->points.size());
  FeaturePoints3dResult r;
  EXPECT_EQ(BuildFeaturePoints3d(*head_, obs, {}, &r).code(), StatusCode::kProcessingError);
  obs.pop_back();
  EXPECT_EQ(BuildFeaturePoints3d(*head_, obs, {}, &r).code(), StatusCode::kInvalidArgument);
}

TEST(Similarity, FitsScaleAndTranslation) {
  Eigen::MatrixXd P = Eigen::MatrixXd::Random(20, 3);
  const Eigen::MatrixXd T = (1.7 * P).rowwise() + Eigen::RowVector3d(1, -2, 3);
  const Similarity s = FitScaleTranslation(P, T);
  EXPECT_NEAR(s.scale, 1.7, 1e-12);
  EXPECT_LE((s.Apply(P) - T).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace headclone
