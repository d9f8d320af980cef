#include "features/photo_features.h"

#include <algorithm>
#include <map>
#include <utility>

#include "features/contour_snakes.h"
#include "features/eye_aperture.h"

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

bool OnFrontSilhouette(const FeaturePoint& p) {
  return p.group == "hair_silhouette" || p.name == "head_top" ||
         (p.group == "neck" && p.view == FeatureView::kFront) ||
         p.name.rfind("ear_outermost", 0) == 0;
}

// 1. Landmarks, and 2. the generic front wireframe fitted to them (scale and translation in the
// model frame, as an orthographic camera would have seen the landmarks): the fit is returned.
Similarity PlaceLandmarks(const GenericHead& head, const NormalizedPhotos& photos,
                          DetectedFeatures* r) {
  const auto& L = photos.front_m.landmarks;
  const ViewFrame& ff = photos.front_frame;
  std::vector<Eigen::Vector2d> gen2, meas2;
  for (const auto& [name, ids] : LandmarkTable()) {
    const int i = head.FindPoint(name);
    if (i < 0) continue;
    Eigen::Vector2d px = Eigen::Vector2d::Zero();
    for (int k : ids) px += L[k];
    px /= ids.size();
    r->points[i].front = {true, px, 0.9, true, PointSource::kLandmark};
    const Eigen::Vector3d g = head.PointPosition(i);
    gen2.emplace_back(g.x(), g.y());
    meas2.push_back(ff.OrthographicModel(ff.ToModel(px), g.z()));  // as orthographic
  }
  Eigen::MatrixXd G(gen2.size(), 3), M(gen2.size(), 3);
  for (size_t k = 0; k < gen2.size(); ++k) {
    G.row(k) << gen2[k].x(), gen2[k].y(), 0;
    M.row(k) << meas2[k].x(), meas2[k].y(), 0;
  }
  return FitScaleTranslation(G, M);
}

// dlib's points of a closed eye stand an almond open: where the eye is closed (eye_aperture.h),
// the lid points meet on its lash line instead, a twentieth of the eye's width apart (two feature
// points never coincide for the DFFD).
void CloseClosedEyes(const GenericHead& head, DetectedFeatures* r) {
  struct Eye {
    const char* upper[3];  // the upper lid points at dlib's second and third point, and between
    const char* lower[3];  // the lower lid points under them
  };
  const Eye eyes[2] = {{{"upper_lid_outer_r", "upper_lid_center_r", "upper_lid_inner_r"},
                        {"lower_lid_outer_r", "lower_lid_center_r", "lower_lid_inner_r"}},
                       {{"upper_lid_inner_l", "upper_lid_center_l", "upper_lid_outer_l"},
                        {"lower_lid_inner_l", "lower_lid_center_l", "lower_lid_outer_l"}}};
  for (int k = 0; k < 2; ++k) {
    const EyeAperture& a = r->eyes[k];
    if (!a.closed) continue;
    const double gap = 0.025 * a.width_px;
    for (int j = 0; j < 3; ++j) {
      const int u = head.FindPoint(eyes[k].upper[j]), l = head.FindPoint(eyes[k].lower[j]);
      if (u >= 0) r->points[u].front.px.y() = a.lid_line_y[j] - gap;
      if (l >= 0) r->points[l].front.px.y() = a.lid_line_y[j] + gap;
    }
  }
}

// A point of the generic front wireframe as the fit places it (model frame, mm), as an
// orthographic camera would see it.
Eigen::Vector2d PredictFront(const GenericHead& head, const Similarity& front_fit, int i) {
  const Eigen::Vector3d g = head.PointPosition(i);
  return Eigen::Vector2d(front_fit.scale * g.x() + front_fit.translation.x(),
                         front_fit.scale * g.y() + front_fit.translation.y());
}

// Its pixel in the front photo (where the photo's camera sees it).
Eigen::Vector2d PredictFrontPixel(const GenericHead& head, const NormalizedPhotos& photos,
                                  const Similarity& front_fit, int i) {
  const ViewFrame& ff = photos.front_frame;
  return ff.ToPixel(
      ff.PerspectiveModel(PredictFront(head, front_fit, i), head.PointPosition(i).z()));
}

