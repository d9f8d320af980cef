#include "render/offscreen_renderer.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <thread>

#include "support/fixtures.h"

namespace headclone {
namespace {

class Renderer : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Status s = OffscreenRenderer::Create(&renderer_);
    ASSERT_TRUE(s.ok()) << s.message();
  }
  static void TearDownTestSuite() { renderer_.reset(); }
  static std::unique_ptr<OffscreenRenderer> renderer_;

  // Flat lighting: pixel colour == albedo.
  static RenderOptions Flat() {
    RenderOptions o;
    o.ambient = 1.0f;
    o.diffuse = 0.0f;
    o.samples = 1;
    o.background = {0, 0, 0};
    return o;
  }
};
std::unique_ptr<OffscreenRenderer> Renderer::renderer_;

TEST_F(Renderer, OptionDefaultsPassTheirCheck) { EXPECT_TRUE(RenderOptions().Check().ok()); }

TEST_F(Renderer, BoxSilhouetteAndDepthMatchTheCamera) {
  Mesh box = testing::MakeBox({-10, -5, -2}, {10, 5, 2});
  Camera cam;
  cam.width = 200;
  cam.height = 100;
  cam.rotation = ViewRotation(View::kFront);
  cam.pixels_per_unit = 4.0;  // box spans 80 x 40 pixels around the centre
  cam.distance = 50;
  RenderResult r;
  ASSERT_TRUE(renderer_->Render(box, cam, Flat(), &r).ok());
  int covered = 0;
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 200; ++x) covered += r.Covered(x, y);
  EXPECT_NEAR(covered, 80 * 40, 2 * (80 + 40));
  EXPECT_TRUE(r.Covered(100, 50));
  EXPECT_FALSE(r.Covered(100 - 45, 50));
  EXPECT_FALSE(r.Covered(100, 50 - 25));
  // The front face (z = 2) is 48 units in front of an eye at z = 50.
  EXPECT_NEAR(r.DepthAt(100, 50), 48.0, 0.05);
  EXPECT_NEAR(r.DepthAt(100, 50), cam.Depth({0, 0, 2}), 0.05);
  EXPECT_FLOAT_EQ(r.color.at(5, 5, 0), 0.f);         // background
  EXPECT_NEAR(r.color.at(100, 50, 0), 0.8f, 0.01f);  // default grey material
}

// A slanted edge: one sample gives pixels that are either the box or the backdrop; the default
// anti-aliasing blends the pixels the edge crosses. (A one-sample multisampled renderbuffer is
// 4x on llvmpipe, which blended both.)
TEST_F(Renderer, OneSampleDrawsHardEdgesAndTheDefaultBlendsThem) {
  Mesh box = testing::MakeBox({-10, -10, -2}, {10, 10, 2});
  Camera cam;
  cam.width = cam.height = 100;
  cam.rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                 ViewRotation(View::kFront);
  cam.pixels_per_unit = 3.0;
  cam.distance = 50;
  auto blended = [&](int samples) {
    RenderOptions o = Flat();
    o.samples = samples;
    RenderResult r;
    EXPECT_TRUE(renderer_->Render(box, cam, o, &r).ok());
    int n = 0;
    for (int y = 0; y < 100; ++y)
      for (int x = 0; x < 100; ++x) {
        const float v = r.color.at(x, y, 0);
        n += v > 0.02f && v < 0.78f;  // neither backdrop (0) nor the grey box (0.8)
      }
    return n;
  };
  EXPECT_EQ(blended(1), 0);
  EXPECT_GT(blended(4), 100);  // the four edges, each about 60 pixels long
}

TEST_F(Renderer, TexturesAppearUprightAndUnflipped) {
  Mesh quad = testing::MakeQuad(1.0);
  Material mat;
  mat.name = "checker";
  mat.base_color = {1, 1, 1};
  mat.texture = testing::MakeChecker(64, 64, 4);  // red cell at the image's top-left
  quad.materials = {mat};
  quad.parts[0].material = 0;
  Camera cam = FrameBox(ComputeBoundingBox(quad.V), View::kFront, 128, 128, 1.0);
  RenderResult r;
  ASSERT_TRUE(renderer_->Render(quad, cam, Flat(), &r).ok());
  // The texture's top-left cell (red) lands at the image's top-left (u=0, v=1 corner).
  EXPECT_GT(r.color.at(8, 8, 0), 0.8f);
  EXPECT_LT(r.color.at(8, 8, 1), 0.2f);
  // Centre of cell (1,0): colour b (0.1, 0.2, 0.6).
  EXPECT_NEAR(r.color.at(48, 16, 2), 0.6f, 0.03f);
  // Bottom-right cell (3,3) is colour a.
  EXPECT_NEAR(r.color.at(120, 120, 0), 0.9f, 0.03f);
}

