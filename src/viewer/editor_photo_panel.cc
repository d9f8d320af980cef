#include "viewer/editor_photo_panel.h"

#include <algorithm>

namespace headclone {

namespace {

ImVec2 Im(const Eigen::Vector2d& p) {
  return ImVec2(static_cast<float>(p.x()), static_cast<float>(p.y()));
}

/// Point colours: the operator's blue; detections from red (unsure) to green (sure); the
/// wireframe's predictions grey.
ImU32 PointColour(PointSource source, double confidence) {
  if (OperatorSource(source)) return IM_COL32(40, 120, 255, 255);
  if (source == PointSource::kWireframe) return IM_COL32(150, 150, 150, 255);
  const double c = std::clamp(confidence, 0.0, 1.0);
  return IM_COL32(static_cast<int>(255 * std::min(1.0, 2 * (1 - c))),
                  static_cast<int>(255 * std::min(1.0, 2 * c)), 40, 255);
}

/// A closed outline of photo pixels on the panel of view `v`.
void DrawOutline(ImDrawList* dl, const EditorLayout& layout, View v,
                 const std::vector<Eigen::Vector2d>& outline, ImU32 col, float width) {
  std::vector<ImVec2> line;
  for (const auto& s : outline) line.push_back(Im(layout.ToScreen(v, s)));
  dl->AddPolyline(line.data(), static_cast<int>(line.size()), col, ImDrawFlags_Closed, width);
}

/// The inflations' silhouettes drawn in the view (cyan, the last one, which profile curves edit,
/// thicker), the last one's local profiles' regions and the one being drawn (magenta).
void DrawInflations(ImDrawList* dl, const EditorLayout& layout, const EditSession& session,
                    View v) {
  const std::vector<InflationEdit>& inflations = session.inflations();
  for (size_t i = 0; i < inflations.size(); ++i) {
    if (inflations[i].view != v) continue;
    const bool last = i + 1 == inflations.size();
    DrawOutline(dl, layout, v, inflations[i].shape.silhouette, IM_COL32(60, 225, 235, 230),
                last ? 2.5f : 1.5f);
    if (!last) continue;
    for (const LocalProfile& l : inflations[i].shape.local)
      DrawOutline(dl, layout, v, l.region, IM_COL32(230, 80, 230, 200), 1.5f);
    if (!session.local_region().empty())
      DrawOutline(dl, layout, v, session.local_region(), IM_COL32(230, 80, 230, 255), 2.5f);
  }
}

/// The cross sketches' strokes drawn in the view (violet; the open sketch's thicker).
void DrawCrossSketches(ImDrawList* dl, const EditorLayout& layout, const EditSession& session,
                       View v) {
  const std::vector<CrossSketchEdit>& sketches = session.cross_sketches();
  for (size_t i = 0; i < sketches.size(); ++i) {
    if (sketches[i].view != v) continue;
    const bool open = static_cast<int>(i) == session.open_cross_sketch();
    for (const auto& st : sketches[i].strokes) {
      std::vector<ImVec2> line;
      for (const auto& s : st) line.push_back(Im(layout.ToScreen(v, s)));
      dl->AddPolyline(line.data(), static_cast<int>(line.size()), IM_COL32(160, 100, 255, 240), 0,
                      open ? 2.5f : 1.5f);
    }
  }
}

}  // namespace

/// One photo in its panel with the view's contours, points and the stroke being drawn.
void DrawEditorPhotoPanel(ImDrawList* dl, const EditorLayout& layout, const EditSession& session,
                          View v, ImTextureID texture, const Image& img) {
  const EditorLayout::Panel& p = v == View::kSide ? layout.side : layout.front;
  dl->PushClipRect(ImVec2(p.x, p.y), ImVec2(p.x + p.w, p.y + p.h), false);
  dl->AddImage(texture, Im(layout.ToScreen(v, {0, 0})),
               Im(layout.ToScreen(v, {double(img.width), double(img.height)})));
  for (const Contour* c : session.Contours(v)) {
    std::vector<ImVec2> line;
    for (const std::string& n : c->nodes)
      line.push_back(Im(layout.ToScreen(v, session.Position({session.generic().FindPoint(n), v}))));
    dl->AddPolyline(line.data(), static_cast<int>(line.size()), IM_COL32(255, 230, 90, 200),
                    c->closed ? ImDrawFlags_Closed : 0, 1.5f);
  }
  for (int i = 0; i < static_cast<int>(session.features().points.size()); ++i) {
    const PointRef r{i, v};
    if (!session.Placed(r)) continue;
    const ViewPoint& d = session.features().points[i].view(v);
    const Eigen::Vector2d q = layout.ToScreen(v, session.Position(r));
    const ImU32 col = PointColour(d.source, d.confidence);
    if (session.Pinned(r))
      dl->AddRectFilled(Im(q - Eigen::Vector2d(4, 4)), Im(q + Eigen::Vector2d(4, 4)), col);
    else
      dl->AddCircleFilled(Im(q), 3.5f, col);
    if (session.selected() == r) dl->AddCircle(Im(q), 8.f, IM_COL32(255, 255, 255, 255), 0, 2.f);
  }
  // The relief region being drawn on (dashed orange), and its strokes: red pushes, green pulls.
  if (!session.relief_region().empty() && session.relief_view() == v) {
    std::vector<ImVec2> line;
    for (const auto& s : session.relief_region()) line.push_back(Im(layout.ToScreen(v, s)));
    dl->AddPolyline(line.data(), static_cast<int>(line.size()), IM_COL32(255, 150, 40, 230),
                    ImDrawFlags_Closed, 2.f);
    const std::vector<ReliefEdit>& r = session.reliefs();
    if (!r.empty() && r.back().view == v && r.back().region == session.relief_region()) {
      for (const ReliefStroke& st : r.back().strokes) {
        line.clear();
        for (const auto& s : st.points) line.push_back(Im(layout.ToScreen(v, s)));
        const ImU32 col = st.mm < 0 ? IM_COL32(230, 60, 60, 230) : IM_COL32(60, 210, 90, 230);
        if (line.size() == 1)
          dl->AddCircleFilled(line[0], 3.f, col);
        else
          dl->AddPolyline(line.data(), static_cast<int>(line.size()), col, 0, 2.5f);
      }
    }
  }
  DrawInflations(dl, layout, session, v);
  DrawCrossSketches(dl, layout, session, v);
  if (session.stroke().size() > 1 && session.pointer_view() == v) {
    std::vector<ImVec2> line;
    for (const auto& s : session.stroke()) line.push_back(Im(layout.ToScreen(v, s)));
    dl->AddPolyline(line.data(), static_cast<int>(line.size()), IM_COL32(40, 120, 255, 255), 0,
                    2.5f);
  }
  dl->PopClipRect();
}

}  // namespace headclone
