#pragma once
// MPEG-4 FAP text streams (ISO 14496-2 FAP files, as Xface writes them): the reader.
// fap_mapper.h maps their values onto the MPAs.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "core/status.h"

namespace headclone {

/// An MPEG-4 FAP text stream (ISO 14496-2 FAP file, as Xface writes): a header line
/// "2.1 NAME FPS FRAMES", then per frame a line of 68 mask bits and a line with the frame number
/// and the values of the FAPs the mask sets (FAP 1, viseme, takes 4 values and FAP 2, expression,
/// 6).
struct FapStream {
  std::string name;
  double fps = 25;
  /// frames by 69: column f is FAP f (columns 0..2 unused); NaN where the mask does not set it.
  Eigen::MatrixXd values;
  /// Per frame: FAP 2 (expression_select1, intensity1, select2, intensity2), or -1 when unset.
  std::vector<std::array<int, 4>> expression;
  int num_frames() const { return static_cast<int>(values.rows()); }
};

/// Reads a .fap file. Errors name the file and the line.
Status ReadFapStream(const std::string& path, FapStream* stream);
/// As ReadFapStream, from text (`what` names it in errors).
Status ParseFapStream(const std::string& text, const std::string& what, FapStream* stream);

}  // namespace headclone
