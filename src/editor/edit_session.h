#pragma once
// The operator editor's logic (`headclone edit`; paper 2.3.1: feedback between the feature
// detection and the resulting head). On the two normalized photos the operator picks, drags and
// anchors feature points, oversketches a stretch of a contour (FaceSketch's oversketching, seed
// 000, sections 3.2 and 4), reruns the snakes of one contour, inflates the head to a drawn
// silhouette with a drawn profile (FaceSketch's inflation, seed 000, and profile curves, seed 003:
// editor/inflation.h), pushes and pulls the surface by drawing (Relief, seed 002:
// editor/relief.h), reshapes a patch by crossing strokes (CrossSketch, seed 001:
// editor/cross_sketch.h; this part in cross_sketch_session.cc), undoes and redoes; the head is
// rebuilt from the features, then the surface edits replayed on it (editor/surface_edits.h), after
// each change. Plain calls on plain data, no window: the tests drive it with synthetic pointer
// events, the window (editor_window.h) with the mouse.

#include <memory>
#include <string>
#include <vector>

#include "editor/surface_edits.h"
#include "pipeline/photo_pipeline.h"
#include "render/camera.h"

namespace headclone {

struct EditorOptions {
  double pick_radius_px = 10;  ///< a press within this many photo pixels of a point grabs it
  /// A stroke replaces a stretch of the contour whose nodes lie within this many photo pixels of
  /// both its ends.
  double sketch_snap_px = 25;
  /// Stroke samples closer than this (photo pixels) to the last one kept are dropped before the
  /// Catmull-Rom resampling (the hand's jitter).
  double sketch_min_spacing_px = 3;
  int preview_texture_size = 512;  ///< texture of the live head; saving uses the full size
  /// The relief's construction (live and saved heads); `headclone photos --edits` replays with
  /// the defaults.
  ReliefOptions relief;
  InflationOptions inflation;       ///< likewise, the inflation's
  CrossSketchOptions cross_sketch;  ///< and the cross sketch's
  Status Check() const;
};

/// A feature point in one view.
struct PointRef {
  int point = -1;  ///< index into GenericHead::points; -1: none
  View view = View::kFront;
  bool valid() const { return point >= 0; }
  bool operator==(const PointRef& o) const { return point == o.point && view == o.view; }
};

/// What one stroke did (EditSession::Oversketch).
struct OversketchSummary {
  std::string contour;
  std::vector<int> stretch;  ///< node indices of the contour replaced, in the stroke's direction
  int moved = 0;             ///< free nodes placed on the stroke
  int anchored = 0;          ///< anchored nodes in the stretch (not moved)
};

/// Everything the operator changed, what one undo step restores: the features, and the surface
/// edits applied to the head built from them.
struct EditState {
  DetectedFeatures features;
  SurfaceEdits edits;
};

/// What the pointer draws: points and oversketch strokes, the relief's region and strokes, the
/// inflation's silhouettes and profile curves, or the cross sketch's hatching strokes.
enum class EditorTool { kPoints, kRelief, kInflation, kCrossSketch };

/// What the inflation tool's next stroke draws.
enum class InflationStroke {
  kSilhouette,   ///< a new inflation
  kProfile,      ///< the profile curve of the last one (global, or in the local region)
  kLocalRegion,  ///< the region of a local profile (the profile curve comes next)
};

class EditSession {
 public:
  /// Detects the features on the photos (or takes `given`, an edited features.json) and builds
  /// the first head. `pipeline` must outlive the session. On an error, `failed` (when given) is
  /// set to the photo it is about as PhotoPipeline::Run does. `edits`, when given, are the
  /// surface edits to start from (an edits.json).
  static Status Create(const PhotoPipeline& pipeline, const Image& front, const Image& side,
                       const DetectedFeatures* given, const EditorOptions& options,
                       std::unique_ptr<EditSession>* session, PhotoInput* failed = nullptr,
                       const SurfaceEdits* edits = nullptr);

