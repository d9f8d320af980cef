#include "features/photo_features.h"

#include "features/structured_snake.h"

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

namespace headclone {

namespace {
// Our front feature points that iBUG 68-point landmarks give directly (averages of indices). The
// landmarks are numbered in image order: 0..16 jaw from the subject's right, 36..41 right eye ...
const std::map<std::string, std::vector<int>>& LandmarkTable() {
  static const std::map<std::string, std::vector<int>> t = {
      {"chin_bottom", {8}},
      {"brow_outer_r", {17}},
      {"brow_outer_top_r", {18}},
      {"brow_top_r", {19}},
      {"brow_inner_top_r", {20}},
      {"brow_inner_r", {21}},
      {"brow_inner_l", {22}},
      {"brow_inner_top_l", {23}},
      {"brow_top_l", {24}},
      {"brow_outer_top_l", {25}},
      {"brow_outer_l", {26}},
      {"nose_tip", {30}},
      {"subnasale", {33}},
      {"nostril_bottom_r", {32}},
      {"alar_base_r", {31}},
      {"nostril_bottom_l", {34}},
      {"alar_base_l", {35}},
      {"eye_outer_corner_r", {36}},
      {"upper_lid_outer_r", {37}},
      {"upper_lid_inner_r", {38}},
      {"eye_inner_corner_r", {39}},
      {"lower_lid_inner_r", {40}},
      {"lower_lid_outer_r", {41}},
      {"upper_lid_center_r", {37, 38}},
      {"lower_lid_center_r", {40, 41}},
      {"eye_inner_corner_l", {42}},
      {"upper_lid_inner_l", {43}},
      {"upper_lid_outer_l", {44}},
      {"eye_outer_corner_l", {45}},
      {"lower_lid_outer_l", {46}},
      {"lower_lid_inner_l", {47}},
      {"upper_lid_center_l", {43, 44}},
      {"lower_lid_center_l", {46, 47}},
      {"pupil_r", {36, 37, 38, 39, 40, 41}},
      {"pupil_l", {42, 43, 44, 45, 46, 47}},
      {"lip_corner_r", {48}},
      {"lip_upper_side_r", {49}},
      {"cupid_bow_r", {50}},
      {"lip_upper_mid", {51}},
      {"cupid_bow_l", {52}},
      {"lip_upper_side_l", {53}},
      {"lip_corner_l", {54}},
      {"lip_lower_side_l", {55, 56}},
      {"lip_lower_mid", {57}},
      {"lip_lower_side_r", {58, 59}},
      {"lip_inner_corner_r", {60}},
      {"lip_inner_upper_side_r", {61}},
      {"lip_inner_upper_mid", {62}},
      {"lip_inner_upper_side_l", {63}},
      {"lip_inner_corner_l", {64}},
      {"lip_inner_lower_side_l", {65}},
      {"lip_inner_lower_mid", {66}},
      {"lip_inner_lower_side_r", {67}},
  };
  return t;
}

// Structured snakes on the contours the landmarks and silhouettes leave to the generic
// wireframe (paper 2.2): each runs coarse to fine on a crop of its region's colour blend, its
// landmark nodes anchored; a free node that ends on a clear edge, near where it started, becomes
// a measurement ("snake"), the others stay wireframe predictions.
struct SnakeRegion {
  const char* contour;
  bool side;
  Eigen::Vector3f weights;  ///< colour blend I = w . RGB, then clamped to [lo, hi]
  float lo, hi;
};
constexpr float kLuma[3] = {0.299f, 0.587f, 0.114f};
const SnakeRegion kSnakeRegions[] = {
    // Face regions: luminance, full range.
    {"brow_l", false, {kLuma[0], kLuma[1], kLuma[2]}, 0.f, 1.f},
    {"brow_r", false, {kLuma[0], kLuma[1], kLuma[2]}, 0.f, 1.f},
    {"nose", false, {kLuma[0], kLuma[1], kLuma[2]}, 0.f, 1.f},
    {"ear", true, {kLuma[0], kLuma[1], kLuma[2]}, 0.f, 1.f},
    // Hair: the dark end stretched (hair is darker than skin; the excess of dark brown).
    {"hairline", false, {0.5f, 0.4f, 0.1f}, 0.f, 0.6f},
    {"side_hairline", true, {0.5f, 0.4f, 0.1f}, 0.f, 0.6f},
};

// A contour no region names (an operator's rerun of the jaw, say): luminance, full range.
const SnakeRegion kDefaultRegion = {"", false, {kLuma[0], kLuma[1], kLuma[2]}, 0.f, 1.f};

}  // namespace

bool RefineContourWithSnake(const GenericHead& head, const NormalizedPhotos& photos, bool side,
                            const std::string& contour_name, const FeatureDetectionOptions& fo,
                            DetectedFeatures* r) {
  const SnakeRegion* region = &kDefaultRegion;
  for (const SnakeRegion& g : kSnakeRegions)
    if (g.side == side && contour_name == g.contour) region = &g;
  if (side && !photos.has_side) return false;
  const Wireframe& wf = side ? head.side : head.front;
  const Contour* contour = nullptr;
  for (const Contour& c : wf.contours)
    if (c.name == contour_name) contour = &c;
  if (!contour || contour->nodes.size() < 2) return false;
  const double max_offset_mm = fo.snake_max_offset_mm, min_edge = fo.snake_min_edge;
  SnakeOptions options;
  options.keep_shape = true;
  options.edge_quantile = 0.98;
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
    const DetectedPoint& d = r->points[ids[k]];
    // No start for this contour (the side wireframe was not fitted).
    if ((side ? d.side_source : d.front_source).empty()) return false;
    snake.nodes.row(k) = (side ? d.side_px : d.front_px).transpose();
    snake.anchored[k] = side ? d.side_anchored : d.front_anchored;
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
  if (!RunSnakeMultiresolution(scalar, 3, options, &local).ok()) return false;
  const Image field = ComputeEdgeField(scalar, options.edge_quantile);
  for (int k = 0; k < n; ++k) {
    if (snake.anchored[k]) continue;
    DetectedPoint& d = r->points[ids[k]];
    const Eigen::Vector2d start = snake.nodes.row(k).transpose();
    const Eigen::Vector2d end = local.nodes.row(k).transpose() + Eigen::Vector2d(x0, y0);
    const double edge = field.Sample(local.nodes(k, 0), local.nodes(k, 1), 0);
    if ((end - start).norm() * frame.mm_per_pixel > 0.95 * max_offset_mm || edge < min_edge)
      continue;
    const double confidence = 0.4 + 0.4 * edge;
    if (side) {
      d.in_side = true;
      d.side_px = end;
      d.side_confidence = confidence;
      d.side_source = "snake";
    } else {
      d.front_px = end;
      d.front_confidence = confidence;
      d.front_source = "snake";
    }
  }
  return true;
}

namespace {

bool OnFrontSilhouette(const FeaturePoint& p) {
  return p.group == "hair_silhouette" || p.name == "head_top" ||
         (p.group == "neck" && p.view == FeatureView::kFront) ||
         p.name.rfind("ear_outermost", 0) == 0;
}
}  // namespace

bool OperatorSource(const std::string& source) {
  return source == "operator" || source == "sketch";
}

std::vector<FeatureObservation> DetectedFeatures::Observations(
    const NormalizedPhotos& photos, const DetectionCalibration* cal) const {
  std::vector<FeatureObservation> obs(points.size());
  const bool use = cal && !cal->empty() && cal->front.size() == points.size();
  for (size_t i = 0; i < points.size(); ++i) {
    const DetectedPoint& d = points[i];
    // An operator's point (placed, or drawn with a stroke) is placed by the generic head's own
    // definition: no calibration.
    if (d.in_front && d.front_source != "wireframe") {
      obs[i].in_front = true;
      const bool correct = use && !OperatorSource(d.front_source);
      obs[i].front = photos.front_frame.ToModel(d.front_px) -
                     (correct ? cal->front[i] : Eigen::Vector2d::Zero());
    }
    if (d.in_side && d.side_source != "wireframe") {
      obs[i].in_side = true;
      const bool correct = use && !OperatorSource(d.side_source);
      obs[i].side =
          photos.side_frame.ToModel(d.side_px) - (correct ? cal->side[i] : Eigen::Vector2d::Zero());
    }
  }
  return obs;
}

DetectionCalibration CalibrateDetection(const GenericHead& head, const NormalizedPhotos& photos,
                                        const DetectedFeatures& detected) {
  DetectionCalibration c;
  const size_t n = head.points.size();
  c.front.assign(n, Eigen::Vector2d::Zero());
  c.side.assign(n, Eigen::Vector2d::Zero());
  const std::vector<FeatureObservation> obs = detected.Observations(photos);
  // The side frame puts z = 0 at the nose tip: compare depths relative to the nose.
  const int nose = head.FindPoint("nose_tip");
  const double nose_z = head.PointPosition(nose).z();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d g = head.PointPosition(static_cast<int>(i));
    if (obs[i].in_front) c.front[i] = obs[i].front - Eigen::Vector2d(g.x(), g.y());
    if (obs[i].in_side) c.side[i] = obs[i].side - Eigen::Vector2d(g.z() - nose_z, g.y());
  }
  return c;
}

