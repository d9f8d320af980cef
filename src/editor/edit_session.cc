#include "editor/edit_session.h"

#include <algorithm>
#include <cmath>

namespace headclone {

Status EditorOptions::Check() const {
  if (!(pick_radius_px > 0) || !(sketch_snap_px > 0) || !(sketch_min_spacing_px >= 0))
    return Status::InvalidArgument(
        "editor: the pick radius and the sketch snap must be positive, the stroke spacing not "
        "negative");
  if (preview_texture_size < 256 || preview_texture_size > 8192)
    return Status::InvalidArgument("editor: the preview texture size must be in 256..8192");
  if (Status s = relief.Check(); !s.ok()) return s;
  if (Status s = cross_sketch.Check(); !s.ok()) return s;
  return inflation.Check();
}

namespace {

bool IsSide(View v) { return v == View::kSide; }

/// Puts a point of one view where the operator says: placed by hand ("operator", pinned) or
/// drawn by a stroke ("sketch", its anchor flag as it was).
void Place(DetectedPoint* d, View view, const Eigen::Vector2d& px, bool by_hand) {
  ViewPoint& v = d->view(view);
  v.seen = true;
  v.px = px;
  v.source = by_hand ? PointSource::kOperator : PointSource::kSketch;
  v.confidence = 1;
  if (by_hand) v.anchored = true;
}

/// A polyline by arc length.
struct Polyline {
  std::vector<Eigen::Vector2d> p;
  std::vector<double> s;  // arc length at each vertex
  explicit Polyline(std::vector<Eigen::Vector2d> points) : p(std::move(points)), s(p.size(), 0) {
    for (size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
  }
  double length() const { return s.back(); }
  Eigen::Vector2d At(double t) const {
    if (t <= 0) return p.front();
    if (t >= length()) return p.back();
    const size_t i = std::upper_bound(s.begin(), s.end(), t) - s.begin();  // s[i-1] <= t < s[i]
    const double seg = s[i] - s[i - 1];
    return seg > 0 ? Eigen::Vector2d(p[i - 1] + (t - s[i - 1]) / seg * (p[i] - p[i - 1])) : p[i];
  }
  /// Arc length of the polyline's point nearest q.
  double Project(const Eigen::Vector2d& q) const {
    double best = 1e300, best_s = 0;
    for (size_t i = 0; i + 1 < p.size(); ++i) {
      const Eigen::Vector2d d = p[i + 1] - p[i];
      const double len2 = d.squaredNorm();
      const double t = len2 > 0 ? std::clamp((q - p[i]).dot(d) / len2, 0.0, 1.0) : 0.0;
      const double dist = (p[i] + t * d - q).squaredNorm();
      if (dist < best) best = dist, best_s = s[i] + t * (s[i + 1] - s[i]);
    }
    return best_s;
  }
};

/// The stretch of a contour (its nodes at `q`) from node `first` to node `last`, as node indices;
/// a closed contour goes the way round whose length is nearer `stroke_length`.
std::vector<int> Stretch(const std::vector<Eigen::Vector2d>& q, int first, int last, bool closed,
                         double stroke_length) {
  const int n = static_cast<int>(q.size());
  auto walk = [&](int step) {
    std::vector<int> v;
    for (int k = first;; k = (k + step + n) % n) {
      v.push_back(k);
      if (k == last) break;
    }
    return v;
  };
  auto path_length = [&](const std::vector<int>& v) {
    double l = 0;
    for (size_t j = 1; j < v.size(); ++j) l += (q[v[j]] - q[v[j - 1]]).norm();
    return l;
  };
  std::vector<int> stretch = walk(first < last ? 1 : -1);
  if (closed) {
    std::vector<int> other = walk(first < last ? -1 : 1);
    if (std::abs(path_length(other) - stroke_length) <
        std::abs(path_length(stretch) - stroke_length))
      stretch = std::move(other);
  }
  return stretch;
}

/// The stroke's arc length for each node of the stretch: pinned nodes (`anchored`) stay, at
/// their projection; the other end nodes go to the stroke's ends; the nodes between are spread in
/// proportion to their spacing before (their positions `q`, by node index).
std::vector<double> StrokeParameters(const Polyline& line, const std::vector<Eigen::Vector2d>& q,
                                     const std::vector<int>& stretch,
                                     const std::vector<bool>& anchored) {
  const int m = static_cast<int>(stretch.size());
  std::vector<double> before_s(m, 0), s(m, 0);
  std::vector<bool> fixed(m);
  for (int j = 0; j < m; ++j) {
    if (j > 0) before_s[j] = before_s[j - 1] + (q[stretch[j]] - q[stretch[j - 1]]).norm();
    fixed[j] = anchored[j] || j == 0 || j == m - 1;
    if (anchored[j])
      s[j] = line.Project(q[stretch[j]]);
    else if (j == m - 1)
      s[j] = line.length();
  }
  for (int a = 0, b = 1; b < m; ++b) {
    if (!fixed[b]) continue;
    s[b] = std::max(s[b], s[a]);  // anchors keep the stroke's order
    for (int j = a + 1; j < b; ++j) {
      const double span = before_s[b] - before_s[a];
      const double t =
          span > 0 ? (before_s[j] - before_s[a]) / span : static_cast<double>(j - a) / (b - a);
      s[j] = s[a] + t * (s[b] - s[a]);
    }
    a = b;
  }
  return s;
}

}  // namespace

std::vector<Eigen::Vector2d> SmoothStroke(const std::vector<Eigen::Vector2d>& stroke,
                                          double min_spacing) {
  std::vector<Eigen::Vector2d> kept;
  for (size_t i = 0; i < stroke.size(); ++i) {
    if (kept.empty() || (stroke[i] - kept.back()).norm() >= min_spacing) {
      kept.push_back(stroke[i]);
    } else if (i + 1 == stroke.size() && stroke[i] != kept.back()) {
      // The stroke ends where the hand stopped: the last sample replaces the last kept one.
      if (kept.size() > 1)
        kept.back() = stroke[i];
      else
        kept.push_back(stroke[i]);
    }
  }
  if (kept.size() < 2) return kept;
  std::vector<Eigen::Vector2d> out;
  const int n = static_cast<int>(kept.size());
  for (int i = 0; i + 1 < n; ++i) {
    const Eigen::Vector2d &p0 = kept[std::max(i - 1, 0)], &p1 = kept[i], &p2 = kept[i + 1],
                          &p3 = kept[std::min(i + 2, n - 1)];
    const int k = std::max(1, static_cast<int>(std::ceil((p2 - p1).norm())));
    for (int j = 0; j < k; ++j) {
      const double t = static_cast<double>(j) / k, t2 = t * t, t3 = t2 * t;
      out.push_back(0.5 * (2 * p1 + (p2 - p0) * t + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t2 +
                           (3 * p1 - p0 - 3 * p2 + p3) * t3));
    }
  }
  out.push_back(kept.back());
  return out;
}

Status EditSession::Create(const PhotoPipeline& pipeline, const Image& front, const Image& side,
                           const DetectedFeatures* given, const EditorOptions& options,
                           std::unique_ptr<EditSession>* out, PhotoInput* failed,
                           const SurfaceEdits* edits) {
  if (failed) *failed = PhotoInput::kFront;
  Status s = options.Check();
  if (!s.ok()) return s;
  std::unique_ptr<EditSession> e(new EditSession);
  e->pipeline_ = &pipeline;
  e->options_ = options;
  e->front_ = front;
  e->side_ = side;
  PhotoTextureOptions texture = pipeline.options().texture;
  texture.size = options.preview_texture_size;
  if (!(s = PhotoTexturer::Create(pipeline.head(), texture, &e->preview_texturer_)).ok()) return s;
  PhotoHead r;
  if (given) {
    s = pipeline.Normalize(front, side, &r.photos, nullptr, failed);
    r.features = *given;
  } else {
    s = pipeline.Detect(front, side, &r, failed);
  }
  if (!s.ok()) return s;
  e->photos_ = r.photos;
  e->state_.features = r.features;
  if (edits) e->state_.edits = *edits;
  if (!(s = pipeline.Rebuild(&r, &e->preview_texturer_, /*preview=*/true)).ok()) return s;
  s = ApplySurfaceEdits(pipeline.head(), e->state_.edits, options.inflation, options.relief,
                        options.cross_sketch, &r);
  if (!s.ok()) return s;
  e->head_ = std::move(r);
  *out = std::move(e);
  return Status::Ok();
}

bool EditSession::Placed(PointRef p) const {
  if (p.point < 0 || p.point >= static_cast<int>(state_.features.points.size())) return false;
  if (IsSide(p.view) && !photos_.has_side) return false;
  // Wireframe predictions are shown too (the 3D stage does not use them until moved).
  return state_.features.points[p.point].view(p.view).source != PointSource::kNone;
}

Eigen::Vector2d EditSession::Position(PointRef p) const {
  // Where the 3D stage takes the detection to be (wireframe predictions where they are).
  return pipeline_->CalibratedPixel(photos_, state_.features.points[p.point], p.point, p.view);
}

PointRef EditSession::Pick(View view, const Eigen::Vector2d& px) const {
  PointRef best;
  double best_d = options_.pick_radius_px * tolerance_scale_;
  for (int i = 0; i < static_cast<int>(state_.features.points.size()); ++i) {
    const PointRef p{i, view};
    if (!Placed(p)) continue;
    const double d = (Position(p) - px).norm();
    if (d <= best_d) best_d = d, best = p;
  }
  return best;
}

std::vector<const Contour*> EditSession::Contours(View view) const {
  std::vector<const Contour*> out;
  if (IsSide(view) && !photos_.has_side) return out;
  for (const Contour& c : IsSide(view) ? generic().side.contours : generic().front.contours) {
    bool placed = !c.nodes.empty();
    for (const std::string& n : c.nodes) placed &= Placed({generic().FindPoint(n), view});
    if (placed) out.push_back(&c);
  }
  return out;
}

const Contour* EditSession::ContourOf(PointRef p) const {
  if (!p.valid()) return nullptr;
  const std::string& name = generic().points[p.point].name;
  for (const Contour* c : Contours(p.view))
    if (std::find(c->nodes.begin(), c->nodes.end(), name) != c->nodes.end()) return c;
  return nullptr;
}

void EditSession::Changed(EditState before) {
  undo_.push_back(std::move(before));
  redo_.clear();
  ++revision_;
}

void EditSession::PointerDown(View view, const Eigen::Vector2d& px, bool stroke) {
  pressed_ = true;
  pointer_view_ = view;
  stroke_flag_ = stroke;
  stroke_.clear();
  const PointRef hit = stroke || tool_ != EditorTool::kPoints ? PointRef() : Pick(view, px);
  dragging_ = hit.valid();
  if (dragging_) {
    selected_ = hit;
    drag_before_ = state_.features;
    drag_offset_ = Position(hit) - px;  // the point keeps its place under the pointer
  } else {
    stroke_.push_back(px);
  }
}

void EditSession::PointerMove(const Eigen::Vector2d& px) {
  if (!pressed_) return;
  if (!dragging_) {
    stroke_.push_back(px);
    return;
  }
  const Eigen::Vector2d to = px + drag_offset_;
  if (Position(selected_) == to) return;
  Place(&state_.features.points[selected_.point], selected_.view, to, true);
  ++revision_;  // the head follows the drag; the undo step is taken on release
}

Status EditSession::PointerUp(const Eigen::Vector2d& px) {
  if (!pressed_) return Status::Ok();
  PointerMove(px);
  pressed_ = false;
  if (dragging_) {
    dragging_ = false;
    if (state_.features.points[selected_.point] != drag_before_.points[selected_.point]) {
      undo_.push_back({std::move(drag_before_), state_.edits});
      redo_.clear();
    }
    drag_before_ = DetectedFeatures();
    return Status::Ok();
  }
  std::vector<Eigen::Vector2d> stroke = std::move(stroke_);
  stroke_.clear();
  if (tool_ == EditorTool::kRelief) return ReliefPointerUp(std::move(stroke));
  if (tool_ == EditorTool::kInflation) return InflationPointerUp(std::move(stroke), stroke_flag_);
  if (tool_ == EditorTool::kCrossSketch) return AddCrossStroke(pointer_view_, stroke);
  double length = 0;
  for (size_t i = 1; i < stroke.size(); ++i) length += (stroke[i] - stroke[i - 1]).norm();
  if (length < options_.pick_radius_px * tolerance_scale_) {  // a click beside the points
    selected_ = PointRef();
    return Status::Ok();
  }
  return Oversketch(pointer_view_, stroke);
}

Status EditSession::MovePoint(PointRef p, const Eigen::Vector2d& px) {
  if (!Placed(p)) return Status::InvalidArgument("that point is not shown in this view");
  const EditState before = state_;
  Place(&state_.features.points[p.point], p.view, px, true);
  Changed(before);
  return Status::Ok();
}

bool EditSession::Pinned(PointRef p) const {
  if (!Placed(p)) return false;
  const ViewPoint& v = state_.features.points[p.point].view(p.view);
  return v.anchored && v.source == PointSource::kOperator;
}

Status EditSession::SetAnchored(PointRef p, bool anchored) {
  if (!Placed(p)) return Status::InvalidArgument("that point is not shown in this view");
  ViewPoint& v = state_.features.points[p.point].view(p.view);
  if (anchored ? v.anchored && v.source == PointSource::kOperator : !v.anchored)
    return Status::Ok();
  const EditState before = state_;
  v.anchored = anchored;
  if (anchored) v.source = PointSource::kOperator;  // the operator vouches for it: a pin
  Changed(before);
  return Status::Ok();
}

const Contour* EditSession::SnapStroke(View view, const Eigen::Vector2d& start,
                                       const Eigen::Vector2d& end, int* first, int* last) const {
  const Contour* contour = nullptr;
  double best = 1e300;
  for (const Contour* c : Contours(view)) {
    int a = -1, b = -1;
    const double snap = options_.sketch_snap_px * tolerance_scale_;
    double da = snap, db = snap;
    for (int k = 0; k < static_cast<int>(c->nodes.size()); ++k) {
      const Eigen::Vector2d q = Position({generic().FindPoint(c->nodes[k]), view});
      if ((q - start).norm() <= da) da = (q - start).norm(), a = k;
      if ((q - end).norm() <= db) db = (q - end).norm(), b = k;
    }
    if (a < 0 || b < 0 || a == b || da + db >= best) continue;
    best = da + db, contour = c, *first = a, *last = b;
  }
  return contour;
}

Status EditSession::Oversketch(View view, const std::vector<Eigen::Vector2d>& stroke,
                               OversketchSummary* summary) {
  std::vector<Eigen::Vector2d> smooth = SmoothStroke(stroke, options_.sketch_min_spacing_px);
  if (smooth.size() < 2) return Status::InvalidArgument("the stroke is too short");
  const Polyline line(std::move(smooth));
  int first = -1, last = -1;
  const Contour* contour = SnapStroke(view, line.p.front(), line.p.back(), &first, &last);
  if (!contour) {
    return Status::InvalidArgument(
        "the stroke does not start and end near two nodes of one contour (within " +
        std::to_string(static_cast<int>(options_.sketch_snap_px * tolerance_scale_)) + " pixels)");
  }
  const int n = static_cast<int>(contour->nodes.size());
  std::vector<int> ids(n);
  std::vector<Eigen::Vector2d> q(n);
  for (int k = 0; k < n; ++k) {
    ids[k] = generic().FindPoint(contour->nodes[k]);
    q[k] = Position({ids[k], view});
  }
  const std::vector<int> stretch = Stretch(q, first, last, contour->closed, line.length());
  const int m = static_cast<int>(stretch.size());
  std::vector<bool> anchored(m);
  for (int j = 0; j < m; ++j) anchored[j] = Pinned({ids[stretch[j]], view});
  const std::vector<double> s = StrokeParameters(line, q, stretch, anchored);
  const EditState before = state_;
  OversketchSummary sum;
  sum.contour = contour->name;
  sum.stretch = stretch;
  for (int j = 0; j < m; ++j) {
    if (anchored[j]) {
      ++sum.anchored;
      continue;
    }
    Place(&state_.features.points[ids[stretch[j]]], view, line.At(s[j]), false);
    ++sum.moved;
  }
  Changed(before);
  if (summary) *summary = std::move(sum);
  return Status::Ok();
}

Status EditSession::RerunSnakes(View view, const std::string& contour, int* moved) {
  DetectedFeatures f = state_.features;
  if (!RefineContourWithSnake(generic(), photos_, view, contour, pipeline_->options().features,
                              &f)) {
    return Status::InvalidArgument("the snakes cannot run on contour " + contour +
                                   " (unknown, not placed, or too small)");
  }
  int changed = 0;
  for (size_t i = 0; i < f.points.size(); ++i) changed += f.points[i] != state_.features.points[i];
  if (moved) *moved = changed;
  if (changed == 0) return Status::Ok();
  EditState before = state_;
  state_.features = std::move(f);
  Changed(std::move(before));
  return Status::Ok();
}

std::vector<Eigen::Vector2d> RoundPixels(std::vector<Eigen::Vector2d> p) {
  for (auto& q : p) q = (q * 100).array().round() / 100;
  return p;
}

void EditSession::SetTool(EditorTool tool) {
  if (tool != tool_)
    EndReliefRegion(), EndCrossSketch(), SetInflationNext(InflationStroke::kSilhouette);
  tool_ = tool;
}

void EditSession::SetReliefMm(double mm) {
  relief_mm_ = std::clamp(mm, -options_.relief.max_height_mm, options_.relief.max_height_mm);
}

Status EditSession::DrawnOutline(View view, const std::vector<Eigen::Vector2d>& outline,
                                 const char* what, std::vector<Eigen::Vector2d>* out) const {
  if (view != View::kFront && view != View::kSide)
    return Status::InvalidArgument(std::string("a ") + what +
                                   " is drawn on the front or the side photo");
  if (IsSide(view) && !photos_.has_side) return Status::InvalidArgument("there is no side photo");
  std::vector<Eigen::Vector2d> region =
      RoundPixels(SmoothStroke(outline, options_.sketch_min_spacing_px));
  if (region.size() > 1 && region.back() == region.front()) region.pop_back();
  if (region.size() < 3 || PolygonArea(region) < 20)
    return Status::InvalidArgument(std::string("the ") + what +
                                   " encloses too little (draw round an area)");
  *out = std::move(region);
  return Status::Ok();
}

Status EditSession::SetReliefRegion(View view, const std::vector<Eigen::Vector2d>& outline) {
  std::vector<Eigen::Vector2d> region;
  if (Status s = DrawnOutline(view, outline, "relief region", &region); !s.ok()) return s;
  region_ = std::move(region);
  region_view_ = view;
  return Status::Ok();
}

Status EditSession::AddReliefStroke(const std::vector<Eigen::Vector2d>& stroke, double mm) {
  if (region_.empty()) return Status::InvalidArgument("draw the relief's region first");
  if (!(std::abs(mm) <= options_.relief.max_height_mm) || mm == 0)
    return Status::InvalidArgument("a relief stroke's height must be nonzero and at most " +
                                   std::to_string(options_.relief.max_height_mm) + " mm");
  ReliefStroke s;
  s.points = RoundPixels(SmoothStroke(stroke, options_.sketch_min_spacing_px));
  s.mm = mm;
  bool enters = false;
  for (const auto& p : s.points) enters |= InsidePolygon(region_, p);
  if (!enters) return Status::InvalidArgument("the relief stroke does not enter its region");
  EditState before = state_;
  std::vector<ReliefEdit>& r = state_.edits.reliefs;
  // Undo may have taken the region's relief away: then this stroke starts it again.
  if (r.empty() || r.back().view != region_view_ || r.back().region != region_)
    r.push_back({region_view_, region_, {}});
  r.back().strokes.push_back(std::move(s));
  Changed(std::move(before));
  return Status::Ok();
}

Status EditSession::AddRelief(const ReliefEdit& relief) {
  if (relief.view != View::kFront && relief.view != View::kSide)
    return Status::InvalidArgument("a relief region is drawn on the front or the side photo");
  if (IsSide(relief.view) && !photos_.has_side)
    return Status::InvalidArgument("there is no side photo");
  if (relief.region.size() < 3) return Status::InvalidArgument("the relief region needs 3 points");
  for (const ReliefStroke& s : relief.strokes)
    if (s.points.empty() || !(std::abs(s.mm) <= options_.relief.max_height_mm))
      return Status::InvalidArgument("a relief stroke is empty or higher than the largest");
  EditState before = state_;
  state_.edits.reliefs.push_back(relief);
  Changed(std::move(before));
  return Status::Ok();
}

Status EditSession::ReliefPointerUp(std::vector<Eigen::Vector2d> stroke) {
  if (region_.empty() || region_view_ != pointer_view_)
    return SetReliefRegion(pointer_view_, stroke);
  return AddReliefStroke(stroke, relief_mm_);
}

Status EditSession::AddInflation(View view, const std::vector<Eigen::Vector2d>& outline) {
  InflationEdit e;
  e.view = view;
  if (Status s = DrawnOutline(view, outline, "silhouette", &e.shape.silhouette); !s.ok()) return s;
  EditState before = state_;
  state_.edits.inflations.push_back(std::move(e));
  local_region_.clear();
  Changed(std::move(before));
  return Status::Ok();
}

void EditSession::SetInflationNext(InflationStroke next) {
  if (next != InflationStroke::kProfile) local_region_.clear();
  inflation_next_ = next;
}

Status EditSession::SetInflationLocalRegion(View view,
                                            const std::vector<Eigen::Vector2d>& outline) {
  if (state_.edits.inflations.empty())
    return Status::InvalidArgument("draw a silhouette first: a local profile edits it");
  if (state_.edits.inflations.back().view != view)
    return Status::InvalidArgument("the local profile's region is drawn in the silhouette's view");
  std::vector<Eigen::Vector2d> region;
  if (Status s = DrawnOutline(view, outline, "local profile's region", &region); !s.ok()) return s;
  local_region_ = std::move(region);
  inflation_next_ = InflationStroke::kProfile;
  return Status::Ok();
}

Status EditSession::SetInflationProfile(const std::vector<Eigen::Vector2d>& stroke) {
  if (state_.edits.inflations.empty())
    return Status::InvalidArgument("draw a silhouette first: the profile shapes its inflation");
  InflationProfile profile;
  Status s = ProfileFromSketch(SmoothStroke(stroke, options_.sketch_min_spacing_px),
                               options_.inflation, &profile);
  if (!s.ok()) return s;
  EditState before = state_;
  InflationShape& shape = state_.edits.inflations.back().shape;
  if (local_region_.empty())
    shape.profile = std::move(profile);
  else
    shape.local.push_back({std::move(local_region_), std::move(profile)});
  local_region_.clear();
  inflation_next_ = InflationStroke::kSilhouette;
  Changed(std::move(before));
  return Status::Ok();
}

Status EditSession::InflationPointerUp(std::vector<Eigen::Vector2d> stroke, bool profile) {
  if (profile || inflation_next_ == InflationStroke::kProfile) return SetInflationProfile(stroke);
  if (inflation_next_ == InflationStroke::kLocalRegion)
    return SetInflationLocalRegion(pointer_view_, stroke);
  return AddInflation(pointer_view_, stroke);
}

bool EditSession::Step(std::vector<EditState>* from, std::vector<EditState>* to) {
  if (from->empty() || pressed_) return false;
  to->push_back(std::move(state_));
  state_ = std::move(from->back());
  from->pop_back();
  // A local region or a pending profile curve was for the inflations as they were.
  SetInflationNext(InflationStroke::kSilhouette);
  if (cross_open_ >= static_cast<int>(state_.edits.cross_sketches.size())) EndCrossSketch();
  ++revision_;
  return true;
}

bool EditSession::Undo() { return Step(&undo_, &redo_); }

bool EditSession::Redo() { return Step(&redo_, &undo_); }

Status EditSession::BuildHead(const EditState& state, PhotoHead* head) const {
  PhotoHead r;
  r.photos = photos_;
  r.features = state.features;
  Status s = pipeline_->Rebuild(&r, &preview_texturer_, /*preview=*/true);
  if (!s.ok()) return s;
  s = ApplySurfaceEdits(generic(), state.edits, options_.inflation, options_.relief,
                        options_.cross_sketch, &r);
  if (!s.ok()) return s;
  *head = std::move(r);
  return Status::Ok();
}

void EditSession::SetHead(PhotoHead head, int revision) {
  head_ = std::move(head);
  head_revision_ = revision;
}

Status EditSession::Rebuild() {
  PhotoHead h;
  const Status s = BuildHead(state_, &h);
  if (!s.ok()) return s;
  SetHead(std::move(h), revision_);
  return Status::Ok();
}

Status EditSession::Finalize(const EditState& state, PhotoHead* result) const {
  DetectedFeatures as_saved = state.features;
  RoundFeaturePixels(&as_saved);
  PhotoHead r;
  Status s = pipeline_->RunWithFeatures(front_, side_, as_saved, &r);
  if (s.ok())
    s = ApplySurfaceEdits(generic(), state.edits, options_.inflation, options_.relief,
                          options_.cross_sketch, &r);
  if (!s.ok()) return s;
  *result = std::move(r);
  return Status::Ok();
}

}  // namespace headclone
