#pragma once
// The operator's surface edits of a head, as the editor keeps them and `headclone photos --edits`
// replays them: inflations to drawn silhouettes (editor/inflation.h), then cross sketches
// (editor/cross_sketch.h), then reliefs (editor/relief.h), each in the order drawn, on the head
// the photo path made.

#include <vector>

#include "editor/cross_sketch.h"
#include "editor/inflation.h"
#include "editor/relief.h"

namespace headclone {

/// One inflation: a silhouette (with its profiles) drawn in a normalized photo.
struct InflationEdit {
  View view = View::kFront;  ///< kFront or kSide
  InflationShape shape;
  bool operator==(const InflationEdit& o) const { return view == o.view && shape == o.shape; }
};

/// One cross sketch: hatching strokes drawn in a normalized photo, in drawing order.
struct CrossSketchEdit {
  View view = View::kFront;  ///< kFront or kSide
  std::vector<std::vector<Eigen::Vector2d>> strokes;
  bool operator==(const CrossSketchEdit& o) const { return view == o.view && strokes == o.strokes; }
};

/// Every surface edit of a head.
struct SurfaceEdits {
  std::vector<InflationEdit> inflations;
  std::vector<CrossSketchEdit> cross_sketches;
  std::vector<ReliefEdit> reliefs;
  bool empty() const { return inflations.empty() && cross_sketches.empty() && reliefs.empty(); }
  bool operator==(const SurfaceEdits& o) const {
    return inflations == o.inflations && cross_sketches == o.cross_sketches && reliefs == o.reliefs;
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

/// Rebuilds the patch under a cross sketch's strokes, seen by its view's photo camera, to follow
/// them (skin and hair the view sees; the operator's pins, in either view, hold and the
/// displacement is 0 where they are). Vertices off the patch stay bit for bit; mesh.N, when set,
/// is recomputed.
Status ApplyCrossSketch(const GenericHead& generic, const CrossSketchEdit& edit,
                        const CrossSketchOptions& options, PhotoHead* head,
                        CrossSketchSummary* summary = nullptr);

/// The inflations, then the cross sketches, then the reliefs, each in order; their times in
/// head->seconds ("inflation", "cross_sketch", "relief") when there are any.
Status ApplySurfaceEdits(const GenericHead& generic, const SurfaceEdits& edits,
                         const InflationOptions& inflation, const ReliefOptions& relief,
                         const CrossSketchOptions& cross_sketch, PhotoHead* head);

}  // namespace headclone
