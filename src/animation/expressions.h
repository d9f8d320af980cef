#pragma once
// Named expressions and visemes as MPA intensities (docs/animation.md lists them).

#include <string>
#include <utility>
#include <vector>

#include "core/generic_head.h"

namespace headclone {

/// A named pose: intensities of MPAs named as the generic head's.
struct NamedPose {
  std::string name;
  std::vector<std::pair<std::string, double>> intensities;
};
const std::vector<NamedPose>&
Expressions();                            ///< neutral, joy, sadness, anger, fear, disgust, surprise
const std::vector<NamedPose>& Visemes();  ///< MPEG-4's 15 visemes, "viseme_pbm" ...
/// MPA intensities of a named expression or viseme; false when unknown.
bool PoseIntensities(const GenericHead& generic, const std::string& name, Eigen::VectorXd* out);

}  // namespace headclone
