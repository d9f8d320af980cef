// The views' frames (paper 2.1): the front frame from the landmarks and the silhouette; the side
// photo turned to face left, its pitch against the front photo undone and its frame fitted so
// that heights agree with the front frame's.
#include <algorithm>
#include <cmath>

#include "normalize/normalize_steps.h"

namespace headclone::normalize {

Status MeasureFrontFrame(const GenericHead& head, double background_threshold,
                         NormalizedPhotos* out) {
  NormalizedPhotos& r = *out;
  std::vector<char> fmask;
  if (PlainBackdrop(r.front, background_threshold)) {
    fmask = ForegroundMask(r.front, background_threshold);
  } else {
    // A room, a wall with things on it: the person separated by GrabCut, seeded from the face.
    Image person = PersonMask(r.front, FrontSeed(r.front_m.landmarks));
    if (person.empty()) {
      return Status::InputError(
          "front photo: cannot tell the person from the background (the face fills the "
          "photo?); use a photo that shows the whole head with some background around it");
    }
    fmask = MaskPixels(person);
    r.front_coverage = std::move(person);
    r.front_m.person_segmented = true;
  }
  RowExtents(fmask, r.front.width, r.front.height, &r.front_m.left_edge, &r.front_m.right_edge,
             &r.front_m.top_row);
  const auto& L = r.front_m.landmarks;
  if (r.front_m.roll_corrected) {
    r.warnings.push_back("front photo: head rolled by " + std::to_string(r.front_m.roll_degrees) +
                         " degrees; turned upright");
  }
  // Front frame: the generic head's top-to-chin height over the photo's, origin at the face's
  // midline, y0 at the chin.
  const Eigen::Vector3d g_top = head.PointPosition(head.FindPoint("head_top"));
  const Eigen::Vector3d g_chin = head.PointPosition(head.FindPoint("chin_bottom"));
  const double chin_row = L[8].y();
  const double h_front = chin_row - r.front_m.top_row;
  if (r.front_m.top_row < 0 || h_front < 20)
    return Status::InputError("front photo: cannot find the top of the head");
  ViewFrame& ff = r.front_frame;
  ff.width = r.front.width;
  ff.height = r.front.height;
  ff.mm_per_pixel = (g_top.y() - g_chin.y()) / h_front;
  const double mid_x = 0.25 * (L[27].x() + L[30].x() + L[33].x() + L[8].x());
  ff.origin = {mid_x, chin_row};
  ff.y0 = g_chin.y();
  r.front_m.mark_rows = FrontRowsOfMarks(r.front_m);
  if (ff.focal_px > 0) {
    // A pinhole camera: the top of the head, far behind the chin, is seen lower than an
    // orthographic camera would see it. The frame's rows are those of the orthographic camera
    // with the scale at the generic head's z = 0 (each mark at its generic depth); the scale and
    // the rows depend on each other through the camera's distance: a few rounds.
    for (int round = 0; round < 4; ++round) {
      const double top = ff.Orthographic({mid_x, r.front_m.top_row}, g_top.z()).y(),
                   chin = ff.Orthographic({mid_x, chin_row}, g_chin.z()).y();
      if (!(chin - top >= 20))
        return Status::InputError("front photo: cannot find the top of the head");
      const double mm = (g_top.y() - g_chin.y()) / (chin - top);
      ff.origin = {mid_x, chin};
      if (std::abs(mm - ff.mm_per_pixel) < 1e-9 * mm) break;
      ff.mm_per_pixel = mm;
    }
    static const std::map<std::string, std::string> kMarkPoint = {
        {"top", "head_top"},
        {"nasion", "nasion"},
        {"nose_tip", "nose_tip"},
        {"subnasale", "subnasale"},
        {"upper_lip", "lip_upper_mid"},
        {"stomion", "lip_inner_upper_mid"},
        {"lower_lip", "lip_lower_mid"},
        {"chin", "chin_bottom"}};
    for (auto& [name, row] : r.front_m.mark_rows) {
      const double z = head.PointPosition(head.FindPoint(kMarkPoint.at(name))).z();
      row = ff.Orthographic({mid_x, row}, z).y();
    }
  }
  return Status::Ok();
}

namespace {

// How far the sharpest bump of an edge stands out over rows from..to: the largest distance,
// outward (`outward` -1: toward smaller columns), of an edge point beyond the chord between the
// edge points `w` rows above and below it. The nose stands out of the face side by a
// centimetre or two; the back of the head, round and smooth, by a few millimetres.
double SharpestBump(const std::vector<int>& e, int from, int to, int w, int outward) {
  double best = 0;
  for (int y = std::max(from, w); y <= to && y + w < static_cast<int>(e.size()); ++y) {
    if (e[y] < 0 || e[y - w] < 0 || e[y + w] < 0) continue;
    best = std::max(best, outward * (e[y] - 0.5 * (e[y - w] + e[y + w])));
  }
  return best;
}

// Which way does the profile face? The nose stands out of the face side as nothing stands out
// of the back of the head; when neither side's sharpest bump is clearly the larger (a bun, a
// ponytail), below the chin the face side recedes to the neck much more than the back of the
// head does to the nape. The profile cascade, both ways round, decides when the silhouette
// cannot (a beard or a scarf hides the chin's recess), and says so when it disagrees with the
// silhouette. Sets side_m->was_facing_right and side_m->face_box.
Status FaceDirection(const SideSilhouette& sil, const ProfileFace& as_is,
                     const ProfileFace& mirrored, bool profile_detector, SideMeasurements* side_m,
                     std::vector<std::string>* warnings) {
  const int hh = sil.last - sil.top;
  auto band = [&](const std::vector<int>& e, double a, double b, bool want_min) {
    int best = want_min ? 1 << 30 : -1;
    for (int y = sil.top + static_cast<int>(a * hh); y <= sil.top + static_cast<int>(b * hh); ++y)
      if (e[y] >= 0) best = want_min ? std::min(best, e[y]) : std::max(best, e[y]);
    return best;
  };
  const int from = sil.top + hh / 4, to = sil.top + 4 * hh / 5, w = std::max(2, hh / 12);
  const double left_bump = SharpestBump(sil.left, from, to, w, -1),
               right_bump = SharpestBump(sil.right, from, to, w, 1);
  const bool bump_sure = std::max(left_bump, right_bump) >= 0.03 * hh &&
                         std::max(left_bump, right_bump) >= 2 * std::min(left_bump, right_bump);
  const double left_recess = band(sil.left, 0.85, 0.97, true) - band(sil.left, 0.3, 0.6, true);
  const double right_recess = band(sil.right, 0.3, 0.6, false) - band(sil.right, 0.85, 0.97, false);
  const bool silhouette_sure = bump_sure || std::abs(right_recess - left_recess) >= 0.02 * hh;
  const bool cascade_sure = (as_is.weight > 0) != (mirrored.weight > 0);
  if (silhouette_sure) {
    side_m->was_facing_right = bump_sure ? right_bump > left_bump : right_recess > left_recess;
    if (cascade_sure && (mirrored.weight > 0) != side_m->was_facing_right) {
      warnings->push_back(
          "side photo: the profile detector and the silhouette disagree on which way the "
          "profile faces; the silhouette is followed");
    }
  } else if (cascade_sure) {
    side_m->was_facing_right = mirrored.weight > 0;
  } else {
    return Status::InputError("side photo: does not look like a profile (no face side found)");
  }
  const ProfileFace& face = side_m->was_facing_right ? mirrored : as_is;
  if (face.weight > 0) {
    side_m->face_box = face.box;  // in the photo as normalized (mirrored when it faced right)
  } else if (profile_detector) {
    warnings->push_back(
        "side photo: the profile detector finds no face; the silhouette alone is used");
  }
  return Status::Ok();
}

// The photo mirrored left to right.
Image Mirrored(const Image& side) {
  Image m(side.width, side.height, side.channels);
  for (int y = 0; y < side.height; ++y)
    for (int x = 0; x < side.width; ++x)
      for (int c = 0; c < side.channels; ++c) m.at(x, y, c) = side.at(side.width - 1 - x, y, c);
  return m;
}

// The heights of the profile's marks against the front landmarks they pair with. The top of the
// head pairs too: it is far behind the nose tip, so the pitch moves it most (the skull is round
// there, so its highest row moves with the skull, not with one point of it). The chin's lower
// edge is only checked: a soft or double chin and collars move it in a profile. False when the
// marks are not found or fewer than 4 pair.
bool CollectHeightPairs(const SideSilhouette& sil, const FrontMeasurements& front_m,
                        const Eigen::Vector4i& face_box, const NormalizeCalibration& calibration,
                        double mm_f, std::map<std::string, Eigen::Vector2d>* marks,
                        std::vector<HeightPair>* pairs) {
  pairs->clear();
  if (!FindProfileMarks(sil, front_m, face_box, marks)) return false;
  // Marks out of their order down the face (that of FrontRowsOfMarks), or two on one row (one
  // extremum taken for two marks), are not what their names say: both leave, the nose tip
  // excepted. A top on the photo's edge is not the head's top.
  std::vector<std::string> drop;
  const std::string* previous = nullptr;
  for (const auto& [name, front_row] : front_m.mark_rows) {
    const auto it = marks->find(name);
    if (it == marks->end()) continue;
    if (previous && it->second.y() - marks->at(*previous).y() < 1) {
      drop.push_back(*previous);
      drop.push_back(name);
    }
    previous = &name;
  }
  if (sil.top <= 0) drop.push_back("top");
  for (const std::string& name : drop)
    if (name != "nose_tip") marks->erase(name);
  for (const auto& [name, front_row] : front_m.mark_rows) {
    const auto it = marks->find(name);
    if (it == marks->end()) continue;
    const auto bias = calibration.side_height_bias_mm.find(name);
    // The bias is a height difference (front - side, mm): in front rows it is -bias / mm.
    const double b = bias == calibration.side_height_bias_mm.end() ? 0 : bias->second;
    if (name != "chin") pairs->push_back({name, front_row + b / mm_f, it->second, b});
  }
  return pairs->size() >= 4;
}

// The side photo's part of NormalizedPhotos, built apart by NormalizeSide and written into the
// result only once the profile is read (the photo and its mask are TurnedProfile's).
struct SideResult {
  SideMeasurements m;
  ViewFrame frame;
  std::vector<std::string> warnings;
};

// The side photo facing left, as turned about the nose tip so far, and what is read on it.
struct TurnedProfile {
  Image photo;
  Image person;  // the person's mask, turned and mirrored with the photo; empty: a plain backdrop
  SideSilhouette sil;
  std::map<std::string, Eigen::Vector2d> marks;
  std::vector<HeightPair> pairs;
  Eigen::Vector2d principal = Eigen::Vector2d::Zero();  // the camera's, in the photo as turned
};

// The side silhouette of `photo`: against a plain backdrop its colour decides, otherwise the
// person's mask. False when it shows no subject.
bool ReadSilhouette(const Image& photo, const Image& person, double background_threshold,
                    SideSilhouette* sil) {
  return person.empty()
             ? MeasureSideSilhouette(photo, background_threshold, sil)
             : SideSilhouetteFromMask(MaskPixels(person), person.width, person.height, sil);
}

// The side frame from the fit (front rows v_f = a + k v_s: the side frame shares the front
// frame's heights), the per-mark height residuals, and the chin's check (against `hh`, the head
// height in rows of the side photo as given).
void FitSideFrame(const HeightFit& fit, const TurnedProfile& p, int hh, const ViewFrame& ff,
                  SideResult* side) {
  const SideSilhouette& sil = p.sil;
  const std::map<std::string, Eigen::Vector2d>& marks = p.marks;
  SideMeasurements& m = side->m;
  const double mm_f = ff.mm_per_pixel;
  m.front_edge = sil.left;
  m.back_edge = sil.right;
  m.top_row = sil.top;
  m.marks = marks;
  const double chin_side = (ff.origin.y() - fit.a) / fit.k;
  for (const HeightPair& pair : p.pairs) {
    const double v = fit.a + fit.k * pair.side.y();
    m.height_residual_mm[pair.name] = mm_f * (v - pair.front_row) + pair.bias_mm;
  }
  const auto chin_mark = marks.find("chin");
  if (chin_mark != marks.end() && std::abs(chin_mark->second.y() - chin_side) > 0.08 * hh) {
    side->warnings.push_back("side photo: the chin seen in the silhouette (row " +
                             std::to_string(static_cast<int>(chin_mark->second.y())) +
                             ") disagrees with the front photo's heights (row " +
                             std::to_string(static_cast<int>(chin_side)) + ")");
  }
  int chin_row_side = std::clamp(static_cast<int>(chin_side), 0, p.photo.height - 1);
  while (chin_row_side > 0 && sil.left[chin_row_side] < 0) --chin_row_side;
  m.nose_tip = marks.at("nose_tip");
  m.chin = {sil.left[chin_row_side] + 0.5, chin_side};
  ViewFrame& sf = side->frame;
  sf.width = p.photo.width;
  sf.height = p.photo.height;
  sf.mirrored = m.was_facing_right;
  sf.mm_per_pixel = mm_f * fit.k;           // heights agree between the views
  sf.h_sign = -1;                           // the nose points to image left: image right is -z
  sf.origin = {m.nose_tip.x(), chin_side};  // z = 0 at the nose tip
  sf.y0 = ff.y0;
}

// The person in a side photo that is not against a plain backdrop: GrabCut seeded from the
// profile cascade's face, when one of the front face's size was found. Sets
// side_m->person_segmented.
Status SegmentSide(const Image& side, const ProfileFace& as_is, const ProfileFace& mirrored,
                   const FrontMeasurements& front_m, SideMeasurements* side_m, Image* person) {
  PersonSeed seed;
  // A profile face the size of the front face (in the photos' own pixels: one camera at about
  // one distance) seeds the segmentation; a smaller or larger one is something else.
  const auto& L = front_m.landmarks;
  const double expected = (L[16] - L[0]).norm() / front_m.photo_scale * side_m->photo_scale;
  auto plausible = [&](const ProfileFace& f) {
    return f.weight > 0 && f.box[3] >= 0.6 * expected && f.box[3] <= 2.0 * expected;
  };
  const bool as_is_ok = plausible(as_is), mirrored_ok = plausible(mirrored);
  if (as_is_ok && (!mirrored_ok || as_is.weight >= mirrored.weight)) {
    seed.kind = PersonSeed::Kind::kProfileNoseLeft;
    seed.box = as_is.box.cast<double>();
  } else if (mirrored_ok) {
    seed.kind = PersonSeed::Kind::kProfileNoseRight;
    seed.box = mirrored.box.cast<double>();
    seed.box[0] = side.width - mirrored.box[0] - mirrored.box[2];  // into the photo as given
  } else {
    return Status::InputError(
        "side photo: the background is not a plain backdrop and no profile face of the front "
        "face's size is found in it; use a side photo against a plain wall, or one cropped "
        "to the head and shoulders");
  }
  seed.chin_row = seed.box[1] + seed.box[3];
  *person = PersonMask(side, seed);
  if (person->empty()) {
    return Status::InputError(
        "side photo: cannot tell the person from the background (the head fills the "
        "photo?); use a photo that shows the whole head with some background around it");
  }
  side_m->person_segmented = true;
  return Status::Ok();
}

// The profile's marks and their height pairs on `p` (facing left), with the head's pitch against
// the front photo undone. The marks' heights against the front landmarks give a scale, an offset
// and the pitch between the views (Ceres, Huber loss). A head pitched by more than a few degrees
// puts the marks away from the heights the top of the head and the nose tip predict: when they do
// not pair, the photo is tried turned about the nose tip by 6, 12 and 18 degrees either way. A
// pitch turned so, or fitted beyond options.pitch_correction_degrees, is then turned away. Sets
// p (the photo, its mask, silhouette, marks and pairs as turned, and the principal point),
// side->m.pitch_degrees and pitch_corrected, and warnings on side.
Status UndoPitch(const NormalizeOptions& options, const NormalizeCalibration& calibration,
                 const FrontMeasurements& front_m, double mm_f, TurnedProfile* p,
                 SideResult* side) {
  auto collect = [&]() {
    return CollectHeightPairs(p->sil, front_m, side->m.face_box, calibration, mm_f, &p->marks,
                              &p->pairs);
  };
  Image given, given_person;  // the photo as given, kept at the first turn
  Eigen::Vector2d c(0, 0);    // the turns' centre: the nose tip as first found
  double turned = 0;
  auto turn = [&](double degrees) {
    if (given.empty()) given = p->photo, given_person = p->person;
    p->photo = Rotate(given, c, -degrees);
    if (!p->person.empty()) p->person = Rotate(given_person, c, -degrees);
    return ReadSilhouette(p->photo, p->person, options.background_threshold, &p->sil) && collect();
  };
  bool found = collect();
  if (p->marks.count("nose_tip")) c = p->marks.at("nose_tip");
  for (double degrees : {6.0, -6.0, 12.0, -12.0, 18.0, -18.0}) {
    if (found || !p->marks.count("nose_tip")) break;
    if ((found = turn(degrees))) turned = degrees;
  }
  if (!found) {
    return Status::InputError(
        "side photo: cannot find the nose, lips and chin on the profile silhouette; use a "
        "profile taken square from the side, the face's outline clear against the background");
  }
  if (turned != 0) c = p->marks.at("nose_tip");
  // Until calibrated (the generic head's own photos, which are the reference) no pitch is fitted.
  const bool calibrated = !calibration.side_height_bias_mm.empty();
  const HeightFit fit = FitSideHeights(p->pairs, p->marks.at("nose_tip"), calibrated);
  double& pitch = side->m.pitch_degrees;
  pitch = turned + fit.pitch_degrees;
  // The camera's principal point follows the photo: its centre, mirrored, turned.
  p->principal = Turned({0.5 * p->photo.width, 0.5 * p->photo.height}, c, -turned);
  if (turned == 0 && !(std::abs(fit.pitch_degrees) > options.pitch_correction_degrees))
    return Status::Ok();
  // The fit on a pitched profile falls a little short (its marks move along the profile as it
  // turns): turn the given photo by the total, refit, up to three times. A turn that loses the
  // profile is taken back, and the last one that kept it stays.
  if (turned == 0) c = p->marks.at("nose_tip");
  double kept = turned;
  for (int round = 0;; ++round) {
    if (!turn(pitch)) {
      side->warnings.push_back("side photo: the profile is lost with the head pitch (" +
                               std::to_string(pitch) + " degrees) undone; " + std::to_string(kept) +
                               " degrees are undone instead");
      pitch = kept;
      if (!turn(kept))  // it was found there
        return Status::ProcessingError("side photo: the profile moved between equal turns");
      break;
    }
    kept = pitch;
    p->principal = Turned({0.5 * p->photo.width, 0.5 * p->photo.height}, c, -pitch);
    const double more = FitSideHeights(p->pairs, p->marks.at("nose_tip"), true).pitch_degrees;
    if (std::abs(more) < 0.3 || round == 2) break;  // the pitch reported is the turn applied
    pitch += more;
  }
  side->m.pitch_corrected = pitch != 0;
  if (side->m.pitch_corrected) {
    side->warnings.push_back("side photo: head pitched by " + std::to_string(pitch) +
                             " degrees against the front photo; turned to agree");
  }
  return Status::Ok();
}

}  // namespace

Status NormalizeSide(const NormalizeOptions& options, const NormalizeCalibration& calibration,
                     double focal_35mm, Image side, const ProfileFace& as_is,
                     const ProfileFace& mirrored, NormalizedPhotos* out) {
  NormalizedPhotos& r = *out;
  SideResult result;
  result.m = r.side_m;  // as given: its photo_scale
  TurnedProfile p;
  p.photo = std::move(side);
  // Against a plain backdrop its colour decides; otherwise the person is separated by GrabCut,
  // seeded from the profile cascade's face, and the mask turns and mirrors with the photo.
  if (!PlainBackdrop(p.photo, options.background_threshold)) {
    Status s = SegmentSide(p.photo, as_is, mirrored, r.front_m, &result.m, &p.person);
    if (!s.ok()) return s;
  }
  if (!ReadSilhouette(p.photo, p.person, options.background_threshold, &p.sil))
    return Status::InputError("side photo: no subject against the backdrop");
  const int hh = p.sil.last - p.sil.top;
  Status s =
      FaceDirection(p.sil, as_is, mirrored, options.profile_detector, &result.m, &result.warnings);
  if (!s.ok()) return s;
  if (result.m.was_facing_right) {  // mirror so that the nose points to image left
    p.photo = Mirrored(p.photo);
    if (!p.person.empty()) p.person = Mirrored(p.person);
    MirrorSilhouette(p.photo.width, &p.sil);
    result.warnings.push_back("side photo faced right: mirrored");
  }
  s = UndoPitch(options, calibration, r.front_m, r.front_frame.mm_per_pixel, &p, &result);
  if (!s.ok()) return s;
  // Scale and offset alone, on the photo as it now is.
  const HeightFit fit = FitSideHeights(p.pairs, p.marks.at("nose_tip"), false);
  FitSideFrame(fit, p, hh, r.front_frame, &result);
  result.frame.focal_px = FocalPixels(focal_35mm, p.photo.width, p.photo.height);
  result.frame.principal = p.principal;
  // The profile is read: the side's part of the result.
  r.side = std::move(p.photo);
  r.side_coverage = std::move(p.person);  // empty against a plain backdrop
  r.side_m = std::move(result.m);
  r.side_frame = result.frame;
  r.warnings.insert(r.warnings.end(), result.warnings.begin(), result.warnings.end());
  r.has_side = true;
  return Status::Ok();
}

}  // namespace headclone::normalize
