// MPAs, FAP streams, expressions and scripts on the generic head and on synthetic subjects.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <thread>

#include "animation/animation_script.h"
#include "animation/expressions.h"
#include "animation/fap_mapper.h"
#include "animation/mpa_rig.h"
#include "core/mesh_io.h"
#include "render/offscreen_renderer.h"
#include "support/fixtures.h"
#include "support/generic_head_suite.h"
#include "viewer/viewer.h"

namespace headclone {
namespace {

class Animation : public testing::GenericHeadSuite {
 protected:
  static Eigen::VectorXd Only(const MpaRig& rig, const std::string& mpa, double w) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(rig.num_mpas());
    v[rig.FindMpa(mpa)] = w;
    return v;
  }
  Eigen::Vector3d Point(const Eigen::MatrixXd& V, const std::string& name) const {
    return V.row(head_->points[head_->FindPoint(name)].vertex).transpose();
  }
  static std::string XfaceFap(const std::string& name) {
    const std::string dir = testing::SharedDataDir();
    return dir.empty() ? "" : dir + "/animation/xface/" + name + ".fap";
  }
};

TEST_F(Animation, IntensityZeroGivesTheNeutralHeadExactly) {
  MpaRig rig;
  ASSERT_TRUE(MpaRig::Create(*head_, head_->mesh, &rig).ok());
  ASSERT_EQ(rig.num_mpas(), static_cast<int>(head_->mpas.size()));
  Eigen::MatrixXd V;
  rig.Evaluate(Eigen::VectorXd::Zero(rig.num_mpas()), &V);
  EXPECT_EQ((V - head_->mesh.V).cwiseAbs().maxCoeff(), 0.0);
  // After a pose, zero again restores every vertex bit for bit.
  rig.Evaluate(Eigen::VectorXd::Constant(rig.num_mpas(), 0.7), &V);
  EXPECT_GT((V - head_->mesh.V).cwiseAbs().maxCoeff(), 1.0);
  rig.Evaluate(Eigen::VectorXd::Zero(rig.num_mpas()), &V);
  EXPECT_EQ((V - head_->mesh.V).cwiseAbs().maxCoeff(), 0.0);
}

TEST_F(Animation, TwoThreadsSharingOneRigGetTheirOwnResults) {
  MpaRig rig;
  ASSERT_TRUE(MpaRig::Create(*head_, head_->mesh, &rig).ok());
  // Each thread plays its own intensities; every result must equal the one computed alone.
  std::vector<Eigen::VectorXd> w(2);
  std::vector<Eigen::MatrixXd> alone(2);
  for (int t = 0; t < 2; ++t) {
    w[t] = Eigen::VectorXd::Constant(rig.num_mpas(), t == 0 ? 0.9 : -0.6);
    rig.Evaluate(w[t], &alone[t]);
  }
  ASSERT_GT((alone[0] - alone[1]).cwiseAbs().maxCoeff(), 1.0);
  std::vector<int> wrong(2, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t) {
    threads.emplace_back([&, t]() {
      Eigen::MatrixXd V;
      for (int k = 0; k < 300; ++k) {
        rig.Evaluate(w[t], &V);
        wrong[t] += V != alone[t];
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(wrong[0], 0);
  EXPECT_EQ(wrong[1], 0);
}

TEST_F(Animation, EachActionMovesOnlyItsRegionAndItsDriverTheRightWay) {
  MpaRig rig;
  ASSERT_TRUE(MpaRig::Create(*head_, head_->mesh, &rig).ok());
  const Eigen::MatrixXd& V0 = head_->mesh.V;
  struct Expect {
    const char* mpa;
    const char* point;
    Eigen::Vector3d direction;  // where the driver must go (positive component)
    const char* still;          // a point that must not move
  };
  const Expect cases[] = {
      {"raise_cornerlip_l", "lip_corner_l", Eigen::Vector3d::UnitY(), "brow_inner_l"},
      {"raise_cornerlip_r", "lip_corner_r", Eigen::Vector3d::UnitY(), "lip_corner_l"},
      {"stretch_cornerlip_l", "lip_corner_l", Eigen::Vector3d::UnitX(), "nose_tip"},
      {"raise_inner_brow_l", "brow_inner_l", Eigen::Vector3d::UnitY(), "chin_bottom"},
      {"raise_outer_brow_r", "brow_outer_r", Eigen::Vector3d::UnitY(), "brow_outer_l"},
      {"open_jaw", "chin_bottom", -Eigen::Vector3d::UnitY(), "nasion"},
      {"close_upper_lid_l", "upper_lid_center_l", -Eigen::Vector3d::UnitY(), "upper_lid_center_r"},
      {"wrinkle_nose", "nose_wing_l", Eigen::Vector3d::UnitY(), "chin_bottom"},
      {"puff_cheek_l", "cheek_center_l", Eigen::Vector3d::UnitX(), "cheek_center_r"},
  };
  for (const Expect& e : cases) {
    Eigen::MatrixXd V;
    rig.Evaluate(Only(rig, e.mpa, 1.0), &V);
    const Eigen::Vector3d d = Point(V, e.point) - Point(V0, e.point);
    EXPECT_GT(d.dot(e.direction), 1.0) << e.mpa << " moves " << e.point << " by " << d.transpose();
    EXPECT_LT((Point(V, e.still) - Point(V0, e.still)).norm(), 1e-9)
        << e.mpa << " moves " << e.still;
    // Nothing outside the action's own vertices moves.
    const Mpa& m = head_->mpas[rig.FindMpa(e.mpa)];
    std::vector<bool> own(V.rows(), false);
    for (int v : m.vertices) own[v] = true;
    for (const auto& r : m.rotations)
      for (int v : r.vertices) own[v] = true;
    double outside = 0;
    for (int v = 0; v < V.rows(); ++v)
      if (!own[v]) outside = std::max(outside, (V.row(v) - V0.row(v)).norm());
    EXPECT_EQ(outside, 0.0) << e.mpa;
  }
}

TEST_F(Animation, ActionsScaleWithTheHeadsFapu) {
  RandomSubject s;
  ASSERT_TRUE(generator_->Make(3, {}, &s).ok());
  // The same subject scaled by 1.2 has 1.2x the FAPU and 1.2x the displacements.
  Mesh big = s.mesh;
  big.V *= 1.2;
  MpaRig a, b;
  ASSERT_TRUE(MpaRig::Create(*head_, s.mesh, &a).ok());
  ASSERT_TRUE(MpaRig::Create(*head_, big, &b).ok());
  const auto fa = MeasureFapu(*head_, s.mesh), fb = MeasureFapu(*head_, big);
  EXPECT_NEAR(fb.at("MW") / fa.at("MW"), 1.2, 1e-9);
  for (const char* mpa : {"raise_cornerlip_l", "open_jaw", "raise_inner_brow_r"}) {
    const Eigen::MatrixXd da = a.MorphTarget(a.FindMpa(mpa)), db = b.MorphTarget(b.FindMpa(mpa));
    EXPECT_NEAR(db.norm() / da.norm(), 1.2, 1e-6) << mpa;
  }
  // The generic head's own FAPU are its FAPU0.
  const auto f0 = MeasureFapu(*head_, head_->mesh);
  EXPECT_NEAR(f0.at("ES"), head_->fapu0.at("ES0"), 1e-9);
  EXPECT_NEAR(f0.at("MNS"), head_->fapu0.at("MNS0"), 1e-9);
}

TEST_F(Animation, FapStreamsParseAndJoyRaisesBothLipCorners) {
  const std::string path = XfaceFap("joy");
  if (path.empty() || !std::filesystem::exists(path)) GTEST_SKIP() << "no ../shared/data";
  FapStream stream;
  ASSERT_TRUE(ReadFapStream(path, &stream).ok());
  EXPECT_EQ(stream.num_frames(), 108);
  EXPECT_DOUBLE_EQ(stream.fps, 25);
  FapMapper mapper;
  ASSERT_TRUE(FapMapper::Create(*head_, &mapper).ok());
  const Eigen::MatrixXd w = SampleFapStream(mapper, stream);
  MpaRig rig;
  ASSERT_TRUE(MpaRig::Create(*head_, head_->mesh, &rig).ok());
  // The frame where the lip corners rise most: both corners up, the forehead still.
  double best = 0;
  Eigen::MatrixXd V, best_V;
  for (int f = 0; f < w.rows(); ++f) {
    rig.Evaluate(w.row(f).transpose(), &V);
    const double up =
        std::min(Point(V, "lip_corner_l").y() - Point(head_->mesh.V, "lip_corner_l").y(),
                 Point(V, "lip_corner_r").y() - Point(head_->mesh.V, "lip_corner_r").y());
    if (up > best) best = up, best_V = V;
  }
  EXPECT_GT(best, 1.0);  // mm
  EXPECT_LT((Point(best_V, "hairline_mid") - Point(head_->mesh.V, "hairline_mid")).norm(), 1e-9);
  // All eight Xface streams read.
  for (const char* n : {"anger", "beg", "disgust", "fear", "happy-for", "hate", "pride"})
    EXPECT_TRUE(ReadFapStream(XfaceFap(n), &stream).ok()) << n;
}

TEST_F(Animation, MalformedFapStreamsNameTheLine) {
  FapStream s;
  Status st = ParseFapStream("", "x.fap", &s);
  EXPECT_FALSE(st.ok());
  st = ParseFapStream("2.1 t 25 2\n" + std::string(68 * 2, ' ') + "\n", "x.fap", &s);
  EXPECT_NE(st.message().find("x.fap:2"), std::string::npos) << st.message();
  std::string mask(135, ' ');
  for (int i = 0; i < 68; ++i) mask[2 * i] = i == 2 ? '1' : '0';
  st = ParseFapStream("2.1 t 25 1\n" + mask + "\n0 5 6\n", "x.fap", &s);
  EXPECT_NE(st.message().find("x.fap:3"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("asks for 2"), std::string::npos) << st.message();
  ASSERT_TRUE(ParseFapStream("2.1 t 25 1\n" + mask + "\n0 120\n", "x.fap", &s).ok());
  EXPECT_EQ(s.values(0, 3), 120);
  EXPECT_TRUE(std::isnan(s.values(0, 4)));
  EXPECT_FALSE(ParseFapStream("2.1 t 25 1\n" + mask + "\n0 x\n", "x.fap", &s).ok());
}

TEST_F(Animation, ScriptsAddKeysWithEasingAndRejectNonsense) {
  AnimationScript s;
  ASSERT_TRUE(ParseAnimationScript(*head_,
                                   "# a smile, then a jaw drop\n"
                                   "0.0 2.0 joy 1.0\n"
                                   "1.0 1.0 open_jaw 0.5 linear\n",
                                   "s.txt", &s)
                  .ok());
  EXPECT_DOUBLE_EQ(s.length, 2.0);
  Eigen::VectorXd w, joy;
  ASSERT_TRUE(PoseIntensities(*head_, "joy", &joy));
  s.Evaluate(0.0, &w);
  EXPECT_EQ(w.norm(), 0.0);  // keys rise from 0
  s.Evaluate(0.7, &w);
  EXPECT_NEAR((w - joy).norm(), 0.0, 1e-12);  // held
  const int jaw = [&] {
    for (size_t i = 0; i < head_->mpas.size(); ++i)
      if (head_->mpas[i].name == "open_jaw") return static_cast<int>(i);
    return -1;
  }();
  s.Evaluate(1.5, &w);
  EXPECT_NEAR(w[jaw], joy[jaw] + 0.5, 1e-12);
  s.Evaluate(1.15, &w);  // linear ramp, half way up (ramp = 0.3 s)
  EXPECT_NEAR(w[jaw], joy[jaw] + 0.25, 1e-9);
  for (const char* bad : {"0 1 grin 1\n", "0 0 joy 1\n", "0 1 joy\n", "0 1 joy 1 bouncy\n", ""}) {
    const Status st = ParseAnimationScript(*head_, bad, "bad.txt", &s);
    EXPECT_FALSE(st.ok()) << bad;
  }
  const Status st = ParseAnimationScript(*head_, "0 1 joy 1\n\n0 1 grin 1\n", "bad.txt", &s);
  EXPECT_NE(st.message().find("bad.txt:3"), std::string::npos) << st.message();
  // Every expression and viseme names real MPAs.
  for (const auto* table : {&Expressions(), &Visemes()})
    for (const NamedPose& p : *table)
      for (const auto& [mpa, v] : p.intensities) {
        bool found = false;
        for (const Mpa& m : head_->mpas) found |= m.name == mpa;
        EXPECT_TRUE(found) << p.name << ": " << mpa;
      }
  EXPECT_EQ(Expressions().size(), 7u);
  EXPECT_EQ(Visemes().size(), 15u);
}

TEST_F(Animation, GlbMorphTargetsReproduceTheCpuDeformation) {
  RandomSubject s;
  ASSERT_TRUE(generator_->Make(2, {}, &s).ok());
  MpaRig rig;
  ASSERT_TRUE(MpaRig::Create(*head_, s.mesh, &rig).ok());
  Mesh m = s.mesh;
  m.morph_targets = rig.MorphTargets();
  testing::TempDir dir;
  ASSERT_TRUE(WriteMesh(dir.path("h.glb"), m).ok());
  Mesh back;
  ASSERT_TRUE(ReadMesh(dir.path("h.glb"), &back).ok());
  MpaRig linear;
  ASSERT_TRUE(MpaRig::FromMorphTargets(*head_, back, &linear).ok());
  // Displacement actions: exact (to float precision). Rotations: linearized at intensity 1,
  // exact there.
  Eigen::MatrixXd Vc, Vg;
  for (const char* mpa : {"raise_cornerlip_l", "squeeze_brows", "open_jaw", "look_left"}) {
    rig.Evaluate(Only(rig, mpa, 1.0), &Vc);
    linear.Evaluate(Only(linear, mpa, 1.0), &Vg);
    // Compare through positions: the glb splits vertices at texture seams.
    double worst = 0;
    for (int v = 0; v < back.num_vertices(); ++v) {
      int nearest = 0;
      double dn = 1e300;
      for (int u = 0; u < s.mesh.num_vertices(); ++u) {
        const double d = (back.V.row(v) - s.mesh.V.row(u)).squaredNorm();
        if (d < dn) dn = d, nearest = u;
      }
      worst = std::max(worst, (Vg.row(v) - Vc.row(nearest)).norm());
      if (v > 400) break;  // a sample is enough (brute force nearest)
    }
    EXPECT_LT(worst, 1e-3) << mpa;
  }
}

TEST_F(Animation, ARenderedJoyFrameDiffersFromNeutralAtTheMouthOnly) {
  std::unique_ptr<OffscreenRenderer> renderer;
  ASSERT_TRUE(OffscreenRenderer::Create(&renderer).ok());
  MpaRig rig;
  ASSERT_TRUE(MpaRig::Create(*head_, head_->mesh, &rig).ok());
  Eigen::VectorXd joy;
  ASSERT_TRUE(PoseIntensities(*head_, "joy", &joy));
  const Camera cam = FrameBox(ComputeBoundingBox(head_->mesh.V), View::kFront, 256, 256, 1.1);
  Mesh m = head_->mesh;
  RenderResult neutral, smile;
  ASSERT_TRUE(renderer->Render(m, cam, RenderOptions(), &neutral).ok());
  rig.Evaluate(joy, &m.V);
  m.N.resize(0, 3);
  ASSERT_TRUE(renderer->Render(m, cam, RenderOptions(), &smile).ok());
  auto diff_in = [&](const Eigen::Vector3d& center, double radius) {
    const Eigen::Vector2d c = cam.Project(center);
    double sum = 0;
    int n = 0;
    for (int y = 0; y < 256; ++y)
      for (int x = 0; x < 256; ++x) {
        if ((Eigen::Vector2d(x + 0.5, y + 0.5) - c).norm() > radius) continue;
        for (int ch = 0; ch < 3; ++ch)
          sum += std::abs(smile.color.at(x, y, ch) - neutral.color.at(x, y, ch));
        ++n;
      }
    return sum / std::max(1, n);
  };
  const Eigen::Vector3d mouth = Point(head_->mesh.V, "lip_corner_l");
  const Eigen::Vector3d forehead = Point(head_->mesh.V, "hairline_mid") - Eigen::Vector3d(0, 15, 0);
  EXPECT_GT(diff_in(mouth, 12), 0.02);
  EXPECT_LT(diff_in(forehead, 12), 0.002);
}

TEST_F(Animation, TheGenericHeadWithMpaTargetsAndAFapClipValidates) {
  if (const std::string why = testing::GltfValidatorMissing(); !why.empty()) GTEST_SKIP() << why;
  MpaRig rig;
  ASSERT_TRUE(MpaRig::Create(*head_, head_->mesh, &rig).ok());
  AnimationScript script;
  ASSERT_TRUE(
      ParseAnimationScript(*head_, "0 1 surprise 1\n0.5 1 viseme_o 1\n", "s", &script).ok());
  const Eigen::MatrixXd w = SampleScript(script, 25, rig.num_mpas());
  Mesh m = head_->mesh;
  m.morph_targets = rig.MorphTargets();
  m.animations = {MpaClip(rig, w, 25, m.morph_targets, "s")};
  testing::TempDir dir;
  ASSERT_TRUE(WriteMesh(dir.path("a.glb"), m).ok());
  const nlohmann::json r = testing::ValidateGlb(dir.path("a.glb"));
  ASSERT_TRUE(r.is_object());
  EXPECT_EQ(r["errors"], 0) << r["messages"].dump(1);
  Mesh back;
  ASSERT_TRUE(ReadMesh(dir.path("a.glb"), &back).ok());
  ASSERT_EQ(back.morph_targets.size(), head_->mpas.size());
  EXPECT_EQ(back.morph_targets[0].name, head_->mpas[0].name);
  ASSERT_EQ(back.animations.size(), 1u);
  EXPECT_EQ(back.animations[0].weights.rows(), w.rows());
}

TEST_F(Animation, PseudoMusclesAreFfdLatticesThatReproduceTheGenericTable) {
  MpaRig rig;
  ASSERT_TRUE(MpaRig::Create(*head_, head_->mesh, &rig).ok());
  for (const Mpa& m : head_->mpas) {
    if (m.kind != "displace") continue;
    const int i = rig.FindMpa(m.name);
    const Eigen::MatrixXd dV = rig.MorphTarget(i);
    // Fit quality over the region, and at the driver point.
    double err = 0, norm = 0;
    for (size_t k = 0; k < m.vertices.size(); ++k) {
      err += (dV.row(m.vertices[k]).transpose() - m.displacements[k]).squaredNorm();
      norm += m.displacements[k].squaredNorm();
    }
    // Measured: 0.7 % (lower_lower_lip) to 18 % (wrinkle_nose); press_lips, whose lips move
    // toward each other, gets two muscles.
    EXPECT_LT(std::sqrt(err / norm), 0.25) << m.name;
    // The rig's precomputed offsets are each muscle's FFD.
    ASSERT_FALSE(rig.muscles(i).empty());
    for (size_t k = 0; k < m.vertices.size(); k += 37) {
      const MuscleLattice& l = rig.muscles(i)[rig.muscle_of_vertex(i)[k]];
      const Eigen::Vector3d X = head_->mesh.V.row(m.vertices[k]).transpose();
      EXPECT_LT((MuscleFfd(l, X, 1.0) - X - dV.row(m.vertices[k]).transpose()).norm(), 1e-4);
    }
  }
}

TEST(Playback, AdvancesLoopsScrubsAndFallsBackToTheSliders) {
  Playback p;
  p.manual = Eigen::VectorXd::Constant(2, 0.25);
  EXPECT_EQ(p.Current(), p.manual);  // no clip: the sliders
  p.clip.resize(3, 2);
  p.clip << 0, 0, 1, 2, 0, 0;
  p.fps = 10;
  EXPECT_DOUBLE_EQ(p.length(), 0.2);
  p.time = 0.05;
  EXPECT_NEAR((p.Current() - Eigen::Vector2d(0.5, 1.0)).norm(), 0, 1e-12);  // between frames
  p.Advance(1.0);
  EXPECT_DOUBLE_EQ(p.time, 0.05);  // paused: no motion
  p.playing = true;
  p.Advance(0.2);
  EXPECT_NEAR(p.time, 0.05, 1e-12);  // looped once around
  p.loop = false;
  p.Advance(1.0);
  EXPECT_DOUBLE_EQ(p.time, 0.2);
  EXPECT_FALSE(p.playing);  // stopped at the end
}

}  // namespace
}  // namespace headclone