  const GenericHead& generic() const { return pipeline_->head(); }
  const EditorOptions& options() const { return options_; }
  const DetectedFeatures& features() const { return state_.features; }
  const std::vector<ReliefEdit>& reliefs() const { return state_.edits.reliefs; }
  const std::vector<InflationEdit>& inflations() const { return state_.edits.inflations; }
  const std::vector<CrossSketchEdit>& cross_sketches() const { return state_.edits.cross_sketches; }
  const EditState& state() const { return state_; }
  /// The last head built (normalized photos, 3D points, the mesh with the preview texture).
  const PhotoHead& head() const { return head_; }
  bool has_side() const { return photos_.has_side; }
  /// The normalized photos the features are placed on (as Create made them; never replaced).
  const NormalizedPhotos& photos() const { return photos_; }
  /// Counts every change of the features (edits, undo, redo, drag motion); the head is current
  /// when head_revision() equals it.
  int revision() const { return revision_; }
  int head_revision() const { return head_revision_; }

  // Looking up.
  /// Whether the point is shown (and editable) in that view.
  bool Placed(PointRef p) const;
  /// Anchored by the operator (dragged there, or anchored by hand): strokes leave it. The
  /// detector's anchors (the landmarks) only hold against the snakes.
  bool Pinned(PointRef p) const;
  /// Normalized photo pixels: where the 3D stage takes the point to be (a detection with its
  /// calibration offset applied, DetectedFeatures::Observations), which is where it is drawn and
  /// where the operator's edits put it.
  Eigen::Vector2d Position(PointRef p) const;
  /// The placed point nearest `px` within pick_radius_px, or none.
  PointRef Pick(View view, const Eigen::Vector2d& px) const;
  /// The contours of a view's wireframe whose nodes are all placed: what is drawn and edited.
  std::vector<const Contour*> Contours(View view) const;
  /// The first of Contours(p.view) with p among its nodes, or null.
  const Contour* ContourOf(PointRef p) const;

  // The pointer (the window's mouse, the tests' synthetic events). With the points tool, a press
  // on a point grabs it and a drag moves it (one undo step on release; the point becomes the
  // operator's, anchored); a press elsewhere, or with `stroke` (Shift in the window), starts a
  // stroke, and the release oversketches with it. With the relief tool every press starts a
  // stroke: the first one released is the region (SetReliefRegion), each later one inside it
  // pushes or pulls by relief_mm() (AddReliefStroke), until EndReliefRegion. With the inflation
  // tool a stroke draws what inflation_next() says: a silhouette (AddInflation), a profile curve
  // (SetInflationProfile; also any stroke with `stroke`, Shift) or a local profile's region
  // (SetInflationLocalRegion, after which the profile curve comes next). With the cross sketch
  // tool every stroke is a hatching stroke of the open sketch (AddCrossStroke).
  void PointerDown(View view, const Eigen::Vector2d& px, bool stroke = false);
  void PointerMove(const Eigen::Vector2d& px);
  /// Ends the drag or the stroke; a stroke that is not near a contour (a relief stroke outside
  /// its region) is refused (an error that says so, nothing changed).
  Status PointerUp(const Eigen::Vector2d& px);
  PointRef selected() const { return selected_; }
  void Select(PointRef p) { selected_ = p; }
  bool dragging() const { return dragging_; }
  /// Scales the pick radius and the stroke's snap distance (the window zoomed in by z sets 1/z,
  /// so that they stay the same size on screen).
  void SetToleranceScale(double scale) { tolerance_scale_ = scale > 0 ? scale : 1; }
  const std::vector<Eigen::Vector2d>& stroke() const { return stroke_; }
  View pointer_view() const { return pointer_view_; }
  /// Whether the stroke being drawn was started with `stroke` (Shift).
  bool pointer_stroke() const { return stroke_flag_; }
  /// The tool; changing it ends the relief region being drawn on and the open cross sketch, and
  /// the inflation tool's next stroke is a silhouette.
  void SetTool(EditorTool tool);
  EditorTool tool() const { return tool_; }
  /// The relief brush's height (mm, + pulls out, - pushes in), clamped to the relief's largest.
  void SetReliefMm(double mm);
  double relief_mm() const { return relief_mm_; }
  /// The relief region being drawn on (empty: none), in relief_view().
  const std::vector<Eigen::Vector2d>& relief_region() const { return region_; }
  View relief_view() const { return region_view_; }