// 3a. The face outline below the ears: onto dlib's jaw contour (landmarks 0..16), nearest point,
// since the contour's samples do not correspond to ours one by one.
Eigen::Vector2d NearestOnJaw(const std::array<Eigen::Vector2d, 68>& L, const Eigen::Vector2d& px) {
  double best = 1e300;
  Eigen::Vector2d q = px;
  for (int k = 0; k < 16; ++k) {
    const Eigen::Vector2d a = L[k], b = L[k + 1];
    const double t =
        std::clamp((px - a).dot(b - a) / std::max((b - a).squaredNorm(), 1e-9), 0.0, 1.0);
    const Eigen::Vector2d c = a + t * (b - a);
    if ((c - px).squaredNorm() < best) best = (c - px).squaredNorm(), q = c;
  }
  return q;
}

// 3b. A point on the head's outline: onto the silhouette at the predicted height. False (the
// prediction stays) when that side's silhouette has no row near it or lies far from it.
bool OntoFrontSilhouette(const GenericHead& head, const NormalizedPhotos& photos, int i,
                         ViewPoint* d) {
  const ViewFrame& ff = photos.front_frame;
  if (head.points[i].name == "head_top") {
    d->px.y() = photos.front_m.top_row + 0.5;
    return true;
  }
  // The nearest point of that side's silhouette boundary (where the outline runs nearly
  // horizontally, at the top of the head, a horizontal search would miss it).
  const bool left_side = head.PointPosition(i).x() > 0;  // subject's left: image right
  const auto& edge = left_side ? photos.front_m.right_edge : photos.front_m.left_edge;
  const int r0 = static_cast<int>(d->px.y());
  double best = 1e300;
  Eigen::Vector2d q(-1, -1);
  for (int row = std::max(0, r0 - 60); row <= std::min(ff.height - 1, r0 + 60); ++row) {
    const int e = edge[row];
    if (e < 0) continue;
    const Eigen::Vector2d c(e + 0.5, row + 0.5);
    if ((c - d->px).squaredNorm() < best) best = (c - d->px).squaredNorm(), q = c;
  }
  if (q.x() < 0) return false;
  // A silhouette far from the prediction is something else (shoulders, a collar, hair
  // standing out): keep the prediction then.
  if ((q - d->px).norm() * ff.mm_per_pixel > 12.0) return false;
  d->px = q;
  return true;
}

// 3. The front points the landmarks do not give: the fitted wireframe's prediction, moved onto
// the jaw contour or the silhouette where the point lies on them.
void PlaceFrontOutline(const GenericHead& head, const NormalizedPhotos& photos,
                       const Similarity& front_fit, DetectedFeatures* r) {
  for (int i = 0; i < static_cast<int>(head.points.size()); ++i) {
    const FeaturePoint& p = head.points[i];
    ViewPoint& d = r->points[i].front;
    if (p.view == FeatureView::kSide || d.seen) continue;
    d.seen = true;
    d.px = PredictFrontPixel(head, photos, front_fit, i);
    d.confidence = 0.3;
    d.source = PointSource::kWireframe;
    if (p.group == "outline" && p.name != "head_top" && p.name.rfind("face_temple", 0) != 0 &&
        p.name.rfind("face_cheekbone", 0) != 0) {
      d.px = NearestOnJaw(photos.front_m.landmarks, d.px);
      d.confidence = 0.7;
      d.source = PointSource::kLandmarkContour;
      continue;
    }
    if (OnFrontSilhouette(p) && OntoFrontSilhouette(head, photos, i, &d)) {
      d.confidence = 0.7;
      d.source = PointSource::kSilhouette;
    }
  }
  // A closed mouth: the inner lip points lie on one line, and the upper one must not end up
  // below the lower one (the lips would cross).
  const int up = head.FindPoint("lip_inner_upper_mid"), lo = head.FindPoint("lip_inner_lower_mid");
  Eigen::Vector2d &lower = r->points[lo].front.px, &upper = r->points[up].front.px;
  if (lower.y() < upper.y()) lower.y() = upper.y() = 0.5 * (lower.y() + upper.y());
}

