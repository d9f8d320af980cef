// The eyes behind the lids, and closed eyes and mouths: a fit that presses the lids into the
// eyeballs still leaves the skin in front of them (at rest, with the lids closed, with the eyes
// turned); closed lids, lid points put together and crossed inner lip points hide the eyeballs
// and the teeth in a render; a closed eye in a photo is told from an open one.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>

#include "animation/mpa_rig.h"
#include "deform/head_fitter.h"
#include "features/eye_aperture.h"
#include "render/offscreen_renderer.h"
#include "support/generic_head_suite.h"
#include "texture/iris_tint.h"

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
  // The head with these parts gone (each shrunk to a point).
  static Mesh Without(Mesh m, const std::vector<std::string>& parts) {
    for (const std::string& part : parts) {
      const std::vector<int> vs = PartVertices(m, {part});
      Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
      for (int v : vs) c += m.V.row(v);
      for (int v : vs) m.V.row(v) = c / vs.size();
    }
    m.N.resize(0, 3);
    return m;
  }
  // Pixels whose colour differs by more than 0.02 in a channel between renders of `a` and `b`
  // (normals recomputed); -1 when a render fails.
  static int DifferingPixels(OffscreenRenderer* renderer, Mesh a, Mesh b, const Camera& cam) {
    a.N.resize(0, 3);
    b.N.resize(0, 3);
    RenderResult ra, rb;
    if (!renderer->Render(a, cam, RenderOptions(), &ra).ok() ||
        !renderer->Render(b, cam, RenderOptions(), &rb).ok())
      return -1;
    int differ = 0;
    for (int y = 0; y < ra.height; ++y)
      for (int x = 0; x < ra.width; ++x)
        for (int ch = 0; ch < 3; ++ch)
          if (std::abs(ra.color.at(x, y, ch) - rb.color.at(x, y, ch)) > 0.02) {
            ++differ;
            break;
          }
    return differ;
  }
  static inline const std::vector<std::string> kEyes = {"eye_l", "eye_r"};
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
    const Camera cam = FrameBox(ComputeBoundingBox(head.V), View::kFront, 512, 512, 1.1);
    const char* what = pressed ? "pressed lids" : "the generic head";
    EXPECT_EQ(DifferingPixels(renderer.get(), closed, Without(closed, kEyes), cam), 0) << what;
    // Open, the same comparison sees the eyeballs: the test can tell.
    EXPECT_GT(DifferingPixels(renderer.get(), head, Without(head, kEyes), cam), 100) << what;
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
  const Camera cam = FrameBox(ComputeBoundingBox(closed.V), View::kFront, 512, 512, 1.1);
  EXPECT_EQ(DifferingPixels(renderer.get(), closed, Without(closed, kEyes), cam), 0);
  // An open eye is left open: the generic head's own points give the generic head's lids.
  const Mesh open = fitter.Fit(fitter.controls());
  for (const char* side : {"_l", "_r"}) {
    const Eigen::RowVector3d eye = head_->mesh.V.row(
        head_->points[head_->FindPoint(std::string("upper_lid_center") + side)].vertex);
    for (int v : PartVertices(head_->mesh, {"skin"})) {
      if ((head_->mesh.V.row(v) - eye).norm() < 25) {
        ASSERT_LT((open.V.row(v) - head_->mesh.V.row(v)).norm(), 1e-6);
      }
    }
  }
}

TEST_F(Eyes, InnerLipPointsAcrossEachOtherCloseTheMouthWithNoTeethShowing) {
  HeadFitter fitter;
  ASSERT_TRUE(HeadFitter::Create(*head_, DirichletFfdOptions(), &fitter).ok());
  // The inner lower lip 1.2 mm above the inner upper lip, as dlib's points of a closed mouth
  // come out once calibrated.
  Eigen::MatrixXd targets = fitter.controls();
  for (const char* at : {"mid", "side_l", "side_r"}) {
    const int u = head_->FindPoint(std::string("lip_inner_upper_") + at),
              l = head_->FindPoint(std::string("lip_inner_lower_") + at);
    targets.row(l) = targets.row(u) + Eigen::RowVector3d(0, 1.2, 0);
  }
  const Mesh closed = fitter.Fit(targets);
  std::unique_ptr<OffscreenRenderer> renderer;
  ASSERT_TRUE(OffscreenRenderer::Create(&renderer).ok());
  const std::vector<std::string> teeth = {"teeth_upper", "teeth_lower"};
  for (const View view : {View::kFront, View::kThreeQuarter}) {
    const Camera cam = FrameBox(ComputeBoundingBox(closed.V), view, 512, 512, 1.1);
    EXPECT_EQ(DifferingPixels(renderer.get(), closed, Without(closed, teeth), cam), 0)
        << static_cast<int>(view);
  }
  // The jaw opened, the same comparison sees the teeth: the test can tell.
  MpaRig rig;
  ASSERT_TRUE(MpaRig::Create(*head_, closed, &rig).ok());
  Mesh open = closed;
  rig.Evaluate(Set(rig, {"open_jaw"}), &open.V);
  const Camera cam = FrameBox(ComputeBoundingBox(closed.V), View::kFront, 512, 512, 1.1);
  EXPECT_GT(DifferingPixels(renderer.get(), open, Without(open, teeth), cam), 100);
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
        continue;
      }
      // Where the closed lids meet: the closed upper lid's centre.
      const int centre =
          head_->FindPoint(names[0].back() == 'r' ? "upper_lid_center_r" : "upper_lid_center_l");
      const double meet = cam.Project(m.V.row(head_->points[centre].vertex).transpose()).y();
      EXPECT_NEAR(a.lid_line_y[1], meet, 0.08 * a.width_px) << names[0];
    }
  }
}