  // Edits: each is one undo step.
  /// Places the point at `px`: source "operator", confidence 1, anchored (pinned).
  Status MovePoint(PointRef p, const Eigen::Vector2d& px);
  /// Anchoring pins the point where it is (source "operator": the operator vouches for it);
  /// unanchoring frees it for the snakes and strokes (source kept).
  Status SetAnchored(PointRef p, bool anchored);
  /// Replaces the stretch of a contour between the nodes nearest the stroke's ends: the stroke
  /// is filtered and resampled by a Catmull-Rom spline, and the stretch's nodes are spread along
  /// it between the pinned nodes (which stay) and the stroke's ends, in proportion to their
  /// spacing before. Node count, order and anchor flags do not change; moved nodes get source
  /// "sketch" (the detector's anchors among them stay anchored, the others free: a rerun of the
  /// snakes may refine those).
  Status Oversketch(View view, const std::vector<Eigen::Vector2d>& stroke,
                    OversketchSummary* summary = nullptr);
  /// The structured snake of one contour from its current nodes, keeping their shape (anchored
  /// nodes kept): a stretch drawn near an edge snaps onto it. `moved`: how many nodes it moved.
  Status RerunSnakes(View view, const std::string& contour, int* moved = nullptr);
  /// Starts a relief region in `view` (kFront or kSide): the outline is filtered and resampled as
  /// a stroke and closed; it must enclose at least 20 square pixels. Not an edit (nothing moves
  /// until a stroke is drawn in it); replaces a region being drawn on.
  Status SetReliefRegion(View view, const std::vector<Eigen::Vector2d>& outline);
  /// A push or pull stroke in the current region, `mm` high (filtered and resampled; a click is a
  /// dot): one undo step. The region's first stroke adds a relief to the state, later ones are
  /// added to it (the map is made again from all of them). Refused when no region is being drawn
  /// on or the stroke does not enter it.
  Status AddReliefStroke(const std::vector<Eigen::Vector2d>& stroke, double mm);
  /// Ends the region: the next relief stroke (with the relief tool) draws a new one.
  void EndReliefRegion() { region_.clear(); }
  /// A whole relief at once (pixels as given): one undo step.
  Status AddRelief(const ReliefEdit& relief);
  /// Inflates the head to a silhouette drawn in `view` (kFront or kSide; filtered and resampled
  /// as a stroke and closed, at least 20 square pixels) with the round profile: one undo step.
  /// It becomes the inflation that profile curves edit.
  Status AddInflation(View view, const std::vector<Eigen::Vector2d>& outline);
  /// A profile curve drawn for the last inflation (ProfileFromSketch): its global profile, or,
  /// when a local region was drawn (SetInflationLocalRegion), the profile inside that region
  /// (seed 003's global and local edits). One undo step; refused with no inflation.
  Status SetInflationProfile(const std::vector<Eigen::Vector2d>& stroke);
  /// What the inflation tool's next stroke draws; anything but kProfile after kLocalRegion drops
  /// the local region drawn.
  void SetInflationNext(InflationStroke next);
  InflationStroke inflation_next() const { return inflation_next_; }
  /// The region the next profile curve applies to (in the last inflation's view; filtered,
  /// resampled and closed as a silhouette). Not an edit; refused with no inflation, or in the
  /// other view.
  Status SetInflationLocalRegion(View view, const std::vector<Eigen::Vector2d>& outline);
  const std::vector<Eigen::Vector2d>& local_region() const { return local_region_; }
  /// A hatching stroke (filtered, resampled and rounded as a relief stroke) of the open cross
  /// sketch, or of a new one in `view` (kFront or kSide) when none is open there: one undo step.
  /// The sketch's patch is rebuilt from all its strokes (it changes the head once two of them
  /// cross). Refused when shorter than 3 pixels.
  Status AddCrossStroke(View view, const std::vector<Eigen::Vector2d>& stroke);
  /// Closes the open cross sketch: the next hatching stroke starts a new one.
  void EndCrossSketch() { cross_open_ = -1; }
  /// The open cross sketch's index in cross_sketches(), -1 when none.
  int open_cross_sketch() const { return cross_open_; }
  /// Undo and redo (refused during a drag); the inflation tool's next stroke is a silhouette
  /// again, and the open cross sketch stays open if it is still there.
  bool Undo();
  bool Redo();
  bool can_undo() const { return !undo_.empty(); }
  bool can_redo() const { return !redo_.empty(); }

