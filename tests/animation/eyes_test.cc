// The eyes behind the lids: a fit that presses the lids into the eyeballs still leaves the skin
// in front of them, at rest, with the lids closed and with the eyes turned, and closed lids hide
// the eyeballs in a render.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>

#include "animation/mpa_rig.h"
#include "core/image.h"
#include "deform/head_fitter.h"
#include "features/eye_aperture.h"
#include "render/offscreen_renderer.h"
#include "support/generic_head_suite.h"

namespace headclone {
namespace {

class Eyes : public testing::GenericHeadSuite {
 protected:
  // The generic head fitted with its lids pushed 3 mm back into the eyeballs and the upper lid
  // 1.5 mm down, as a photo of narrowed eyes or a deep-set eye does to the DFFD.
  Mesh PressedLids() const {
    HeadFitter fitter;
    EXPECT_TRUE(HeadFitter::Create(*head_, DirichletFfdOptions(), &fitter).ok());
    Eigen::MatrixXd targets = fitter.controls();
    for (size_t i = 0; i < head_->points.size(); ++i) {
      const std::string& n = head_->points[i].name;
      if (n.find("upper_lid") == 0) targets.row(i) += Eigen::RowVector3d(0, -1.5, -3.0);
      if (n.find("lower_lid") == 0) targets.row(i) += Eigen::RowVector3d(0, 0, -3.0);
    }
    return fitter.Fit(targets);
  }
  static Mesh WithoutEyeballs(Mesh m) {
    for (const char* eye : {"eye_l", "eye_r"}) {
      const std::vector<int> ball = PartVertices(m, {eye});
      Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
      for (int v : ball) c += m.V.row(v);
      for (int v : ball) m.V.row(v) = c / ball.size();
    }
    m.N.resize(0, 3);
    return m;
  }
  static Eigen::VectorXd Set(const MpaRig& rig, const std::vector<std::string>& mpas) {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.num_mpas());
    for (const auto& m : mpas) w[rig.FindMpa(m)] = 1.0;
    return w;
  }
  // The least distance of the skin's triangles from an eyeball's centre, minus its radius (the
  // eyeball's vertices lie on a sphere about their mean).
  static double SkinClearance(const Mesh& m, const std::string& eye) {
    const std::vector<int> ball = PartVertices(m, {eye});
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int v : ball) c += m.V.row(v).transpose();
    c /= ball.size();
    const double r = (m.V.row(ball[0]).transpose() - c).norm();
    double least = 1e9;
    const int skin = m.FindPart("skin");
    for (int f = 0; f < m.num_faces(); ++f) {
      if (m.face_part[f] != skin) continue;
      const Eigen::Vector3d a = m.V.row(m.F(f, 0)).transpose(), b = m.V.row(m.F(f, 1)).transpose(),
                            d = m.V.row(m.F(f, 2)).transpose();
      if ((a - c).norm() > r + 10) continue;
      least = std::min(least, ClosestOnTriangle(c, a, b, d) - r);
    }
    return least;
  }
  // Distance from p to triangle abc (Ericson, Real-Time Collision Detection 5.1.5).
  static double ClosestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return ap.norm();
    const Eigen::Vector3d bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return bp.norm();
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
    const Eigen::Vector3d cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return cp.norm();
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
      return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
    const double denom = 1 / (va + vb + vc);
    return (p - (a + ab * vb * denom + ac * vc * denom)).norm();
  }
};

TEST_F(Eyes, LidsPressedIntoTheEyeballsStayInFrontAtRestClosedAndLookingAround) {
  const Mesh head = PressedLids();
  MpaRig rig;
  ASSERT_TRUE(MpaRig::Create(*head_, head, &rig).ok());
  const std::vector<std::vector<std::string>> poses = {
      {},
      {"close_upper_lid_l", "close_upper_lid_r"},
      {"close_upper_lid_l", "close_upper_lid_r", "close_lower_lid_l", "close_lower_lid_r"},
      {"look_left"},
      {"look_right"},
      {"look_up"},
      {"look_down"},
      {"look_up", "close_upper_lid_l", "close_upper_lid_r"}};
  for (const auto& pose : poses) {
    Mesh m = head;
    rig.Evaluate(Set(rig, pose), &m.V);
    for (const char* eye : {"eye_l", "eye_r"}) {
      const double clear = SkinClearance(m, eye);
      EXPECT_GT(clear, 0.3) << eye << " with " << pose.size() << " actions, first "
                            << (pose.empty() ? "rest" : pose[0]);
    }
  }
}

