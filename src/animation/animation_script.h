#pragma once
// Timed animation scripts (docs/animation.md): keys of expressions, visemes or MPAs over time.

#include <string>
#include <vector>

#include "core/generic_head.h"

namespace headclone {

/// A timed animation script (docs/animation.md): lines "START DURATION TARGET INTENSITY [EASING]",
/// TARGET an expression, a viseme or an MPA name, EASING linear | ease-in | ease-out | ease-in-out
/// (default). Each key rises from 0 over the first third of its duration (at most 0.3 s), holds and
/// falls back over the last third; keys add. '#' starts a comment.
struct ScriptKey {
  double start = 0, duration = 1;
  std::string target;
  double intensity = 1;
  std::string easing = "ease-in-out";
  Eigen::VectorXd pose;  ///< the target's MPA intensities at intensity 1
};
struct AnimationScript {
  std::vector<ScriptKey> keys;
  double length = 0;  ///< seconds: the end of the last key
  /// MPA intensities at time t (seconds).
  void Evaluate(double t, Eigen::VectorXd* intensities) const;
};
Status ParseAnimationScript(const GenericHead& generic, const std::string& text,
                            const std::string& what, AnimationScript* script);
Status ReadAnimationScript(const GenericHead& generic, const std::string& path,
                           AnimationScript* script);

/// Intensities over time of a script, sampled at `fps`: frames by MPAs.
Eigen::MatrixXd SampleScript(const AnimationScript& script, double fps, int num_mpas);

}  // namespace headclone