  // The head.
  /// Builds the head from `state`'s features on this session's normalized photos, with the
  /// preview texture, then applies its surface edits. Const and self-contained: the window runs it
  /// on a second thread.
  Status BuildHead(const EditState& state, PhotoHead* head) const;
  /// Takes a head BuildHead made from the state of `revision`.
  void SetHead(PhotoHead head, int revision);
  /// BuildHead on the current features, then SetHead.
  Status Rebuild();
  /// The full result as `headclone photos --features --edits` makes it from `state`, its
  /// features' pixels as features.json keeps them (RoundFeaturePixels; the photos normalized
  /// again, the full-size texture), its surface edits replayed: what saving writes. Const and
  /// self-contained, as BuildHead (the window saves on a second thread, from a copy).
  Status Finalize(const EditState& state, PhotoHead* result) const;

 private:
  EditSession() = default;
  void Changed(EditState before);  // one undo step, revision + 1
  // The contour of Contours(view) with nodes nearest both ends of a stroke (each within the
  // sketch snap), with the indices of those nodes among its nodes; null when there is none.
  const Contour* SnapStroke(View view, const Eigen::Vector2d& start, const Eigen::Vector2d& end,
                            int* first, int* last) const;
  // Undo/redo: the current state onto `to`, the last of `from` back.
  bool Step(std::vector<EditState>* from, std::vector<EditState>* to);
  // The relief tool's release: the region, or a stroke in it.
  Status ReliefPointerUp(std::vector<Eigen::Vector2d> stroke);
  // The inflation tool's release: a silhouette, a local region or a profile curve.
  Status InflationPointerUp(std::vector<Eigen::Vector2d> stroke, bool profile);
  // A drawn outline as a region or silhouette is kept: filtered, resampled, rounded, closed.
  Status DrawnOutline(View view, const std::vector<Eigen::Vector2d>& outline, const char* what,
                      std::vector<Eigen::Vector2d>* region) const;
  const PhotoPipeline* pipeline_ = nullptr;
  EditorOptions options_;
  Image front_, side_;
  PhotoTexturer preview_texturer_;
  NormalizedPhotos photos_;  // as Create made them; read by BuildHead on the window's worker
  EditState state_;
  PhotoHead head_;
  int revision_ = 0, head_revision_ = 0;
  std::vector<EditState> undo_, redo_;
  PointRef selected_;
  bool pressed_ = false, dragging_ = false, stroke_flag_ = false;
  View pointer_view_ = View::kFront;
  DetectedFeatures drag_before_;
  Eigen::Vector2d drag_offset_ = Eigen::Vector2d::Zero();
  double tolerance_scale_ = 1;
  std::vector<Eigen::Vector2d> stroke_;
  EditorTool tool_ = EditorTool::kPoints;
  double relief_mm_ = 2;
  std::vector<Eigen::Vector2d> region_;  // the relief region being drawn on
  View region_view_ = View::kFront;
  InflationStroke inflation_next_ = InflationStroke::kSilhouette;
  std::vector<Eigen::Vector2d> local_region_;  // the next profile curve's region
  int cross_open_ = -1;  // the open cross sketch (index in state_.edits.cross_sketches)
};

/// The stroke's samples with those closer than `min_spacing` to the last kept one dropped (the
/// last sample always kept), then resampled by a uniform Catmull-Rom spline through them, about
/// one point per pixel.
std::vector<Eigen::Vector2d> SmoothStroke(const std::vector<Eigen::Vector2d>& stroke,
                                          double min_spacing);
/// Photo pixels as edits.json keeps them (1/100, as features.json), so that the live head, the
/// saved one and the replay's are the same.
std::vector<Eigen::Vector2d> RoundPixels(std::vector<Eigen::Vector2d> p);

}  // namespace headclone