TEST_F(Eyes, ClosedLidsHideTheEyeballsInARender) {
  std::unique_ptr<OffscreenRenderer> renderer;
  ASSERT_TRUE(OffscreenRenderer::Create(&renderer).ok());
  for (const bool pressed : {false, true}) {
    const Mesh head = pressed ? PressedLids() : head_->mesh;
    MpaRig rig;
    ASSERT_TRUE(MpaRig::Create(*head_, head, &rig).ok());
    Mesh closed = head;
    rig.Evaluate(Set(rig, {"close_upper_lid_l", "close_upper_lid_r", "close_lower_lid_l",
                           "close_lower_lid_r"}),
                 &closed.V);
    closed.N.resize(0, 3);
    // The same head with its eyeballs gone (shrunk to a point each).
    const Mesh sunk = WithoutEyeballs(closed);
    const int size = 512;
    const Camera cam = FrameBox(ComputeBoundingBox(head.V), View::kFront, size, size, 1.1);
    RenderResult a, b, open_a;
    ASSERT_TRUE(renderer->Render(closed, cam, RenderOptions(), &a).ok());
    ASSERT_TRUE(renderer->Render(sunk, cam, RenderOptions(), &b).ok());
    int differ = 0;
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x)
        for (int ch = 0; ch < 3; ++ch)
          if (std::abs(a.color.at(x, y, ch) - b.color.at(x, y, ch)) > 0.02) {
            ++differ;
            break;
          }
    EXPECT_EQ(differ, 0) << (pressed ? "pressed lids" : "the generic head");
    // Open, the same comparison sees the eyeballs: the test can tell.
    const Mesh open_sunk = WithoutEyeballs(head);
    RenderResult open_b;
    ASSERT_TRUE(renderer->Render(head, cam, RenderOptions(), &open_a).ok());
    ASSERT_TRUE(renderer->Render(open_sunk, cam, RenderOptions(), &open_b).ok());
    int open_differ = 0;
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x)
        if (std::abs(open_a.color.at(x, y, 0) - open_b.color.at(x, y, 0)) > 0.02) ++open_differ;
    EXPECT_GT(open_differ, 100);
    if (std::getenv("EYES_DEBUG")) {
      WriteImage(std::string("/tmp/an/a") + (pressed ? "p" : "g") + ".png", a.color);
      WriteImage(std::string("/tmp/an/b") + (pressed ? "p" : "g") + ".png", b.color);
      WriteImage(std::string("/tmp/an/oa") + (pressed ? "p" : "g") + ".png", open_a.color);
      WriteImage(std::string("/tmp/an/ob") + (pressed ? "p" : "g") + ".png", open_b.color);
    }
  }
}