Status FeatureDetectionOptions::Check() const {
  if (!(snake_max_offset_mm > 0 && snake_max_offset_mm <= 50))
    return Status::InvalidArgument("snake_max_offset_mm must be in (0, 50]");
  if (!(snake_min_edge >= 0 && snake_min_edge <= 1))
    return Status::InvalidArgument("snake_min_edge must be in [0, 1]");
  return Status::Ok();
}

Status DetectPhotoFeatures(const GenericHead& head, const NormalizedPhotos& photos,
                           DetectedFeatures* out, const FeatureDetectionOptions& options) {
  Status st = options.Check();
  if (!st.ok()) return st;
  const int n = static_cast<int>(head.points.size());
  DetectedFeatures r;
  r.points.assign(n, {});
  const auto& L = photos.front_m.landmarks;
  const ViewFrame& ff = photos.front_frame;

  // 1. Landmarks.
  std::vector<Eigen::Vector2d> gen2, meas2;
  for (const auto& [name, ids] : LandmarkTable()) {
    const int i = head.FindPoint(name);
    if (i < 0) continue;
    Eigen::Vector2d px = Eigen::Vector2d::Zero();
    for (int k : ids) px += L[k];
    px /= ids.size();
    DetectedPoint& d = r.points[i];
    d.in_front = true;
    d.front_px = px;
    d.front_confidence = 0.9;
    d.front_anchored = true;
    d.front_source = "landmark";
    const Eigen::Vector3d g = head.PointPosition(i);
    gen2.emplace_back(g.x(), g.y());
    meas2.push_back(ff.ToModel(px));
  }
  // 2. The generic front wireframe fitted to them (scale and translation in the model frame).
  Eigen::MatrixXd G(gen2.size(), 3), M(gen2.size(), 3);
  for (size_t k = 0; k < gen2.size(); ++k) {
    G.row(k) << gen2[k].x(), gen2[k].y(), 0;
    M.row(k) << meas2[k].x(), meas2[k].y(), 0;
  }
  const Similarity front_fit = FitScaleTranslation(G, M);
  auto predict_front = [&](int i) {
    const Eigen::Vector3d g = head.PointPosition(i);
    return Eigen::Vector2d(front_fit.scale * g.x() + front_fit.translation.x(),
                           front_fit.scale * g.y() + front_fit.translation.y());
  };
  const auto& fl = photos.front_m.left_edge;
  const auto& fr = photos.front_m.right_edge;
  for (int i = 0; i < n; ++i) {
    const FeaturePoint& p = head.points[i];
    DetectedPoint& d = r.points[i];
    if (p.view == FeatureView::kSide || d.in_front) continue;
    d.in_front = true;
    d.front_px = ff.ToPixel(predict_front(i));
    d.front_confidence = 0.3;
    d.front_source = "wireframe";
    // 3a. The face outline below the ears: onto dlib's jaw contour (landmarks 0..16), nearest
    // point, since the contour's samples do not correspond to ours one by one.
    if (p.group == "outline" && p.name != "head_top" && p.name.rfind("face_temple", 0) != 0 &&
        p.name.rfind("face_cheekbone", 0) != 0) {
      double best = 1e300;
      Eigen::Vector2d q = d.front_px;
      for (int k = 0; k < 16; ++k) {
        const Eigen::Vector2d a = L[k], b = L[k + 1];
        const double t = std::clamp(
            (d.front_px - a).dot(b - a) / std::max((b - a).squaredNorm(), 1e-9), 0.0, 1.0);
        const Eigen::Vector2d c = a + t * (b - a);
        if ((c - d.front_px).squaredNorm() < best) best = (c - d.front_px).squaredNorm(), q = c;
      }
      d.front_px = q;
      d.front_confidence = 0.7;
      d.front_source = "landmark_contour";
      continue;
    }
    // 3b. Points on the head's outline: onto the silhouette at the predicted height.
    if (OnFrontSilhouette(p)) {
      if (p.name == "head_top") {
        d.front_px.y() = photos.front_m.top_row + 0.5;
      } else {
        // The nearest point of that side's silhouette boundary (where the outline runs nearly
        // horizontally, at the top of the head, a horizontal search would miss it).
        const bool left_side = head.PointPosition(i).x() > 0;  // subject's left: image right
        const int r0 = static_cast<int>(d.front_px.y());
        double best = 1e300;
        Eigen::Vector2d q(-1, -1);
        for (int row = std::max(0, r0 - 60); row <= std::min(ff.height - 1, r0 + 60); ++row) {
          const int e = left_side ? fr[row] : fl[row];
          if (e < 0) continue;
          const Eigen::Vector2d c(e + 0.5, row + 0.5);
          if ((c - d.front_px).squaredNorm() < best) best = (c - d.front_px).squaredNorm(), q = c;
        }
        if (q.x() < 0) continue;
        // A silhouette far from the prediction is something else (shoulders, a collar, hair
        // standing out): keep the prediction then.
        if ((q - d.front_px).norm() * ff.mm_per_pixel > 12.0) continue;
        d.front_px = q;
      }
      d.front_confidence = 0.7;
      d.front_source = "silhouette";
    }
  }

  // A closed mouth: the inner lip points lie on one line, and the upper one must not end up
  // below the lower one (the lips would cross).
  const int up = head.FindPoint("lip_inner_upper_mid"), lo = head.FindPoint("lip_inner_lower_mid");
  if (r.points[lo].front_px.y() < r.points[up].front_px.y()) {
    const double m = 0.5 * (r.points[lo].front_px.y() + r.points[up].front_px.y());
    r.points[lo].front_px.y() = r.points[up].front_px.y() = m;
  }

  // 4. Side: profile and back of the head from the silhouette, at heights the front gives.
  if (photos.has_side) {
    const ViewFrame& sf = photos.side_frame;
    const auto& se = photos.side_m.front_edge;
    const auto& sb = photos.side_m.back_edge;
    auto model_y = [&](int i) {
      // The point's own front measurement when it has one, else the fitted generic height.
      if (r.points[i].in_front && r.points[i].front_source != "wireframe")
        return ff.ToModel(r.points[i].front_px).y();
      return predict_front(i).y();
    };
    for (const Contour* c :
         {&head.side.contours[0], &head.side.contours[1]}) {  // profile, back of head
      const bool back = c->name == "back_of_head";
      for (const auto& name : c->nodes) {
        const int i = head.FindPoint(name);
        DetectedPoint& d = r.points[i];
        if (d.in_side) continue;
        double y = model_y(i);
        int row = static_cast<int>(sf.ToPixel({0, y}).y());
        if (name == "head_top") row = photos.side_m.top_row;
        row = std::clamp(row, 0, sf.height - 1);
        const int e = back ? sb[row] : se[row];
        if (e < 0) continue;
        d.in_side = true;
        d.side_px = {e + 0.5, row + 0.5};
        d.side_confidence = 0.8;
        d.side_source = "profile";
        d.side_anchored = name == "nose_tip" || name == "chin_bottom" || name == "head_top";
      }
    }
  }
  // 5. Side points off the profile (ear, side hairline): the generic side wireframe mapped onto
  // the detected profile by scale and translation, as the snakes' start.
  if (photos.has_side) {
    const ViewFrame& sf = photos.side_frame;
    const double nose_z = head.PointPosition(head.FindPoint("nose_tip")).z();
    std::vector<Eigen::Vector3d> g, m;
    for (int i = 0; i < n; ++i) {
      if (!r.points[i].in_side) continue;
      const Eigen::Vector3d p = head.PointPosition(i);
      const Eigen::Vector2d q = sf.ToModel(r.points[i].side_px);
      g.emplace_back(p.z() - nose_z, p.y(), 0);
      m.emplace_back(q.x(), q.y(), 0);
    }
    if (g.size() >= 4) {
      Eigen::MatrixXd G(g.size(), 3), M(m.size(), 3);
      for (size_t k = 0; k < g.size(); ++k)
        G.row(k) = g[k].transpose(), M.row(k) = m[k].transpose();
      const Similarity side_fit = FitScaleTranslation(G, M);
      for (const char* name : {"ear", "side_hairline"}) {
        for (const Contour& c : head.side.contours) {
          if (c.name != name) continue;
          for (const auto& node : c.nodes) {
            const int i = head.FindPoint(node);
            const Eigen::Vector3d p = head.PointPosition(i);
            r.points[i].side_px =
                sf.ToPixel({side_fit.scale * (p.z() - nose_z) + side_fit.translation.x(),
                            side_fit.scale * p.y() + side_fit.translation.y()});
            r.points[i].side_source = "wireframe";
          }
        }
      }
    }
  }
  if (options.snakes)
    for (const SnakeRegion& region : kSnakeRegions)
      RefineContourWithSnake(head, photos, region.side, region.contour, options, &r);
  *out = std::move(r);
  return Status::Ok();
}