TEST_F(Renderer, SideViewShowsTheNoseToImageLeft) {
  // A "head" sphere with a "nose" box at +z: from the subject's left the nose points left.
  Mesh head = testing::MakeUvSphere(50, 16, 24);
  AppendMesh(testing::MakeBox({-5, -5, 45}, {5, 5, 70}), &head);
  Camera cam = FrameBox(ComputeBoundingBox(head.V), View::kSide, 200, 200, 1.3);
  RenderResult r;
  ASSERT_TRUE(renderer_->Render(head, cam, Flat(), &r).ok());
  const Eigen::Vector2d nose = cam.Project({0, 0, 65});
  const Eigen::Vector2d back = cam.Project({0, 0, -55});
  EXPECT_LT(nose.x(), 100);
  EXPECT_GT(back.x(), 100);
  EXPECT_TRUE(r.Covered(static_cast<int>(nose.x()), static_cast<int>(nose.y())));
  EXPECT_FALSE(r.Covered(static_cast<int>(back.x()), static_cast<int>(back.y())));
}

TEST_F(Renderer, ProjectedPointsLandOnTheirRenderedSpheres) {
  const Eigen::Vector3d p(30, -20, 10);
  Mesh ball = testing::MakeUvSphere(3, 12, 16, p);
  Mesh scene = testing::MakeBox({-60, -60, -60}, {-59, -59, -59});  // widens the frame
  AppendMesh(ball, &scene);
  for (bool perspective : {false, true}) {
    Camera cam = FrameBox(BoundingBox{{-60, -60, -60}, {60, 60, 60}}, View::kThreeQuarter, 300, 300,
                          1.1, perspective);
    RenderResult r;
    ASSERT_TRUE(renderer_->Render(scene, cam, Flat(), &r).ok());
    double sx = 0, sy = 0;
    int n = 0;
    for (int y = 0; y < 300; ++y)
      for (int x = 0; x < 300; ++x)
        if (r.Covered(x, y) && std::hypot(x - 150.0, y - 150.0) < 140 &&
            (Eigen::Vector2d(x + 0.5, y + 0.5) - cam.Project(p)).norm() < 20) {
          sx += x + 0.5;
          sy += y + 0.5;
          ++n;
        }
    ASSERT_GT(n, 10);
    EXPECT_NEAR(sx / n, cam.Project(p).x(), 0.75) << "perspective " << perspective;
    EXPECT_NEAR(sy / n, cam.Project(p).y(), 0.75) << "perspective " << perspective;
  }
}

TEST_F(Renderer, LambertShadingDarkensFacesTurnedAwayFromTheLight) {
  Mesh s = testing::MakeUvSphere(10, 24, 32);
  Camera cam = FrameBox(ComputeBoundingBox(s.V), View::kFront, 100, 100, 1.1);
  RenderOptions o;
  o.samples = 1;
  o.ambient = 0.1f;
  o.diffuse = 0.9f;
  o.light_direction = {1, 0, 0};  // light from the right
  RenderResult r;
  ASSERT_TRUE(renderer_->Render(s, cam, o, &r).ok());
  EXPECT_GT(r.color.at(80, 50, 0), r.color.at(20, 50, 0) + 0.3f);
  EXPECT_NEAR(r.color.at(20, 50, 0), 0.1f * 0.8f, 0.03f);  // ambient only on the dark side
}

TEST_F(Renderer, AlbedoOfTheSamePassIsTheUnlitRenderAndCullingDropsBackFaces) {
  Mesh s = testing::MakeUvSphere(10, 24, 32);
  Material mat;
  mat.name = "checker";
  mat.base_color = {1, 1, 1};
  mat.texture = testing::MakeChecker(64, 64, 4);
  s.materials = {mat};
  s.parts[0].material = 0;
  Camera cam = FrameBox(ComputeBoundingBox(s.V), View::kFront, 96, 96, 1.1);
  RenderOptions lit;
  lit.albedo = true;
  RenderResult both, flat;
  ASSERT_TRUE(renderer_->Render(s, cam, lit, &both).ok());
  RenderOptions unlit = lit;
  unlit.albedo = false;
  unlit.ambient = 1, unlit.diffuse = 0;
  ASSERT_TRUE(renderer_->Render(s, cam, unlit, &flat).ok());
  ASSERT_EQ(both.albedo.width, 96);
  EXPECT_LT(testing::MaxAbsDifference(both.albedo, flat.color), 1.5f / 255);
  EXPECT_GT(testing::MaxAbsDifference(both.color, flat.color), 0.2f);  // the lit one is shaded
  EXPECT_TRUE(flat.albedo.empty());
  // The front half of the sphere alone, seen from behind with culling: nothing but backdrop.
  Mesh half = s;
  std::vector<int> keep;
  for (int f = 0; f < s.num_faces(); ++f)
    if (s.V(s.F(f, 0), 2) + s.V(s.F(f, 1), 2) + s.V(s.F(f, 2), 2) > 0) keep.push_back(f);
  half.F.resize(keep.size(), 3);
  half.FUV.resize(keep.size(), 3);
  for (size_t i = 0; i < keep.size(); ++i) {
    half.F.row(i) = s.F.row(keep[i]);
    half.FUV.row(i) = s.FUV.row(keep[i]);
  }
  half.face_part = Eigen::VectorXi::Zero(keep.size());
  const Camera back = FrameBox(ComputeBoundingBox(s.V), View::kBack, 64, 64, 1.1);
  RenderOptions cull;
  cull.cull_back_faces = true;
  RenderResult seen, culled;
  ASSERT_TRUE(renderer_->Render(half, back, RenderOptions(), &seen).ok());
  ASSERT_TRUE(renderer_->Render(half, back, cull, &culled).ok());
  EXPECT_TRUE(seen.Covered(32, 32));
  EXPECT_FALSE(culled.Covered(32, 32));
}