TEST_F(Eyes, LidPointsPutTogetherCloseTheEyesWithNoEyeballShowing) {
  HeadFitter fitter;
  ASSERT_TRUE(HeadFitter::Create(*head_, DirichletFfdOptions(), &fitter).ok());
  // The upper lid points laid 1.5 mm above the lower ones, as a closed eye's detection gives.
  Eigen::MatrixXd targets = fitter.controls();
  for (const char* side : {"_l", "_r"})
    for (const char* at : {"inner", "center", "outer"}) {
      const int u = head_->FindPoint(std::string("upper_lid_") + at + side),
                l = head_->FindPoint(std::string("lower_lid_") + at + side);
      targets.row(u) = targets.row(l) + Eigen::RowVector3d(0, 1.5, 0);
    }
  const Mesh closed = fitter.Fit(targets);
  std::unique_ptr<OffscreenRenderer> renderer;
  ASSERT_TRUE(OffscreenRenderer::Create(&renderer).ok());
  const int size = 512;
  const Camera cam = FrameBox(ComputeBoundingBox(closed.V), View::kFront, size, size, 1.1);
  RenderResult a, b;
  Mesh shown = closed;
  shown.N.resize(0, 3);
  ASSERT_TRUE(renderer->Render(shown, cam, RenderOptions(), &a).ok());
  ASSERT_TRUE(renderer->Render(WithoutEyeballs(closed), cam, RenderOptions(), &b).ok());
  int differ = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      if (std::abs(a.color.at(x, y, 0) - b.color.at(x, y, 0)) > 0.02) ++differ;
  EXPECT_EQ(differ, 0);
  if (std::getenv("EYES_DEBUG")) {
    WriteImage("/tmp/an/seal_a.png", a.color);
    WriteImage("/tmp/an/seal_b.png", b.color);
  }
  // An open eye is left open: the generic head's own points give the generic head's lids.
  const Mesh open = fitter.Fit(fitter.controls());
  for (int v : PartVertices(head_->mesh, {"skin"}))
    ASSERT_LT((open.V.row(v) - head_->mesh.V.row(v)).norm(), 1e-6);
}

TEST_F(Eyes, AClosedEyeIsToldFromAnOpenOneInAPhoto) {
  std::unique_ptr<OffscreenRenderer> renderer;
  ASSERT_TRUE(OffscreenRenderer::Create(&renderer).ok());
  MpaRig rig;
  ASSERT_TRUE(MpaRig::Create(*head_, head_->mesh, &rig).ok());
  const int size = 768;
  const Camera cam = FrameBox(ComputeBoundingBox(head_->mesh.V), View::kFront, size, size, 1.1);
  // dlib's order: the subject's right eye from its outer corner, the left from its inner corner;
  // both times the open eye's points, as dlib draws them on a closed eye too.
  const std::vector<std::vector<std::string>> six = {
      {"eye_outer_corner_r", "upper_lid_outer_r", "upper_lid_inner_r", "eye_inner_corner_r",
       "lower_lid_inner_r", "lower_lid_outer_r"},
      {"eye_inner_corner_l", "upper_lid_inner_l", "upper_lid_outer_l", "eye_outer_corner_l",
       "lower_lid_outer_l", "lower_lid_inner_l"}};
  for (const bool closed : {false, true}) {
    Mesh m = head_->mesh;
    if (closed)
      rig.Evaluate(Set(rig, {"close_upper_lid_l", "close_upper_lid_r", "close_lower_lid_l",
                             "close_lower_lid_r"}),
                   &m.V);
    m.N.resize(0, 3);
    RenderResult photo;
    ASSERT_TRUE(renderer->Render(m, cam, RenderOptions(), &photo).ok());
    for (const auto& names : six) {
      std::array<Eigen::Vector2d, 6> px;
      for (int k = 0; k < 6; ++k)
        px[k] = cam.Project(head_->PointPosition(head_->FindPoint(names[k])));
      const EyeAperture a = MeasureEyeAperture(photo.color, px);
      EXPECT_EQ(a.closed, closed) << names[0] << " opening " << a.opening_px << " of "
                                  << a.width_px;
      if (!closed) {
        EXPECT_GT(a.opening_px, 0.2 * a.width_px) << names[0];
      }
      if (!closed) continue;
      // Where the closed lids meet: the closed upper lid's centre.
      const int centre =
          head_->FindPoint(names[0].back() == 'r' ? "upper_lid_center_r" : "upper_lid_center_l");
      const double meet = cam.Project(m.V.row(head_->points[centre].vertex).transpose()).y();
      EXPECT_NEAR(a.lid_line_y[1], meet, 0.08 * a.width_px) << names[0];
    }
  }
}

}  // namespace
}  // namespace headclone