// 4. Side: profile and back of the head from the silhouette, at heights the front gives.
void PlaceProfile(const GenericHead& head, const NormalizedPhotos& photos,
                  const Similarity& front_fit, DetectedFeatures* r) {
  const ViewFrame& ff = photos.front_frame;
  const ViewFrame& sf = photos.side_frame;
  const auto& se = photos.side_m.front_edge;
  const auto& sb = photos.side_m.back_edge;
  auto model_y = [&](int i) {
    // The point's own front measurement when it has one, else the fitted generic height; the
    // side frame's heights are those of an orthographic front camera (ViewFrame::Orthographic).
    const ViewPoint& f = r->points[i].front;
    const bool measured = f.seen && f.source != PointSource::kWireframe;
    if (!measured) return PredictFront(head, front_fit, i).y();
    return ff.OrthographicModel(ff.ToModel(f.px), head.PointPosition(i).z()).y();
  };
  for (const Contour* c :
       {&head.side.contours[0], &head.side.contours[1]}) {  // profile, back of head
    const bool back = c->name == "back_of_head";
    for (const auto& name : c->nodes) {
      const int i = head.FindPoint(name);
      ViewPoint& d = r->points[i].side;
      if (d.seen) continue;
      double y = model_y(i);
      int row = static_cast<int>(sf.ToPixel({0, y}).y());
      if (name == "head_top") row = photos.side_m.top_row;
      row = std::clamp(row, 0, sf.height - 1);
      const int e = back ? sb[row] : se[row];
      if (e < 0) continue;
      const bool anchored = name == "nose_tip" || name == "chin_bottom" || name == "head_top";
      d = {true, {e + 0.5, row + 0.5}, 0.8, anchored, PointSource::kProfile};
    }
  }
}

// 5. Side points off the profile (ear, side hairline): the generic side wireframe mapped onto
// the detected profile by scale and translation, as the snakes' start.
void PlaceSideWireframe(const GenericHead& head, const NormalizedPhotos& photos,
                        DetectedFeatures* r) {
  const ViewFrame& sf = photos.side_frame;
  const double nose_z = head.PointPosition(head.FindPoint("nose_tip")).z();
  std::vector<Eigen::Vector3d> g, m;
  for (int i = 0; i < static_cast<int>(head.points.size()); ++i) {
    if (!r->points[i].side.seen) continue;
    const Eigen::Vector3d p = head.PointPosition(i);
    const Eigen::Vector2d q = sf.ToModel(r->points[i].side.px);
    g.emplace_back(p.z() - nose_z, p.y(), 0);
    m.emplace_back(q.x(), q.y(), 0);
  }
  if (g.size() < 4) return;
  Eigen::MatrixXd G(g.size(), 3), M(m.size(), 3);
  for (size_t k = 0; k < g.size(); ++k) G.row(k) = g[k].transpose(), M.row(k) = m[k].transpose();
  const Similarity side_fit = FitScaleTranslation(G, M);
  for (const char* name : {"ear", "side_hairline"}) {
    for (const Contour& c : head.side.contours) {
      if (c.name != name) continue;
      for (const auto& node : c.nodes) {
        const int i = head.FindPoint(node);
        const Eigen::Vector3d p = head.PointPosition(i);
        // Not seen: a start for the snakes, not written to features.json.
        ViewPoint& d = r->points[i].side;
        d.px = sf.ToPixel({side_fit.scale * (p.z() - nose_z) + side_fit.translation.x(),
                           side_fit.scale * p.y() + side_fit.translation.y()});
        d.source = PointSource::kWireframe;
      }
    }
  }
}

}  // namespace

namespace {
constexpr std::pair<PointSource, const char*> kPointSourceNames[] = {
    {PointSource::kNone, ""},
    {PointSource::kLandmark, "landmark"},
    {PointSource::kLandmarkContour, "landmark_contour"},
    {PointSource::kSilhouette, "silhouette"},
    {PointSource::kProfile, "profile"},
    {PointSource::kSnake, "snake"},
    {PointSource::kWireframe, "wireframe"},
    {PointSource::kOperator, "operator"},
    {PointSource::kSketch, "sketch"},
};
}  // namespace

