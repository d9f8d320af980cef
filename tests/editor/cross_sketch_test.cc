// CrossSketch (editor/cross_sketch.h, editor/hatching.h) with known answers: two great circles
// drawn across a sphere at a known point give the sphere's normal there (the cubic corner is
// exact when the two lines are symmetric about the normal's tilt) and the sketched patch follows
// the sphere; two straight lines at 60 degrees over a frontal plane are the
// isometric corner (the normal 54.7 degrees from the view) and the patch becomes that plane.
#include "editor/cross_sketch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "support/fixtures.h"

namespace headclone {
namespace {

// The front view, 4 pixels a millimetre, the model's origin at pixel (256, 256).
Camera FrontCamera() {
  Camera c;
  c.width = c.height = 512;
  c.rotation = ViewRotation(View::kFront);
  c.pixels_per_unit = 4;
  return c;
}

// The points of a 3D curve in the camera's pixels, about a pixel apart.
std::vector<Eigen::Vector2d> Drawn(const Camera& cam,
                                   const std::function<Eigen::Vector3d(double)>& c, double t0,
                                   double t1) {
  std::vector<Eigen::Vector2d> p;
  const int n = 400;
  for (int i = 0; i <= n; ++i) p.push_back(cam.Project(c(t0 + (t1 - t0) * i / n)));
  return p;
}

double Degrees(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / M_PI;
}

TEST(CrossSketch, TheCubicCornerOfSymmetricLinesIsTheNormal) {
  // The frame of a tilted normal and two tangents at 45 degrees about its tilt, projected.
  for (const double tilt : {0.2, 0.5, 0.8}) {
    const Eigen::Vector3d n(std::sin(tilt), 0, -std::cos(tilt)),
        u(std::cos(tilt), 0, std::sin(tilt)), v(0, 1, 0);
    const Eigen::Vector3d a = (u + v).normalized(), b = (u - v).normalized();
    Eigen::Vector3d t1, t2, m;
    ASSERT_TRUE(CubicCorner(a.head<2>().normalized(), b.head<2>().normalized(),
                            Eigen::Vector3d(0, 0, -1) + 0.3 * n, &t1, &t2, &m));
    EXPECT_LT(Degrees(m, n), 0.01) << tilt;
    EXPECT_NEAR(t1.dot(t2), 0, 1e-9);
    EXPECT_NEAR(std::abs(t1.dot(a)), 1, 1e-9);
  }
  // Parallel lines have no corner.
  Eigen::Vector3d t1, t2, m;
  EXPECT_FALSE(CubicCorner({1, 0}, {-1, 0}, {0, 0, -1}, &t1, &t2, &m));
}

TEST(CrossSketch, TwoGreatCirclesOverASphereGiveItsNormalAndThePatchFollowsIt) {
  const double R = 50, tilt = 30 * M_PI / 180;
  const Mesh sphere = testing::MakeUvSphere(R, 160, 320);
  const Camera cam = FrontCamera();
  // The point of the sphere whose normal is tilted 30 degrees to the subject's left (+x), and
  // the great circles through it along its tangents at +-45 degrees about the tilt.
  const Eigen::Vector3d n(std::sin(tilt), 0, std::cos(tilt)), u(std::cos(tilt), 0, -std::sin(tilt)),
      v(0, 1, 0);
  const Eigen::Vector3d ta = (u + v).normalized(), tb = (u - v).normalized();
  auto circle = [&](const Eigen::Vector3d& t) {
    return [=](double a) -> Eigen::Vector3d { return R * (std::cos(a) * n + std::sin(a) * t); };
  };
  const std::vector<std::vector<Eigen::Vector2d>> strokes = {Drawn(cam, circle(ta), -0.4, 0.4),
                                                             Drawn(cam, circle(tb), -0.4, 0.4)};
  CrossSketchField field;
  const Status s =
      CrossSketchField::Create(strokes, sphere.V, sphere.F, cam, {}, CrossSketchOptions(), &field);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_TRUE(field.crossed());
  EXPECT_LT((field.crossing() - cam.Project(R * n)).norm(), 1.0);
  EXPECT_LT(Degrees(field.normal(), n), 3.0) << field.normal().transpose();
  EXPECT_LT(Degrees(field.surface_normal(), n), 3.0);
  // The patch follows the sphere: along the strokes (great circles: the backbones' planes are
  // theirs) within a fraction of a millimetre, and between them within 1.5 mm (the ribs are the
  // strokes' translated copies lifted into their planes, not the sphere's circles).
  for (const auto& st : strokes)
    for (size_t i = 0; i < st.size(); i += 10) EXPECT_LT(std::abs(field.At(st[i])), 0.3) << i;
  for (const double a : {-0.2, 0.2})
    for (const double b : {-0.2, 0.2}) {
      const Eigen::Vector3d p = R * (n + a * ta + b * tb).normalized();
      EXPECT_LT(std::abs(field.At(cam.Project(p))), 1.5) << a << " " << b;
    }
}

TEST(CrossSketch, StraightLinesAtSixtyDegreesMakeTheIsometricPlane) {
  const Mesh grid = testing::MakeFlatGrid(60);
  const Camera cam = FrontCamera();
  // Two straight strokes through the origin, 60 degrees apart, the acute angle opening to +x:
  // the isometric corner, its normal 54.7 degrees from the view, its projection along the
  // obtuse angle's bisector (up or down in the image: the Necker reversal; the plane's own
  // normal, the view, does not choose).
  const Eigen::Vector2d c = cam.Project(Eigen::Vector3d::Zero());
  const Eigen::Vector2d d1(std::cos(M_PI / 6), std::sin(M_PI / 6)),
      d2(std::cos(M_PI / 6), -std::sin(M_PI / 6));
  const std::vector<std::vector<Eigen::Vector2d>> strokes = {{c - 60 * d1, c + 60 * d1},
                                                             {c - 60 * d2, c + 60 * d2}};
  std::vector<std::vector<Eigen::Vector2d>> dense;
  for (const auto& s : strokes) {
    std::vector<Eigen::Vector2d> p;
    for (int i = 0; i <= 120; ++i) p.push_back(s[0] + (s[1] - s[0]) * i / 120.0);
    dense.push_back(p);
  }
  CrossSketchField field;
  ASSERT_TRUE(
      CrossSketchField::Create(dense, grid.V, grid.F, cam, {}, CrossSketchOptions(), &field).ok());
  ASSERT_TRUE(field.crossed());
  EXPECT_NEAR(Degrees(field.normal(), Eigen::Vector3d(0, 0, 1)),
              std::acos(1 / std::sqrt(3.0)) * 180 / M_PI, 1.0);
  EXPECT_NEAR(field.normal().x(), 0, 1e-6) << "along the obtuse angle's bisector";
  // The patch is the plane through the crossing with that normal: its depth below the grid's
  // plane at each point of the parallelogram between the strokes.
  const Eigen::Vector3d m = field.normal();
  for (const double s : {-30.0, 30.0})
    for (const double t : {-30.0, 0.0, 30.0}) {
      const Eigen::Vector2d q = c + s * d1 + t * d2;
      const Eigen::Vector3d p((q.x() - 256) / 4, (256 - q.y()) / 4, 0);
      const double z = -(m.x() * p.x() + m.y() * p.y()) / m.z();  // the plane's height there
      EXPECT_NEAR(field.At(q), -z, 0.3) << s << " " << t;         // + away from the camera
    }
  // Vertices move along the view direction, inside the patch only.
  Eigen::MatrixXd D;
  CrossSketchSummary sum;
  std::vector<char> all(grid.V.rows(), 1);
  ASSERT_TRUE(
      ComputeCrossSketch(field, grid.V, grid.F, all, {}, CrossSketchOptions(), &D, &sum).ok());
  EXPECT_GT(sum.moved, 100);
  for (int v = 0; v < grid.V.rows(); ++v) {
    EXPECT_EQ(D(v, 0), 0);
    EXPECT_EQ(D(v, 1), 0);
    const Eigen::Vector2d px = cam.Project(grid.V.row(v).transpose());
    if ((px - c).norm() > 150) {  // the parallelogram (104 pixels), the band (24)
      EXPECT_EQ(D(v, 2), 0) << v;
    }
  }
}

TEST(CrossSketch, StrokesAreSortedIntoTwoGroupsAndShortOnesCorrect) {
  // A horizontal backbone, a vertical one across it, a second horizontal line below the first
  // (crossing the vertical: the first group), a parallel one that crosses nothing (similar to the
  // first group), and a short stroke along a rib (a correction).
  std::vector<std::vector<Eigen::Vector2d>> strokes;
  auto line = [](Eigen::Vector2d a, Eigen::Vector2d b) {
    std::vector<Eigen::Vector2d> p;
    for (int i = 0; i <= 100; ++i) p.push_back(a + (b - a) * i / 100.0);
    return p;
  };
  strokes.push_back(line({100, 200}, {300, 200}));
  strokes.push_back(line({200, 100}, {200, 300}));
  strokes.push_back(line({100, 250}, {300, 250}));
  strokes.push_back(line({350, 150}, {550, 150}));
  strokes.push_back(line({120, 225}, {160, 228}));
  const Hatching h = BuildHatching(strokes, {0.3, 0.25, 100});
  ASSERT_TRUE(h.crossed);
  EXPECT_EQ(h.stroke_group, (std::vector<int>{0, 1, 0, 0, 0}));
  EXPECT_EQ(h.correction, (std::vector<bool>{false, false, false, false, true}));
  EXPECT_LT((h.crossing - Eigen::Vector2d(200, 200)).norm(), 1e-6);
  // The ribs of the first group run along the vertical backbone a pixel apart, each through it.
  const std::vector<HatchLine> ribs = Ribs(h, 0, 1.0);
  EXPECT_NEAR(ribs.size(), 201, 1);
  for (const HatchLine& r : ribs) EXPECT_NEAR(r.line.At(r.root).x(), 200, 1e-6);
}

}  // namespace
}  // namespace headclone
