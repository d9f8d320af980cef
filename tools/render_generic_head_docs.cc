// render_generic_head_docs: renders the generic head for docs/generic_head.md with the project's
// own offscreen renderer: front, side and three-quarter views, shaded, and with the feature
// points (coloured by group) and the wireframe contours drawn over them.
//
// Usage: render_generic_head_docs GENERIC_MODELS_FOLDER OUTPUT_FOLDER

#include <cstdio>
#include <filesystem>
#include <map>

#include "core/generic_head.h"
#include "render/offscreen_renderer.h"

namespace headclone {
namespace {

Eigen::Vector3f GroupColor(const std::string& group) {
  static const std::map<std::string, Eigen::Vector3f> colors = {
      {"outline", {0.9f, 0.2f, 0.2f}},  {"hair_silhouette", {0.6f, 0.3f, 0.9f}},
      {"hairline", {0.9f, 0.5f, 0.1f}}, {"brows", {0.2f, 0.7f, 0.2f}},
      {"eyes", {0.1f, 0.5f, 0.95f}},    {"nose", {0.95f, 0.8f, 0.1f}},
      {"mouth", {0.95f, 0.2f, 0.6f}},   {"chin", {0.2f, 0.8f, 0.8f}},
      {"cheeks", {0.5f, 0.9f, 0.4f}},   {"ears", {0.8f, 0.4f, 0.2f}},
      {"profile", {0.9f, 0.2f, 0.2f}},  {"neck", {0.4f, 0.4f, 0.9f}},
      {"back", {0.6f, 0.3f, 0.9f}},     {"side_hair", {0.9f, 0.5f, 0.1f}}};
  auto it = colors.find(group);
  return it == colors.end() ? Eigen::Vector3f(0.1f, 0.1f, 0.1f) : it->second;
}

int Run(const std::string& models, const std::string& out) {
  GenericHead head;
  Status s = LoadGenericHead(models, &head);
  if (!s.ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    return 3;
  }
  std::unique_ptr<OffscreenRenderer> renderer;
  s = OffscreenRenderer::Create(&renderer);
  if (!s.ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    return 4;
  }
  std::filesystem::create_directories(out);
  const BoundingBox box = ComputeBoundingBox(head.mesh.V);
  struct ViewSpec {
    View view;
    const char* name;
    const Wireframe* wire;
  };
  const ViewSpec views[] = {{View::kFront, "front", &head.front},
                            {View::kSide, "side", &head.side},
                            {View::kThreeQuarter, "three_quarter", nullptr}};
  for (const auto& v : views) {
    const Camera cam = FrameBox(box, v.view, 640, 640, 1.08);
    RenderOptions ro;
    RenderResult shaded;
    if (!(s = renderer->Render(head.mesh, cam, ro, &shaded)).ok()) break;
    if (!(s = WriteImage(out + "/generic_head_" + v.name + ".png", shaded.color)).ok()) break;
    Image marked = shaded.color;
    auto visible = [&](const Eigen::Vector3d& p) {
      const Eigen::Vector2d q = cam.Project(p);
      const int x = static_cast<int>(q.x()), y = static_cast<int>(q.y());
      if (x < 0 || y < 0 || x >= cam.width || y >= cam.height) return false;
      float nearest = shaded.DepthAt(x, y);  // small neighbourhood: points sit on silhouettes
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx)
          if (x + dx >= 0 && y + dy >= 0 && x + dx < cam.width && y + dy < cam.height)
            nearest = std::max(nearest, std::isfinite(shaded.DepthAt(x + dx, y + dy))
                                            ? shaded.DepthAt(x + dx, y + dy)
                                            : nearest);
      return cam.Depth(p) <= nearest + 2.5;
    };
    if (v.wire) {
      for (const auto& c : v.wire->contours) {
        const size_t n = c.nodes.size();
        for (size_t k = 0; k + (c.closed ? 0 : 1) < n && n > 1; ++k) {
          const Eigen::Vector3d a = head.PointPosition(head.FindPoint(c.nodes[k]));
          const Eigen::Vector3d b = head.PointPosition(head.FindPoint(c.nodes[(k + 1) % n]));
          if (c.name.find("points") != std::string::npos) continue;  // loose points: no lines
          DrawLine(&marked, cam.Project(a), cam.Project(b), 1.5, {0.15f, 0.15f, 0.15f});
        }
      }
    }
    for (size_t i = 0; i < head.points.size(); ++i) {
      const auto& p = head.points[i];
      const bool shown = v.view == View::kFront ? p.view != FeatureView::kSide
                         : v.view == View::kSide
                             ? p.view != FeatureView::kFront && !p.name.ends_with("_r")
                             : true;
      const Eigen::Vector3d pos = head.PointPosition(static_cast<int>(i));
      if (!shown || !visible(pos)) continue;
      DrawDisc(&marked, cam.Project(pos), 3.2, {0.f, 0.f, 0.f});
      DrawDisc(&marked, cam.Project(pos), 2.3, GroupColor(p.group));
    }
    if (!(s = WriteImage(out + "/generic_head_" + v.name + "_points.png", marked)).ok()) break;
  }
  if (!s.ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    return 5;
  }
  return 0;
}

}  // namespace
}  // namespace headclone

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: render_generic_head_docs GENERIC_MODELS_FOLDER OUTPUT_FOLDER\n");
    return 2;
  }
  return headclone::Run(argv[1], argv[2]);
}