std::array<EyeAperture, 2> MeasureEyes(const NormalizedPhotos& photos) {
  std::array<EyeAperture, 2> eyes;
  for (int k = 0; k < 2; ++k) {
    std::array<Eigen::Vector2d, 6> six;
    for (int j = 0; j < 6; ++j) six[j] = photos.front_m.landmarks[36 + 6 * k + j];
    eyes[k] = MeasureEyeAperture(photos.front, six);
  }
  return eyes;
}

const char* PointSourceName(PointSource source) {
  for (const auto& [s, name] : kPointSourceNames)
    if (s == source) return name;
  return "";
}

bool ParsePointSource(std::string_view name, PointSource* source) {
  for (const auto& [s, n] : kPointSourceNames) {
    if (s != PointSource::kNone && name == n) {
      *source = s;
      return true;
    }
  }
  return false;
}

bool OperatorSource(PointSource source) {
  return source == PointSource::kOperator || source == PointSource::kSketch;
}

std::vector<FeatureObservation> DetectedFeatures::Observations(
    const NormalizedPhotos& photos, const DetectionCalibration* cal) const {
  std::vector<FeatureObservation> obs(points.size());
  const bool use = cal && !cal->empty() && cal->front.size() == points.size();
  for (size_t i = 0; i < points.size(); ++i) {
    const DetectedPoint& d = points[i];
    // An operator's point (placed, or drawn with a stroke) is placed by the generic head's own
    // definition: no calibration.
    auto measured = [&](const ViewPoint& v, const ViewFrame& frame,
                        const std::vector<Eigen::Vector2d>* offsets, Eigen::Vector2d* out) {
      if (!v.seen || v.source == PointSource::kWireframe) return false;
      const bool correct = use && !OperatorSource(v.source);
      *out = frame.ToModel(v.px) - (correct ? (*offsets)[i] : Eigen::Vector2d::Zero());
      return true;
    };
    obs[i].in_front =
        measured(d.front, photos.front_frame, use ? &cal->front : nullptr, &obs[i].front);
    obs[i].in_side = measured(d.side, photos.side_frame, use ? &cal->side : nullptr, &obs[i].side);
  }
  return obs;
}

void UndoPerspective(const GenericHead& head, const NormalizedPhotos& photos,
                     std::vector<FeatureObservation>* observations) {
  const ViewFrame& ff = photos.front_frame;
  const ViewFrame& sf = photos.side_frame;
  for (size_t i = 0; i < observations->size(); ++i) {
    FeatureObservation& o = (*observations)[i];
    const Eigen::Vector3d g = head.PointPosition(static_cast<int>(i));
    if (o.in_front) o.front = ff.OrthographicModel(o.front, g.z());
    if (o.in_side) o.side = sf.OrthographicModel(o.side, sf.mirrored ? -g.x() : g.x());
  }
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

SnakeOptions ContourSnakeOptions() {
  SnakeOptions o;
  o.keep_shape = true;
  o.edge_quantile = 0.98;
  return o;
}

Status FeatureDetectionOptions::Check() const {
  if (!(snake_max_offset_mm > 0 && snake_max_offset_mm <= 50))
    return Status::InvalidArgument("snake_max_offset_mm must be in (0, 50]");
  if (!(snake_min_edge >= 0 && snake_min_edge <= 1))
    return Status::InvalidArgument("snake_min_edge must be in [0, 1]");
  if (snake.max_offset != 0) {
    return Status::InvalidArgument(
        "snake.max_offset is set on each photo from snake_max_offset_mm; leave it 0");
  }
  return snake.Check();
}

Status DetectPhotoFeatures(const GenericHead& head, const NormalizedPhotos& photos,
                           DetectedFeatures* out, const FeatureDetectionOptions& options) {
  Status st = options.Check();
  if (!st.ok()) return st;
  DetectedFeatures r;
  r.points.assign(head.points.size(), {});
  const Similarity front_fit = PlaceLandmarks(head, photos, &r);
  r.eyes = MeasureEyes(photos);
  CloseClosedEyes(head, &r);
  PlaceFrontOutline(head, photos, front_fit, &r);
  if (photos.has_side) {
    PlaceProfile(head, photos, front_fit, &r);
    PlaceSideWireframe(head, photos, &r);
  }
  if (options.snakes && !(st = RefineContoursWithSnakes(head, photos, options, &r)).ok()) return st;
  *out = std::move(r);
  return Status::Ok();
}

}  // namespace headclone