Eigen::Vector2d RoundFeaturePixel(const Eigen::Vector2d& p) {
  return {std::round(p.x() * 100) / 100, std::round(p.y() * 100) / 100};
}

void RoundFeaturePixels(DetectedFeatures* f) {
  for (DetectedPoint& d : f->points) {
    d.front_px = RoundFeaturePixel(d.front_px);
    d.side_px = RoundFeaturePixel(d.side_px);
  }
}

// No photo is a million pixels across (ImageReadOptions allows 100 megapixels).
constexpr double kMaxFeaturePixel = 1e6;

Status ReadFeaturesJson(const std::string& path, const GenericHead& head, DetectedFeatures* out) {
  std::ifstream in(path);
  if (!in) return Status::InputError(path + ": cannot open");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    return Status::InputError(path + ": malformed JSON: " + e.what());
  }
  DetectedFeatures r;
  r.points.assign(head.points.size(), {});
  std::vector<char> seen(head.points.size(), 0);
  try {
    for (const auto& p : j.at("points")) {
      const std::string name = p.at("name");
      const int i = head.FindPoint(name);
      if (i < 0) return Status::InputError(path + ": unknown feature point '" + name + "'");
      if (seen[i]) return Status::InputError(path + ": feature point '" + name + "' appears twice");
      seen[i] = 1;
      DetectedPoint& d = r.points[i];
      auto view = [&](const char* key, bool* in_view, Eigen::Vector2d* px, double* conf,
                      bool* anchored, std::string* source) -> Status {
        if (!p.contains(key)) return Status::Ok();
        const auto& v = p.at(key);
        const double x = v.at("px").at(0), y = v.at("px").at(1);
        if (!std::isfinite(x) || !std::isfinite(y)) {
          return Status::InputError(path + ": point '" + name + "' has a non-finite " + key +
                                    " position");
        }
        if (std::abs(x) > kMaxFeaturePixel || std::abs(y) > kMaxFeaturePixel) {
          return Status::InputError(path + ": point '" + name + "' has a " + key +
                                    " position beyond any photo (" + std::to_string(x) + ", " +
                                    std::to_string(y) + ")");
        }
        *in_view = true;
        *px = {x, y};
        *conf = v.value("confidence", 1.0);
        *anchored = v.value("anchored", false);
        *source = v.value("source", std::string("operator"));
        return Status::Ok();
      };
      Status s = view("front", &d.in_front, &d.front_px, &d.front_confidence, &d.front_anchored,
                      &d.front_source);
      if (s.ok())
        s = view("side", &d.in_side, &d.side_px, &d.side_confidence, &d.side_anchored,
                 &d.side_source);
      if (!s.ok()) return s;
    }
  } catch (const nlohmann::json::exception& e) {
    return Status::InputError(path + ": not a headclone features file: " + e.what());
  }
  for (size_t i = 0; i < seen.size(); ++i)
    if (!seen[i])
      return Status::InputError(path + ": feature point '" + head.points[i].name + "' is missing");
  *out = std::move(r);
  return Status::Ok();
}

}  // namespace headclone
