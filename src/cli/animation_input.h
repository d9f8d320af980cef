#pragma once
// What `animate` and `view` read: the head (a photos folder, a model of the generic topology, or
// a glb with MPA morph targets) with its MPA rig, and optionally a FAP stream or a script sampled
// into MPA intensities per frame.

#include <string>

#include "animation/mpa_rig.h"

namespace headclone::cli {

struct AnimationInput {
  Mesh head;
  MpaRig rig;
  Eigen::MatrixXd weights;  ///< frames by MPAs (clamped to the MPA ranges); empty without a source
  double fps = 25;
  std::string source;  ///< the stream or script path
};

/// Frames one clip may have (100,000: over an hour at 25 fps, 7 minutes at 240): the intensities
/// are held in memory, and a slow stream resampled to a high rate would otherwise ask for more
/// memory than there is.
constexpr int kMaxAnimationFrames = 100000;

/// An invalid-argument error naming `source` when `frames` exceeds kMaxAnimationFrames.
Status CheckFrameCount(const std::string& source, double frames);

/// `fps` 0 keeps the stream's own rate (25 for scripts); otherwise the clip is resampled to it.
Status LoadAnimationInput(const std::string& head, const std::string& fap,
                          const std::string& script, double fps, AnimationInput* input);

}  // namespace headclone::cli
