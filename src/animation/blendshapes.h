#pragma once
// Blendshape sets for game engines and face-capture tools, made from a head's MPAs
// (docs/animation.md has the mapping table): Apple ARKit's face blendshapes (split by side and
// by sign, 0..1) and the Oculus/Meta visemes, as morph targets next to the MPAs' own.

#include <string>
#include <utility>
#include <vector>

#include "animation/mpa_rig.h"

namespace headclone {

/// Which morph targets a head.glb carries: the 25 MPAs ("mpa"), or the MPAs, the ARKit
/// blendshapes headclone can build and the 15 Oculus visemes ("arkit").
enum class BlendshapeSet { kMpa, kArkit };
/// "mpa" or "arkit"; false (and `set` untouched) for any other name.
bool ParseBlendshapeSet(const std::string& name, BlendshapeSet* set);

/// Where a blendshape acts: the whole pose, or its part on the subject's left (+x, ARKit's
/// "Left") or right side.
enum class BlendshapeSide { kBoth, kLeft, kRight };

/// One blendshape: the head at an MPA pose (intensities at weight 1) minus the neutral head,
/// on one side or both; or the mandible moved without turning (jaw_shift_mm).
struct BlendshapeRecipe {
  std::string name;
  std::vector<std::pair<std::string, double>> pose;  ///< MPA name, intensity at weight 1
  BlendshapeSide side = BlendshapeSide::kBoth;
  /// The mandible translated: every vertex open_jaw turns moves by its open_jaw weight times
  /// this (mm on the generic head, scaled by the head's ES over ES0). Zero for a pose.
  Eigen::Vector3d jaw_shift_mm = Eigen::Vector3d::Zero();
};

/// The ARKit blendshapes (ARFaceAnchor.BlendShapeLocation names) made from MPAs, in Apple's
/// order.
const std::vector<BlendshapeRecipe>& ArkitRecipes();
/// The ARKit blendshapes headclone does not build, each with the reason (no MPA moves that
/// way and no honest pseudo-muscle does).
const std::vector<std::pair<std::string, std::string>>& ArkitMissing();
/// The Oculus/Meta viseme names (viseme_sil ... viseme_U) with the script language's viseme
/// each one is (animation/expressions.h).
const std::vector<std::pair<std::string, std::string>>& OculusVisemes();

/// The share of each vertex of `V` (a head of the generic topology) on the subject's left: 1 on
/// the left, 0 on the right, a smoothstep across the midline (the plane halfway between the
/// pupils, normal to the line through them) over +-0.2 pupil distances. The right side's share
/// is 1 minus it, so a left and a right target sum to the symmetric one.
Eigen::VectorXd LeftSideWeights(const GenericHead& generic, const Eigen::MatrixXd& V);

/// The morph target of `recipe` on the rig's head (`left`: LeftSideWeights of its neutral).
MorphTarget BlendshapeTarget(const GenericHead& generic, const MpaRig& rig,
                             const BlendshapeRecipe& recipe, const Eigen::VectorXd& left);

/// The morph targets of `set`: the rig's MPA targets first, then for kArkit the ARKit
/// blendshapes (ArkitRecipes) and the visemes (OculusVisemes, each the script viseme's pose)
/// viseme_sil among them, the neutral face (a target that moves nothing).
std::vector<MorphTarget> BlendshapeTargets(const GenericHead& generic, const MpaRig& rig,
                                           BlendshapeSet set);

}  // namespace headclone