TEST_F(Eyes, TheIrisTakesThePhotosColour) {
  // The generic eye texture tinted brown: its iris has that mean, its pupil and sclera are kept.
  Mesh brown = head_->mesh;
  const int material = brown.parts[brown.FindPart("eye_l")].material;
  ASSERT_GE(material, 0);
  Image& tex = brown.materials[material].texture;
  const Image generic_tex = tex;
  const Eigen::Vector3d target(0.40, 0.24, 0.12);
  ASSERT_GT(TintIris(target, &tex), 1000);
  const int c = tex.width / 2;
  for (int ch = 0; ch < 3; ++ch) {
    EXPECT_EQ(tex.at(c, c, ch), generic_tex.at(c, c, ch));          // pupil
    EXPECT_EQ(tex.at(c, c / 4, ch), generic_tex.at(c, c / 4, ch));  // sclera
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int n = 0;
  for (int y = 0; y < tex.height; ++y)
    for (int x = 0; x < tex.width; ++x) {
      bool changed = false;
      for (int ch = 0; ch < 3; ++ch) changed |= tex.at(x, y, ch) != generic_tex.at(x, y, ch);
      if (!changed) continue;
      for (int ch = 0; ch < 3; ++ch) mean(ch) += tex.at(x, y, ch);
      ++n;
    }
  ASSERT_GT(n, 1000);
  EXPECT_LT((mean / n - target).cwiseAbs().maxCoeff(), 0.02);
  // Photographed, each eye's measured iris has the tint's hue (the light scales all channels),
  // and the generic head's own iris is told from it.
  std::unique_ptr<OffscreenRenderer> renderer;
  ASSERT_TRUE(OffscreenRenderer::Create(&renderer).ok());
  const int size = 768;
  const Camera cam = FrameBox(ComputeBoundingBox(brown.V), View::kFront, size, size, 1.1);
  const std::vector<std::string> right = {"eye_outer_corner_r", "upper_lid_outer_r",
                                          "upper_lid_inner_r",  "eye_inner_corner_r",
                                          "lower_lid_inner_r",  "lower_lid_outer_r"};
  std::array<Eigen::Vector2d, 6> px;
  for (int k = 0; k < 6; ++k) px[k] = cam.Project(head_->PointPosition(head_->FindPoint(right[k])));
  RenderResult photo, generic_photo;
  ASSERT_TRUE(renderer->Render(brown, cam, RenderOptions(), &photo).ok());
  ASSERT_TRUE(renderer->Render(head_->mesh, cam, RenderOptions(), &generic_photo).ok());
  const EyeAperture a = MeasureEyeAperture(photo.color, px),
                    g = MeasureEyeAperture(generic_photo.color, px);
  ASSERT_TRUE(a.iris_seen);
  ASSERT_TRUE(g.iris_seen);
  EXPECT_NEAR(a.iris_rgb.x() / a.iris_rgb.y(), target.x() / target.y(),
              0.2 * target.x() / target.y());
  EXPECT_NEAR(a.iris_rgb.z() / a.iris_rgb.y(), target.z() / target.y(),
              0.2 * target.z() / target.y());
  // The generic iris, brown within and blue without, is about grey.
  EXPECT_GT(a.iris_rgb.x() / a.iris_rgb.y(), 1.3 * g.iris_rgb.x() / g.iris_rgb.y());
}

}  // namespace
}  // namespace headclone