TEST_F(Renderer, BadSizesAndOptionsAreRejected) {
  Mesh box = testing::MakeBox({0, 0, 0}, {1, 1, 1});
  Camera cam;
  cam.width = 0;
  RenderResult r;
  EXPECT_EQ(renderer_->Render(box, cam, RenderOptions(), &r).code(), StatusCode::kInvalidArgument);
  RenderOptions o;
  o.samples = 0;
  EXPECT_FALSE(o.Check().ok());
}

TEST(Overlay, DiscsAndLinesPaintWhereAsked) {
  Image img(50, 50, 3, 0.f);
  DrawDisc(&img, {10.5, 10.5}, 3, {1, 0, 0});
  EXPECT_FLOAT_EQ(img.at(10, 10, 0), 1.f);
  EXPECT_FLOAT_EQ(img.at(20, 20, 0), 0.f);
  DrawLine(&img, {0, 40}, {50, 40}, 2, {0, 1, 0});
  EXPECT_GT(img.at(25, 39, 1), 0.9f);
  EXPECT_FLOAT_EQ(img.at(25, 30, 1), 0.f);
  Image both = HorizontalConcat({img, Image(10, 20, 3, 1.f)}, {0.5f, 0.5f, 0.5f});
  EXPECT_EQ(both.width, 60);
  EXPECT_FLOAT_EQ(both.at(55, 10, 0), 1.f);
  EXPECT_FLOAT_EQ(both.at(55, 30, 0), 0.5f);
}

}  // namespace
}  // namespace headclone

namespace headclone {
namespace {
TEST(RendererLifetime, TwoRenderersInOneProcessOutliveEachOther) {
  std::unique_ptr<OffscreenRenderer> a, b;
  ASSERT_TRUE(OffscreenRenderer::Create(&a).ok());
  ASSERT_TRUE(OffscreenRenderer::Create(&b).ok());
  a.reset();
  Mesh box = testing::MakeBox({0, 0, 0}, {1, 1, 1});
  RenderResult r;
  EXPECT_TRUE(
      b->Render(box, FrameBox(ComputeBoundingBox(box.V), View::kFront, 32, 32), RenderOptions(), &r)
          .ok());
}

// Mesa's software EGL device gives a second display (a second screen, with a rasterizer of its
// own); a machine without one has the surfaceless display only. Renders are the same on each,
// also while renderers on the displays render at once from two threads.
TEST(RendererDisplays, EveryDisplayRendersTheSameImageAlsoAtOnce) {
  const int displays = OffscreenRenderer::Displays();
  ASSERT_GE(displays, 1);
  ASSERT_LE(displays, 2);
  std::unique_ptr<OffscreenRenderer> none;
  EXPECT_EQ(OffscreenRenderer::Create(&none, displays).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(OffscreenRenderer::Create(&none, -1).code(), StatusCode::kInvalidArgument);

  const Mesh head = testing::MakeTwoPartTexturedMesh();
  const Camera cam = FrameBox(ComputeBoundingBox(head.V), View::kThreeQuarter, 160, 120, 1.1);
  RenderOptions o;
  o.albedo = true;
  auto same = [](const RenderResult& a, const RenderResult& b) {
    return a.color.pixels == b.color.pixels && a.albedo.pixels == b.albedo.pixels &&
           a.depth == b.depth;
  };
  std::unique_ptr<OffscreenRenderer> first;
  ASSERT_TRUE(OffscreenRenderer::Create(&first, 0).ok());
  RenderResult reference;
  ASSERT_TRUE(first->Render(head, cam, o, &reference).ok());
  ASSERT_GT(reference.color.pixels.size(), 0u);
  first.reset();

  std::vector<int> mismatches(2, -1);
  auto render_many = [&](int thread) {
    std::unique_ptr<OffscreenRenderer> r;
    if (!OffscreenRenderer::Create(&r, thread % displays).ok()) return;
    int bad = 0;
    for (int i = 0; i < 12; ++i) {
      RenderResult rr;
      bad += !r->Render(head, cam, o, &rr).ok() || !same(rr, reference);
    }
    mismatches[thread] = bad;
  };
  std::thread a(render_many, 0), b(render_many, 1);
  a.join();
  b.join();
  EXPECT_EQ(mismatches[0], 0);
  EXPECT_EQ(mismatches[1], 0);
}

}  // namespace
}  // namespace headclone
