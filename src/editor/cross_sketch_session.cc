// The cross sketch tool of the editor's session (EditSession, editor/edit_session.h): hatching
// strokes drawn on a photo, each one undo step, the sketch's patch rebuilt from all of them.
#include "editor/edit_session.h"

namespace headclone {

Status EditSession::AddCrossStroke(View view, const std::vector<Eigen::Vector2d>& stroke) {
  if (view != View::kFront && view != View::kSide)
    return Status::InvalidArgument("a cross sketch is drawn on the front or the side photo");
  if (view == View::kSide && !photos_.has_side)
    return Status::InvalidArgument("there is no side photo");
  std::vector<Eigen::Vector2d> s =
      RoundPixels(SmoothStroke(stroke, options_.sketch_min_spacing_px));
  double length = 0;
  for (size_t i = 1; i < s.size(); ++i) length += (s[i] - s[i - 1]).norm();
  if (s.size() < 2 || length < 3) return Status::InvalidArgument("the stroke is too short");
  EditState before = state_;
  std::vector<CrossSketchEdit>& c = state_.edits.cross_sketches;
  if (cross_open_ < 0 || cross_open_ != static_cast<int>(c.size()) - 1 || c.back().view != view) {
    c.push_back({view, {}});
    cross_open_ = static_cast<int>(c.size()) - 1;
  }
  c.back().strokes.push_back(std::move(s));
  Changed(std::move(before));
  return Status::Ok();
}

}  // namespace headclone
