#include "deform/silhouette_fit.h"

#include <gtest/gtest.h>

#include <cmath>

#include "support/fixtures.h"

namespace headclone {
namespace {

constexpr double kPxPerMm = 4, kCentre = 256;

// The fit's options for a global change of shape (a sphere into an ellipsoid): no fading.
SilhouetteFitOptions Global() {
  SilhouetteFitOptions o;
  o.stay_weight = 1e-6;
  return o;
}

// A sphere of radius 50 mm as one "skin" part (no openings).
Mesh SkinSphere() {
  Mesh m = testing::MakeUvSphere(50, 48, 64);
  m.parts = {Part{"skin", -1}};
  m.face_part = Eigen::VectorXi::Zero(m.num_faces());
  return m;
}

// An orthographic view along `axis` (2: front, seeing (x, y); 0: side, seeing (z, y)) of an
// ellipse silhouette with semi-axes `a` (across) and `b` (up), in mm.
SilhouetteView EllipseView(int axis, double a, double b) {
  SilhouetteView v;
  v.name = axis == 2 ? "front" : "side";
  v.mask = Image(512, 512, 1, 0.f);
  for (int y = 0; y < 512; ++y)
    for (int x = 0; x < 512; ++x) {
      const double u = (x + 0.5 - kCentre) / kPxPerMm, w = (kCentre - y - 0.5) / kPxPerMm;
      v.mask.at(x, y, 0) = (u * u) / (a * a) + (w * w) / (b * b) <= 1 ? 1.f : 0.f;
    }
  v.project = [axis](const Eigen::Vector3d& X) {
    const double across = axis == 2 ? X.x() : -X.z();
    return Eigen::Vector2d(kCentre + kPxPerMm * across, kCentre - kPxPerMm * X.y());
  };
  v.toward_camera = axis == 2 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  v.last_row = 511;
  return v;
}

TEST(SilhouetteFit, OptionDefaultsPassTheirCheck) {
  EXPECT_TRUE(SilhouetteFitOptions().Check().ok());
  SilhouetteFitOptions o;
  o.rim_cosine = 1.5;
  EXPECT_FALSE(o.Check().ok());
}

TEST(SilhouetteFit, ContourDistanceOfAKnownOffsetIsThatOffset) {
  const Mesh sphere = SkinSphere();
  // The sphere's outline is a circle of 200 px; the photo's one of 212 px: 12 px apart all round.
  const ContourDistance d = MeasureContourDistance(sphere, sphere.V, EllipseView(2, 53, 53));
  EXPECT_GT(d.pixels, 1000);
  EXPECT_NEAR(d.mean_px, 12, 1.0);
  EXPECT_NEAR(d.p90_px, 12, 1.5);
}

TEST(SilhouetteFit, TheOutlineMovesOntoAnEllipseInTheImagePlaneOnly) {
  const Mesh sphere = SkinSphere();
  SilhouetteFit fit;
  ASSERT_TRUE(SilhouetteFit::Create(sphere, Global(), &fit).ok());
  Eigen::MatrixXd V = sphere.V;
  SilhouetteFitSummary summary;
  fit.Apply({EllipseView(2, 54, 47)}, {}, &V, &summary);
  ASSERT_EQ(summary.views.size(), 1u);
  EXPECT_GT(summary.views[0].before.mean_px, 6);
  EXPECT_LT(summary.views[0].after.mean_px, 1.0);
  EXPECT_LT(summary.views[0].after.p90_px, 2.0);
  EXPECT_GT(summary.views[0].rim_vertices, 40);
  // The widest points reach the ellipse: x = +-54 at the equator, y = +-47 at the poles' rim.
  EXPECT_NEAR(V.col(0).maxCoeff(), 54, 0.6);
  EXPECT_NEAR(V.col(0).minCoeff(), -54, 0.6);
  EXPECT_NEAR(V.col(1).maxCoeff(), 47, 0.6);
  // The view cannot tell depth: no vertex moved along it.
  EXPECT_LT((V.col(2) - sphere.V.col(2)).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(SilhouetteFit, TwoViewsShapeAnEllipsoidAndAnchorsStay) {
  const Mesh sphere = SkinSphere();
  // The vertex nearest the front pole (0, 0, 50): not on either outline, anchored.
  int pole = 0;
  for (int v = 0; v < sphere.num_vertices(); ++v)
    if (sphere.V(v, 2) > sphere.V(pole, 2)) pole = v;
  SilhouetteFit fit;
  ASSERT_TRUE(SilhouetteFit::Create(sphere, Global(), &fit).ok());
  Eigen::MatrixXd V = sphere.V;
  SilhouetteFitSummary summary;
  fit.Apply({EllipseView(2, 54, 48), EllipseView(0, 46, 48)}, {pole}, &V, &summary);
  ASSERT_EQ(summary.views.size(), 2u);
  for (const auto& v : summary.views) EXPECT_LT(v.after.mean_px, 1.2) << v.name;
  EXPECT_NEAR(V.col(0).maxCoeff(), 54, 0.8);
  EXPECT_NEAR(V.col(2).minCoeff(), -46, 0.8);
  EXPECT_NEAR(V.col(1).maxCoeff(), 48, 0.8);
  EXPECT_LT((V.row(pole) - sphere.V.row(pole)).norm(), 0.1);
}

TEST(SilhouetteFit, AnOutlineFurtherThanTheLimitIsLeftAlone) {
  const Mesh sphere = SkinSphere();
  SilhouetteFit fit;
  SilhouetteFitOptions o = Global();
  o.max_offset_mm = 6;
  ASSERT_TRUE(SilhouetteFit::Create(sphere, o, &fit).ok());
  Eigen::MatrixXd V = sphere.V;
  SilhouetteFitSummary summary;
  fit.Apply({EllipseView(2, 60, 60)}, {}, &V, &summary);  // 10 mm out all round: a wrong silhouette
  EXPECT_EQ(summary.views[0].rim_vertices, 0);
  EXPECT_LT((V - sphere.V).cwiseAbs().maxCoeff(), 1e-9);
}

}  // namespace
}  // namespace headclone
