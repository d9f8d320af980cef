// The ARKit blendshapes and Oculus visemes made from the MPAs (animation/blendshapes.h): names,
// sides, signs, the regions they move, and their round trip through head.glb.
#include <gtest/gtest.h>

#include <set>

#include "animation/blendshapes.h"
#include "animation/expressions.h"
#include "core/mesh_io.h"
#include "support/fixtures.h"
#include "support/generic_head_suite.h"

namespace headclone {
namespace {

// ARFaceAnchor.BlendShapeLocation's 52 names (Apple's ARKit documentation), in Live Link Face's
// order.
const std::vector<std::string> kArkit52 = {
    "eyeBlinkLeft",      "eyeLookDownLeft",    "eyeLookInLeft",
    "eyeLookOutLeft",    "eyeLookUpLeft",      "eyeSquintLeft",
    "eyeWideLeft",       "eyeBlinkRight",      "eyeLookDownRight",
    "eyeLookInRight",    "eyeLookOutRight",    "eyeLookUpRight",
    "eyeSquintRight",    "eyeWideRight",       "jawForward",
    "jawLeft",           "jawRight",           "jawOpen",
    "mouthClose",        "mouthFunnel",        "mouthPucker",
    "mouthLeft",         "mouthRight",         "mouthSmileLeft",
    "mouthSmileRight",   "mouthFrownLeft",     "mouthFrownRight",
    "mouthDimpleLeft",   "mouthDimpleRight",   "mouthStretchLeft",
    "mouthStretchRight", "mouthRollLower",     "mouthRollUpper",
    "mouthShrugLower",   "mouthShrugUpper",    "mouthPressLeft",
    "mouthPressRight",   "mouthLowerDownLeft", "mouthLowerDownRight",
    "mouthUpperUpLeft",  "mouthUpperUpRight",  "browDownLeft",
    "browDownRight",     "browInnerUp",        "browOuterUpLeft",
    "browOuterUpRight",  "cheekPuff",          "cheekSquintLeft",
    "cheekSquintRight",  "noseSneerLeft",      "noseSneerRight",
    "tongueOut"};

class Blendshapes : public testing::GenericHeadSuite {
 protected:
  void SetUp() override {
    ASSERT_TRUE(generator_->Make(3, {}, &subject_).ok());
    ASSERT_TRUE(MpaRig::Create(*head_, subject_.mesh, &rig_).ok());
    targets_ = BlendshapeTargets(*head_, rig_, BlendshapeSet::kArkit);
  }
  const MorphTarget& Target(const std::string& name) const {
    for (const MorphTarget& t : targets_)
      if (t.name == name) return t;
    ADD_FAILURE() << "no target " << name;
    return targets_.front();
  }
  Eigen::Vector3d Moved(const std::string& target, const std::string& point) const {
    return Target(target).dV.row(head_->points[head_->FindPoint(point)].vertex).transpose();
  }
  // The rig's head at `mpa` = `w` minus the neutral head.
  Eigen::MatrixXd Pose(const std::string& mpa, double w) const {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(rig_.num_mpas());
    x[rig_.FindMpa(mpa)] = w;
    Eigen::MatrixXd V;
    rig_.Evaluate(x, &V);
    return V - rig_.neutral();
  }
  RandomSubject subject_;
  MpaRig rig_;
  std::vector<MorphTarget> targets_;
};

TEST_F(Blendshapes, ArkitNamesAreApplesEachOnceAndTheOnesNotBuiltAreListed) {
  std::set<std::string> built, missing;
  for (const BlendshapeRecipe& r : ArkitRecipes()) EXPECT_TRUE(built.insert(r.name).second);
  for (const auto& [name, why] : ArkitMissing()) {
    EXPECT_TRUE(missing.insert(name).second);
    EXPECT_FALSE(why.empty());
    EXPECT_EQ(built.count(name), 0u) << name;
  }
  const std::set<std::string> apple(kArkit52.begin(), kArkit52.end());
  ASSERT_EQ(apple.size(), 52u);
  std::set<std::string> all = built;
  all.insert(missing.begin(), missing.end());
  EXPECT_EQ(all, apple);
  EXPECT_EQ(built.size(), 38u);
  // The set written: 25 MPAs, the built ARKit names and the 15 visemes, every name once.
  ASSERT_EQ(targets_.size(), head_->mpas.size() + built.size() + 15);
  std::set<std::string> names;
  for (const MorphTarget& t : targets_) EXPECT_TRUE(names.insert(t.name).second) << t.name;
  EXPECT_EQ(names.count("viseme_sil"), 1u);
  EXPECT_EQ(Target("viseme_sil").dV.cwiseAbs().maxCoeff(), 0.0);  // the neutral face
  ASSERT_EQ(OculusVisemes().size(), 15u);
  for (const char* v :
       {"viseme_PP", "viseme_FF", "viseme_TH", "viseme_DD", "viseme_kk", "viseme_CH", "viseme_SS",
        "viseme_nn", "viseme_RR", "viseme_aa", "viseme_E", "viseme_I", "viseme_O", "viseme_U"})
    EXPECT_EQ(names.count(v), 1u) << v;
  // The MPA set is the rig's targets alone.
  EXPECT_EQ(BlendshapeTargets(*head_, rig_, BlendshapeSet::kMpa).size(), head_->mpas.size());
}

TEST_F(Blendshapes, EveryTargetButTheNeutralVisemeMovesSomething) {
  for (const MorphTarget& t : targets_) {
    if (t.name != "viseme_sil") {
      EXPECT_GT(t.dV.rowwise().norm().maxCoeff(), 0.5) << t.name;
    }
  }
}

TEST_F(Blendshapes, EyeBlinkLeftLowersTheSubjectsLeftUpperLidAndNotTheRight) {
  // The subject's left is +x (feature points ending in _l).
  ASSERT_GT(subject_.mesh.V(head_->points[head_->FindPoint("pupil_l")].vertex, 0), 0);
  EXPECT_LT(Moved("eyeBlinkLeft", "upper_lid_center_l").y(), -3.0);
  EXPECT_EQ(Moved("eyeBlinkLeft", "upper_lid_center_r").norm(), 0.0);
  EXPECT_LT(Moved("eyeBlinkRight", "upper_lid_center_r").y(), -3.0);
  EXPECT_EQ(Moved("eyeBlinkRight", "upper_lid_center_l").norm(), 0.0);
  // Looking in turns the left pupil toward the nose (-x), looking out away from it.
  EXPECT_LT(Moved("eyeLookInLeft", "pupil_l").x(), -1.0);
  EXPECT_GT(Moved("eyeLookOutLeft", "pupil_l").x(), 1.0);
  EXPECT_GT(Moved("eyeLookInRight", "pupil_r").x(), 1.0);
  EXPECT_EQ(Moved("eyeLookInLeft", "pupil_r").norm(), 0.0);
  EXPECT_LT(Moved("eyeLookDownLeft", "pupil_l").y(), -1.0);
  EXPECT_GT(Moved("eyeLookUpRight", "pupil_r").y(), 1.0);
}

TEST_F(Blendshapes, JawOpenLowersTheChinAndMouthSmileLeftRaisesTheLeftCorner) {
  EXPECT_LT(Moved("jawOpen", "chin_bottom").y(), -10.0);
  EXPECT_GT(Moved("mouthSmileLeft", "lip_corner_l").y(), 2.0);
  EXPECT_LT(Moved("mouthSmileLeft", "lip_corner_r").norm(), 1e-9);
  EXPECT_LT(Moved("mouthFrownLeft", "lip_corner_l").y(), -2.0);
  EXPECT_GT(Moved("mouthStretchLeft", "lip_corner_l").x(), 2.0);
  EXPECT_GT(Moved("browInnerUp", "brow_inner_l").y(), 2.0);
  EXPECT_GT(Moved("browInnerUp", "brow_inner_r").y(), 2.0);
  EXPECT_LT(Moved("browDownLeft", "brow_outer_l").y(), -2.0);
  EXPECT_GT(Moved("mouthUpperUpLeft", "lip_inner_upper_mid").y(), 0.5);
  EXPECT_LT(Moved("mouthLowerDownRight", "lip_inner_lower_mid").y(), -0.5);
  EXPECT_GT(Moved("noseSneerLeft", "nose_wing_l").y(), 0.5);
  EXPECT_LT(Moved("noseSneerLeft", "nose_wing_r").norm(),
            0.05 * Moved("noseSneerLeft", "nose_wing_l").norm());
}

TEST_F(Blendshapes, JawForwardLeftAndRightMoveTheMandibleWithoutTurningIt) {
  const Eigen::Vector3d forward = Moved("jawForward", "chin_bottom");
  const Eigen::Vector3d left = Moved("jawLeft", "chin_bottom");
  const Eigen::Vector3d right = Moved("jawRight", "chin_bottom");
  // The chin follows the mandible whole (open_jaw's weight 1 there): 6 and 8 mm on the
  // generic head, scaled by the subject's eye distance.
  EXPECT_GT(forward.z(), 4.0);
  EXPECT_NEAR(forward.x(), 0.0, 1e-12);
  EXPECT_NEAR(forward.y(), 0.0, 1e-12);
  EXPECT_GT(left.x(), 6.0);  // toward the subject's left, +x
  EXPECT_LT((left + right).norm(), 1e-12);
  // The upper teeth and the nose stay; the lower teeth go with the chin.
  for (const MorphTarget* t : {&Target("jawForward"), &Target("jawLeft")}) {
    EXPECT_EQ(t->dV.row(head_->points[head_->FindPoint("nose_tip")].vertex).norm(), 0.0);
    for (int v : PartVertices(subject_.mesh, {"teeth_upper"})) EXPECT_EQ(t->dV.row(v).norm(), 0.0);
    for (int v : PartVertices(subject_.mesh, {"teeth_lower"}))
      EXPECT_NEAR(t->dV.row(v).norm(),
                  t->dV.row(head_->points[head_->FindPoint("chin_bottom")].vertex).norm(), 1e-9);
  }
}

TEST_F(Blendshapes, LeftAndRightOfASplitActionSumToTheSymmetricAction) {
  const std::vector<std::tuple<std::string, std::string, Eigen::MatrixXd>> pairs = {
      {"mouthPressLeft", "mouthPressRight", Pose("press_lips", 1)},
      {"mouthLowerDownLeft", "mouthLowerDownRight", Pose("lower_lower_lip", 1)},
      {"mouthUpperUpLeft", "mouthUpperUpRight", Pose("raise_upper_lip", 1)},
      {"noseSneerLeft", "noseSneerRight", Pose("wrinkle_nose", 1)},
      {"eyeLookDownLeft", "eyeLookDownRight", Pose("look_down", 1)},
      {"eyeLookUpLeft", "eyeLookUpRight", Pose("look_up", 1)},
      {"eyeLookOutLeft", "eyeLookInRight", Pose("look_left", 1)},
      {"eyeLookInLeft", "eyeLookOutRight", Pose("look_right", 1)}};
  const Eigen::VectorXd left = LeftSideWeights(*head_, rig_.neutral());
  for (const auto& [l, r, whole] : pairs) {
    // As glb stores them: floats.
    const Eigen::MatrixXf sum = Target(l).dV.cast<float>() + Target(r).dV.cast<float>();
    EXPECT_LT((sum - whole.cast<float>()).cwiseAbs().maxCoeff(), 1e-5f) << l;
    // Each half stays on its side: nothing right of the falloff moves in the left half.
    for (int v = 0; v < left.size(); ++v) {
      if (left[v] == 0) {
        EXPECT_EQ(Target(l).dV.row(v).norm(), 0.0) << l;
      }
      if (left[v] == 1) {
        EXPECT_EQ(Target(r).dV.row(v).norm(), 0.0) << r;
      }
    }
  }
  // The falloff is smooth across the midline and complete beyond it.
  EXPECT_EQ(left[head_->points[head_->FindPoint("lip_corner_l")].vertex], 1.0);
  EXPECT_EQ(left[head_->points[head_->FindPoint("lip_corner_r")].vertex], 0.0);
  const double mid = left[head_->points[head_->FindPoint("lip_inner_upper_mid")].vertex];
  EXPECT_GT(mid, 0.25);  // the subject is not quite symmetric
  EXPECT_LT(mid, 0.75);
}

TEST_F(Blendshapes, TwoSidedActionsSplitBySignIntoTargetsWhoseOneIsTheActionsEnd) {
  // 0..1 on each target: weight 1 is the action at +1 (smile) or -1 (frown), and the linear
  // displacement actions are the same at every weight between.
  EXPECT_LT((Target("mouthSmileLeft").dV - Pose("raise_cornerlip_l", 1)).cwiseAbs().maxCoeff(),
            1e-12);
  EXPECT_LT((Target("mouthFrownLeft").dV - Pose("raise_cornerlip_l", -1)).cwiseAbs().maxCoeff(),
            1e-12);
  EXPECT_LT(
      (0.5 * Target("mouthFrownLeft").dV - Pose("raise_cornerlip_l", -0.5)).cwiseAbs().maxCoeff(),
      1e-9);
  Eigen::MatrixXd both = Pose("raise_inner_brow_l", 1) + Pose("raise_inner_brow_r", 1);
  EXPECT_LT((Target("browInnerUp").dV - both).cwiseAbs().maxCoeff(), 1e-9);
}

TEST_F(Blendshapes, AVisemeTargetIsTheScriptVisemesPose) {
  for (const auto& [oculus, script] : OculusVisemes()) {
    if (oculus == "viseme_sil") continue;  // the neutral face: checked above
    Eigen::VectorXd w;
    ASSERT_TRUE(PoseIntensities(*head_, script, &w)) << script;
    Eigen::MatrixXd V;
    rig_.Evaluate(w, &V);
    EXPECT_EQ((Target(oculus).dV - (V - rig_.neutral())).cwiseAbs().maxCoeff(), 0.0) << oculus;
  }
  EXPECT_LT(Moved("viseme_aa", "chin_bottom").y(), -5.0);
}

TEST_F(Blendshapes, HeadGlbKeepsTheNamesAndPartsAndValidates) {
  Mesh m = subject_.mesh;
  m.morph_targets = targets_;
  testing::TempDir dir;
  ASSERT_TRUE(WriteMesh(dir.path("h.glb"), m).ok());
  Mesh back;
  const Status read = ReadMesh(dir.path("h.glb"), &back);
  ASSERT_TRUE(read.ok()) << read.message();
  ASSERT_EQ(back.morph_targets.size(), targets_.size());
  for (size_t t = 0; t < targets_.size(); ++t)
    EXPECT_EQ(back.morph_targets[t].name, targets_[t].name);
  ASSERT_EQ(back.parts.size(), m.parts.size());
  for (size_t p = 0; p < m.parts.size(); ++p) EXPECT_EQ(back.parts[p].name, m.parts[p].name);
  // The rig made from the read targets plays as the one written.
  MpaRig linear;
  ASSERT_TRUE(MpaRig::FromMorphTargets(*head_, back, &linear).ok());
  if (const std::string why = testing::GltfValidatorMissing(); !why.empty()) GTEST_SKIP() << why;
  const nlohmann::json r = testing::ValidateGlb(dir.path("h.glb"));
  ASSERT_TRUE(r.is_object());
  EXPECT_EQ(r["errors"], 0) << r["messages"].dump(1);
}

}  // namespace
}  // namespace headclone
