#pragma once
// The operator's surface edits of a head, as the editor keeps them and `headclone photos --edits`
// replays them: inflations to drawn silhouettes (editor/inflation.h), then reliefs
// (editor/relief.h), each in the order drawn, on the head the photo path made.

#include <vector>

#include "editor/inflation.h"
#include "editor/relief.h"

namespace headclone {

/// One inflation: a silhouette (with its profiles) drawn in a normalized photo.
struct InflationEdit {
  View view = View::kFront;  ///< kFront or kSide
  InflationShape shape;
  bool operator==(const InflationEdit& o) const { return view == o.view && shape == o.shape; }
};

/// Every surface edit of a head.
struct SurfaceEdits {
  std::vector<InflationEdit> inflations;
  std::vector<ReliefEdit> reliefs;
  bool empty() const { return inflations.empty() && reliefs.empty(); }
  bool operator==(const SurfaceEdits& o) const {
    return inflations == o.inflations && reliefs == o.reliefs;
  }
};

/// PhotoCamera(head, view) for the head's own frame (head->mesh.V, the generic head's mm).
Camera MeshFrameCamera(const PhotoHead& head, View view);

/// Inflates `head`'s skin and hair to the silhouette, seen by its view's photo camera; the
/// operator's pins (in either view) hold. Vertices the solid does not reach stay bit for bit;
/// mesh.N, when set, is recomputed.
Status ApplyInflation(const GenericHead& generic, const InflationEdit& edit,
                      const InflationOptions& options, PhotoHead* head,
                      InflationSummary* summary = nullptr);

/// The inflations, then the reliefs, each in order; their times in head->seconds ("inflation",
/// "relief") when there are any.
Status ApplySurfaceEdits(const GenericHead& generic, const SurfaceEdits& edits,
                         const InflationOptions& inflation, const ReliefOptions& relief,
                         PhotoHead* head);

}  // namespace headclone
