// Structured snakes on the contours the landmarks and silhouettes leave to the generic
// wireframe (paper 2.2): each runs coarse to fine on a crop of its region's colour blend, its
// landmark nodes anchored; a free node that ends on a clear edge, near where it started, becomes
// a measurement ("snake"), the others stay wireframe predictions.
#include "features/contour_snakes.h"

#include <algorithm>

#include "features/structured_snake.h"

namespace headclone {
namespace {

struct SnakeRegion {
  const char* contour;
  View view;
  Eigen::Vector3f weights;  ///< colour blend I = w . RGB, then clamped to [lo, hi]
  float lo, hi;
};
constexpr float kLuma[3] = {0.299f, 0.587f, 0.114f};
const SnakeRegion kSnakeRegions[] = {
    // Face regions: luminance, full range.
    {"brow_l", View::kFront, {kLuma[0], kLuma[1], kLuma[2]}, 0.f, 1.f},
    {"brow_r", View::kFront, {kLuma[0], kLuma[1], kLuma[2]}, 0.f, 1.f},
    {"nose", View::kFront, {kLuma[0], kLuma[1], kLuma[2]}, 0.f, 1.f},
    {"ear", View::kSide, {kLuma[0], kLuma[1], kLuma[2]}, 0.f, 1.f},
    // Hair: the dark end stretched (hair is darker than skin; the excess of dark brown).
    {"hairline", View::kFront, {0.5f, 0.4f, 0.1f}, 0.f, 0.6f},
    {"side_hairline", View::kSide, {0.5f, 0.4f, 0.1f}, 0.f, 0.6f},
};

// A contour no region names (an operator's rerun of the jaw, say): luminance, full range.
const SnakeRegion kDefaultRegion = {"", View::kFront, {kLuma[0], kLuma[1], kLuma[2]}, 0.f, 1.f};

}  // namespace

bool RefineContourWithSnake(const GenericHead& head, const NormalizedPhotos& photos, View view,
                            const std::string& contour_name, const FeatureDetectionOptions& fo,
                            DetectedFeatures* r, Status* failure) {
  if (failure) *failure = Status::Ok();
  const SnakeRegion* region = &kDefaultRegion;
  for (const SnakeRegion& g : kSnakeRegions)
    if (g.view == view && contour_name == g.contour) region = &g;
  const bool side = view == View::kSide;
  if (side && !photos.has_side) return false;
  const Wireframe& wf = side ? head.side : head.front;
  const Contour* contour = nullptr;
  for (const Contour& c : wf.contours)
    if (c.name == contour_name) contour = &c;
  if (!contour || contour->nodes.size() < 2) return false;
  const double max_offset_mm = fo.snake_max_offset_mm, min_edge = fo.snake_min_edge;
  SnakeOptions options = fo.snake;
  const Image& image = side ? photos.side : photos.front;
  const ViewFrame& frame = side ? photos.side_frame : photos.front_frame;
  options.max_offset = max_offset_mm / frame.mm_per_pixel;
  const int n = static_cast<int>(contour->nodes.size());
  Snake snake;
  snake.closed = contour->closed;
  snake.nodes.resize(n, 2);
  snake.anchored.assign(n, false);
  std::vector<int> ids(n);
  for (int k = 0; k < n; ++k) {
    ids[k] = head.FindPoint(contour->nodes[k]);
    const ViewPoint& d = r->points[ids[k]].view(view);
    // No start for this contour (the side wireframe was not fitted).
    if (d.source == PointSource::kNone) return false;
    snake.nodes.row(k) = d.px.transpose();
    snake.anchored[k] = d.anchored;
  }
  // The crop: the contour's box with room for the coarsest level and the allowed offset.
  const double margin = max_offset_mm / frame.mm_per_pixel + 24;
  const Eigen::Vector2d lo = snake.nodes.colwise().minCoeff().transpose().array() - margin;
  const Eigen::Vector2d hi = snake.nodes.colwise().maxCoeff().transpose().array() + margin;
  const int x0 = std::clamp(static_cast<int>(lo.x()), 0, image.width - 1),
            y0 = std::clamp(static_cast<int>(lo.y()), 0, image.height - 1);
  const int x1 = std::clamp(static_cast<int>(hi.x()) + 1, x0 + 1, image.width),
            y1 = std::clamp(static_cast<int>(hi.y()) + 1, y0 + 1, image.height);
  if (x1 - x0 < 16 || y1 - y0 < 16) return false;
  Image crop(x1 - x0, y1 - y0, image.channels);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      for (int c = 0; c < image.channels; ++c) crop.at(x - x0, y - y0, c) = image.at(x, y, c);
  const Image scalar = BlendColours(crop, region->weights, region->lo, region->hi);
  Snake local = snake;
  local.nodes.col(0).array() -= x0;
  local.nodes.col(1).array() -= y0;
  if (Status s = RunSnakeMultiresolution(scalar, 3, options, &local); !s.ok()) {
    if (failure) *failure = s;
    return false;
  }
  const Image field = ComputeEdgeField(scalar, options.edge_quantile);
  for (int k = 0; k < n; ++k) {
    if (snake.anchored[k]) continue;
    ViewPoint& d = r->points[ids[k]].view(view);
    const Eigen::Vector2d start = snake.nodes.row(k).transpose();
    const Eigen::Vector2d end = local.nodes.row(k).transpose() + Eigen::Vector2d(x0, y0);
    const double edge = field.Sample(local.nodes(k, 0), local.nodes(k, 1), 0);
    if ((end - start).norm() * frame.mm_per_pixel > 0.95 * max_offset_mm || edge < min_edge)
      continue;
    // Seen in the view now (a side start from the wireframe was not; a front one was).
    d.seen = true;
    d.px = end;
    d.confidence = 0.4 + 0.4 * edge;
    d.source = PointSource::kSnake;
  }
  return true;
}

Status RefineContoursWithSnakes(const GenericHead& head, const NormalizedPhotos& photos,
                                const FeatureDetectionOptions& options, DetectedFeatures* r) {
  for (const SnakeRegion& region : kSnakeRegions) {
    Status failure;
    RefineContourWithSnake(head, photos, region.view, region.contour, options, r, &failure);
    if (!failure.ok()) {
      return Status::ProcessingError(std::string("features: the snake on the ") +
                                     ViewName(region.view) + " contour '" + region.contour +
                                     "' failed: " + failure.message());
    }
  }
  return Status::Ok();
}

}  // namespace headclone
