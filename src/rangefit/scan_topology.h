#pragma once
// The generic head's parts as the scan fits use them, prepared once with the fitter: the skin the
// scan may move, the skin held to its DFFD place (ears, the back of the head), the skin that
// only follows its neighbours (touching the eyes and teeth), hair, the one-rings, and the rigid
// parts (eyes, teeth) that follow the skin near them.

#include <vector>

#include "core/generic_head.h"
#include "rangefit/range_fit.h"

namespace headclone {

struct ScanTopology {
  std::vector<std::vector<int>> neighbours;  ///< one-ring of every vertex
  std::vector<char> skin;                    ///< skin vertices (not shared with held parts)
  std::vector<char> held;     ///< skin kept at the DFFD: the ears and the back of the head
  std::vector<char> no_data;  ///< skin moved by its neighbours only (touching eyes or teeth)
  std::vector<char> hair;     ///< hair vertices
  std::vector<int> feature_of_vertex;  ///< feature point bound to a vertex, or -1
  std::vector<double> point_normal_z;  ///< per feature point: z of the generic normal
  /// A rigid part following the skin vertices near it.
  struct Follower {
    std::vector<int> part, skin_near;
  };
  std::vector<Follower> followers;
};

ScanTopology PrepareScanTopology(const GenericHead& head, const ScanPartOptions& options);

/// Eyes and teeth follow the lids and lips rigidly: each part of `topology.followers` moves from
/// its place in `coarse` by the mean displacement (V - coarse) of the skin near it.
void ApplyFollowers(const ScanTopology& topology, const Eigen::MatrixXd& coarse,
                    Eigen::MatrixXd* V);

}  // namespace headclone
