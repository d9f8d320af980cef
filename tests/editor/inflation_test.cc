// The inflation to a drawn silhouette (editor/inflation.h) with known answers: an ellipse over a
// flat surface gives the half ellipsoid of the seed's round cross-section (its volume (2/3) pi a
// b^2), a drawn profile curve its own cross-section, and over a sphere the outline goes where the
// silhouette is drawn, out or in, while the part facing the view keeps its place.
#include "editor/inflation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "support/fixtures.h"

namespace headclone {
namespace {

// The front view, 1 pixel a millimetre, the model's origin at pixel (200, 200).
Camera FrontCamera() {
  Camera c;
  c.width = c.height = 400;
  c.rotation = ViewRotation(View::kFront);
  c.pixels_per_unit = 1;
  return c;
}

// The ellipse x^2/a^2 + y^2/b^2 = 1 about the model's origin, in the camera's pixels.
std::vector<Eigen::Vector2d> Ellipse(double a, double b, const Camera& cam) {
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i < 720; ++i)
    p.push_back(cam.Project({a * std::cos(i * M_PI / 360), b * std::sin(i * M_PI / 360), 0}));
  return p;
}

// The volume between the displaced grid and its plane (the grid's cells are unit squares).
double VolumeOver(const Mesh& m, const Eigen::MatrixXd& D) {
  double v = 0;
  for (int f = 0; f < m.F.rows(); ++f)
    v += 0.5 * (D(m.F(f, 0), 2) + D(m.F(f, 1), 2) + D(m.F(f, 2), 2)) / 3;
  return v;
}

struct Inflated {
  Mesh mesh;
  Eigen::MatrixXd D;
  InflationSummary summary;
};

// The default options but a reach of 100 mm (the tests' shapes are 50 to 100 mm high).
InflationOptions TestOptions() {
  InflationOptions o;
  o.reach_mm = 100;
  return o;
}

Inflated Inflate(Mesh mesh, const InflationShape& shape, const std::vector<int>& held = {}) {
  Inflated r;
  r.mesh = std::move(mesh);
  InflationField field;
  const Status s =
      InflationField::Create(shape, r.mesh.V, r.mesh.F, FrontCamera(), TestOptions(), &field);
  EXPECT_TRUE(s.ok()) << s.message();
  const Status t =
      ComputeInflation(field, r.mesh.V, r.mesh.F, {}, held, TestOptions(), &r.D, &r.summary);
  EXPECT_TRUE(t.ok()) << t.message();
  return r;
}

TEST(Inflation, OptionsAndProfilesAreChecked) {
  EXPECT_TRUE(InflationOptions().Check().ok());
  InflationOptions o;
  o.reach_mm = 0;
  EXPECT_FALSE(o.Check().ok());
  o = InflationOptions();
  o.grazing_from = 1;
  EXPECT_FALSE(o.Check().ok());
  EXPECT_TRUE(CheckProfile({}, InflationOptions()).ok());
  EXPECT_TRUE(CheckProfile({{{0, 1}, {1, 0}}}, InflationOptions()).ok());
  EXPECT_FALSE(CheckProfile({{{0, 1}, {1, 0.5}}}, InflationOptions()).ok()) << "not closed";
  EXPECT_FALSE(CheckProfile({{{0.5, 1}, {0.2, 1}, {1, 0}}}, InflationOptions()).ok());
  EXPECT_FALSE(CheckProfile({{{0, 9}, {1, 0}}}, InflationOptions()).ok()) << "too high";
  // The round profile.
  EXPECT_DOUBLE_EQ(InflationProfile().At(0), 1);
  EXPECT_DOUBLE_EQ(InflationProfile().At(0.6), 0.8);
  EXPECT_DOUBLE_EQ(InflationProfile().At(1), 0);
}

TEST(Inflation, AnEllipseOverAPlaneIsTheHalfEllipsoidOfTheRoundCrossSection) {
  const double a = 80, b = 50;
  InflationShape shape;
  shape.silhouette = Ellipse(a, b, FrontCamera());
  const Inflated r = Inflate(testing::MakeFlatGrid(100), shape);
  // The seed's vertical chords with the round profile: z = sqrt(b^2 (1 - x^2/a^2) - y^2), a
  // half ellipsoid of semi-axes a, b, b.
  const double volume = 2.0 / 3 * M_PI * a * b * b;
  EXPECT_NEAR(VolumeOver(r.mesh, r.D), volume, 0.02 * volume);
  int checked = 0;
  for (int v = 0; v < r.mesh.V.rows(); ++v) {
    const double x = r.mesh.V(v, 0), y = r.mesh.V(v, 1);
    EXPECT_EQ(r.D(v, 0), 0);
    EXPECT_EQ(r.D(v, 1), 0);  // straight up, along the plane's normal
    const double q = b * b * (1 - x * x / (a * a)) - y * y;
    if (q <= 0) {
      // Outside the silhouette: the blend and, within a grid cell (0.6 pixel) of the border,
      // the bilinear table's reach into the steep rim (sqrt(2 b 0.6) = 7.7 mm at most).
      EXPECT_LT(r.D(v, 2), 0.06 * b) << x << " " << y;
      continue;
    }
    // The cross-sections (the column x = 0, the row y = 0) within 2 % of the height b.
    if (x == 0 || y == 0) {
      EXPECT_NEAR(r.D(v, 2), std::sqrt(q), 0.02 * b) << x << " " << y;
      ++checked;
    }
  }
  EXPECT_GT(checked, 250);
  EXPECT_NEAR(r.summary.max_out_mm, b, 0.02 * b);
  EXPECT_EQ(r.summary.max_in_mm, 0);
}

TEST(Inflation, ADrawnProfileCurveGivesItsCrossSection) {
  const double a = 80, b = 50;
  // A quarter of the parabola 1 - s^2 sketched from the border (right) to the middle (left),
  // 120 pixels wide: the profile's unit.
  std::vector<Eigen::Vector2d> sketch;
  for (int i = 0; i <= 240; ++i) {
    const double s = 1 - i / 240.0;
    sketch.emplace_back(300 - 120 * (1 - s), 300 - 120 * (1 - s * s));
  }
  InflationShape shape;
  shape.silhouette = Ellipse(a, b, FrontCamera());
  ASSERT_TRUE(ProfileFromSketch(sketch, InflationOptions(), &shape.profile).ok());
  ASSERT_TRUE(CheckProfile(shape.profile, InflationOptions()).ok());
  for (double s : {0.0, 0.3, 0.55, 0.9}) EXPECT_NEAR(shape.profile.At(s), 1 - s * s, 0.005) << s;
  const Inflated r = Inflate(testing::MakeFlatGrid(100), shape);
  // Each vertical chord (half length c) is c (1 - (y / c)^2) high: the volume is
  // (4/3) a b^2 times the profile's integral over [-1, 1], 4/3.
  const double volume = 16.0 / 9 * a * b * b;
  EXPECT_NEAR(VolumeOver(r.mesh, r.D), volume, 0.02 * volume);
  for (int v = 0; v < r.mesh.V.rows(); ++v) {
    const double x = r.mesh.V(v, 0), y = r.mesh.V(v, 1);
    const double c = b * std::sqrt(std::max(0.0, 1 - x * x / (a * a)));
    if (x == 0 && std::abs(y) < c) {
      EXPECT_NEAR(r.D(v, 2), c * (1 - y * y / (c * c)), 0.02 * b) << y;
    }
  }
  // A local profile (seed 003's local edit): flat, twice as high, on the left of the ellipse;
  // the right keeps the global one.
  LocalProfile left;
  left.region = {{100, 100}, {170, 100}, {170, 300}, {100, 300}};  // x from -100 to -30 mm
  left.profile.points = {{0, 2}, {0.9, 2}, {1, 0}};
  shape.local.push_back(left);
  const Inflated l = Inflate(testing::MakeFlatGrid(100), shape);
  for (int v = 0; v < l.mesh.V.rows(); ++v) {
    const double x = l.mesh.V(v, 0), y = l.mesh.V(v, 1);
    const double c = b * std::sqrt(std::max(0.0, 1 - x * x / (a * a)));
    if (y != 0 || c <= 0) continue;
    if (x <= -36 && x > -a + 5) {  // inside
      EXPECT_NEAR(l.D(v, 2), 2 * c, 0.02 * b) << x;
    }
    if (x >= -24) {  // beyond its blend band
      EXPECT_EQ(l.D(v, 2), r.D(v, 2)) << x;
    }
  }
}

TEST(Inflation, OverASphereTheOutlineFollowsTheSilhouetteOutAndIn) {
  const double r0 = 60;
  const Mesh sphere = testing::MakeUvSphere(r0, 90, 180);
  const Camera cam = FrontCamera();
  for (const double radius : {75.0, 50.0}) {
    InflationShape shape;
    shape.silhouette = Ellipse(radius, radius, cam);
    const Inflated r = Inflate(sphere, shape);
    const Eigen::MatrixXd N = ComputeVertexNormals(sphere.V, sphere.F);
    int outline = 0;
    for (int v = 0; v < sphere.V.rows(); ++v) {
      const Eigen::Vector3d p = (sphere.V.row(v) + r.D.row(v)).transpose();
      if (std::abs(N(v, 2)) < 0.02 && std::abs(sphere.V(v, 1)) < 20) {
        // The outline in this view: on the drawn circle (the grid's cell, 0.6 pixel).
        EXPECT_NEAR(p.head<2>().norm(), radius, 1.0) << v;
        ++outline;
      }
      if (N(v, 2) > 0.999) {  // facing the view, where the solid lies behind the surface
        if (radius < r0) {
          EXPECT_EQ(r.D.row(v).norm(), 0) << "the front kept its place";
        }
      }
    }
    EXPECT_GT(outline, 8);
    if (radius > r0) {
      // The silhouette's solid, a sphere of the drawn radius, holds the whole sphere: every
      // vertex goes out onto it.
      for (int v = 0; v < sphere.V.rows(); ++v)
        EXPECT_NEAR((sphere.V.row(v) + r.D.row(v)).norm(), radius, 1.0) << v;
    } else {
      EXPECT_GT(r.summary.max_in_mm, 9);
    }
  }
}

TEST(Inflation, HeldVerticesStayAndTheMoveFadesNearThem) {
  InflationShape shape;
  shape.silhouette = Ellipse(80, 50, FrontCamera());
  const Mesh grid = testing::MakeFlatGrid(100);
  const int centre = 100 * 201 + 100;  // (0, 0)
  ASSERT_EQ(grid.V.row(centre), Eigen::RowVector3d(0, 0, 0));
  const Inflated r = Inflate(grid, shape, {centre});
  EXPECT_TRUE(r.D.row(centre).isZero(0));
  EXPECT_LT(r.D(centre + 1, 2), 0.05 * 50);                             // 1 mm away: hardly moved
  EXPECT_NEAR(r.D(centre + 30, 2), 50 * std::sqrt(1 - 0.140625), 1.0);  // beyond 10 mm: as drawn
}

}  // namespace
}  // namespace headclone
