#include "normalize/photo_normalize.h"

#include <ceres/ceres.h>

#include <dlib/image_processing.h>
#include <dlib/image_processing/frontal_face_detector.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace headclone {

Status NormalizeOptions::Check() const {
  if (!(background_threshold > 0 && background_threshold < 1)) {
    return Status::InvalidArgument("background_threshold must be in (0, 1)");
  }
  if (!(roll_correction_degrees >= 0 && roll_correction_degrees <= 45))
    return Status::InvalidArgument("roll_correction_degrees must be in 0..45");
  return Status::Ok();
}

Eigen::Vector2d ViewFrame::ToModel(const Eigen::Vector2d& px) const {
  return {h_sign * mm_per_pixel * (px.x() - origin.x()), y0 - mm_per_pixel * (px.y() - origin.y())};
}

Eigen::Vector2d ViewFrame::ToPixel(const Eigen::Vector2d& m) const {
  return {origin.x() + h_sign * m.x() / mm_per_pixel, origin.y() + (y0 - m.y()) / mm_per_pixel};
}

struct PhotoNormalizer::Impl {
  dlib::frontal_face_detector detector = dlib::get_frontal_face_detector();
  dlib::shape_predictor predictor;
};

PhotoNormalizer::~PhotoNormalizer() = default;

Status PhotoNormalizer::Clone(std::unique_ptr<PhotoNormalizer>* out) const {
  std::unique_ptr<PhotoNormalizer> n(new PhotoNormalizer);
  n->impl_ = std::make_unique<Impl>(*impl_);
  n->options_ = options_;
  *out = std::move(n);
  return Status::Ok();
}

Status PhotoNormalizer::Create(const NormalizeOptions& options,
                               std::unique_ptr<PhotoNormalizer>* out) {
  Status s = options.Check();
  if (!s.ok()) return s;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(options.landmark_model, ec)) {
    return Status::InputError(options.landmark_model +
                              ": landmark model not found (Debian package libdlib-data)");
  }
  std::unique_ptr<PhotoNormalizer> n(new PhotoNormalizer);
  n->impl_ = std::make_unique<Impl>();
  n->options_ = options;
  try {
    dlib::deserialize(options.landmark_model) >> n->impl_->predictor;
  } catch (const std::exception& e) {
    return Status::InputError(options.landmark_model +
                              ": cannot load the landmark model: " + e.what());
  }
  *out = std::move(n);
  return Status::Ok();
}

namespace {
dlib::array2d<dlib::rgb_pixel> ToDlib(const Image& img);
}  // namespace

std::vector<PhotoNormalizer::Face> PhotoNormalizer::FindFaces(const Image& image) const {
  const dlib::array2d<dlib::rgb_pixel> d = ToDlib(image);
  std::vector<dlib::rect_detection> dets;
  impl_->detector(d, dets, 0.0);
  std::vector<Face> out;
  for (const auto& r : dets) {
    Face f;
    f.box = {static_cast<int>(r.rect.left()), static_cast<int>(r.rect.top()),
             static_cast<int>(r.rect.width()), static_cast<int>(r.rect.height())};
    f.confidence = r.detection_confidence;
    out.push_back(f);
  }
  std::sort(out.begin(), out.end(),
            [](const Face& a, const Face& b) { return a.confidence > b.confidence; });
  return out;
}

namespace {

dlib::array2d<dlib::rgb_pixel> ToDlib(const Image& img) {
  dlib::array2d<dlib::rgb_pixel> d(img.height, img.width);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      auto c = [&](int k) {
        return static_cast<unsigned char>(
            std::lround(255 * img.at(x, y, std::min(k, img.channels - 1))));
      };
      d[y][x] = dlib::rgb_pixel(c(0), c(1), c(2));
    }
  return d;
}

// The backdrop colour: the median of the border pixels; the subject is what differs from it.
std::vector<char> ForegroundMask(const Image& img, double threshold) {
  std::vector<float> r, g, b;
  auto push = [&](int x, int y) {
    r.push_back(img.at(x, y, 0));
    g.push_back(img.at(x, y, 1));
    b.push_back(img.at(x, y, 2));
  };
  for (int x = 0; x < img.width; ++x) push(x, 0);
  for (int y = 0; y < img.height; ++y) push(0, y), push(img.width - 1, y);
  auto median = [](std::vector<float> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  const float br = median(r), bg = median(g), bb = median(b);
  std::vector<char> mask(static_cast<size_t>(img.width) * img.height, 0);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const double d =
          std::sqrt(std::pow(img.at(x, y, 0) - br, 2) + std::pow(img.at(x, y, 1) - bg, 2) +
                    std::pow(img.at(x, y, 2) - bb, 2));
      mask[static_cast<size_t>(y) * img.width + x] = d > threshold;
    }
  return mask;
}

// Per row, the first and last subject pixel of the largest run-connected region (-1: none).
void RowExtents(const std::vector<char>& mask, int w, int h, std::vector<int>* left,
                std::vector<int>* right, int* top) {
  left->assign(h, -1);
  right->assign(h, -1);
  *top = -1;
  for (int y = 0; y < h; ++y) {
    // Ignore specks: a row counts when it has a run of at least 3 pixels.
    int best_l = -1, best_r = -1;
    for (int x = 0; x < w;) {
      if (!mask[static_cast<size_t>(y) * w + x]) {
        ++x;
        continue;
      }
      int e = x;
      while (e < w && mask[static_cast<size_t>(y) * w + e]) ++e;
      if (e - x >= 3) {
        if (best_l < 0) best_l = x;
        best_r = e - 1;
      }
      x = e;
    }
    (*left)[y] = best_l;
    (*right)[y] = best_r;
    if (best_l >= 0 && *top < 0) *top = y;
  }
}

// Head roll in the front photo, from the landmark pairs that are level on an upright face (eye
// corners, brow ends, nose wings, mouth corners, jaw points): the angle theta that levels them,
// a robust (Huber, 2 px) least-squares fit with Ceres.
struct LevelPair {
  LevelPair(const Eigen::Vector2d& l, const Eigen::Vector2d& r) : d(l - r) {}
  template <typename T>
  bool operator()(const T* theta, T* residual) const {
    // y of the pair's difference after turning the photo by -theta.
    residual[0] = -sin(theta[0]) * T(d.x()) + cos(theta[0]) * T(d.y());
    return true;
  }
  Eigen::Vector2d d;
};

double EstimateRollDegrees(const std::array<Eigen::Vector2d, 68>& L) {
  const int pairs[][2] = {{45, 36}, {42, 39}, {26, 17}, {22, 21}, {24, 19}, {35, 31},
                          {54, 48}, {16, 0},  {14, 2},  {12, 4},  {47, 40}, {43, 38}};
  double theta =
      std::atan2((L[42] + L[45] - L[36] - L[39]).y(), (L[42] + L[45] - L[36] - L[39]).x());
  ceres::Problem problem;
  for (const auto& p : pairs) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<LevelPair, 1, 1>(new LevelPair(L[p[0]], L[p[1]])),
        new ceres::HuberLoss(2.0), &theta);
  }
  ceres::Solver::Options o;
  o.max_num_iterations = 20;
  o.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(o, &problem, &summary);
  return theta * 180 / M_PI;
}

// The photo turned by -degrees about `center` (bilinear; outside pixels repeat the border, which
// is backdrop in a head photo).
Image Rotate(const Image& img, const Eigen::Vector2d& center, double degrees) {
  const double a = degrees * M_PI / 180, c = std::cos(a), s = std::sin(a);
  Image out(img.width, img.height, img.channels);
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      // Output pixel p comes from R(theta) (p - center) + center in the input.
      const double dx = x + 0.5 - center.x(), dy = y + 0.5 - center.y();
      const double sx = center.x() + c * dx - s * dy, sy = center.y() + s * dx + c * dy;
      for (int ch = 0; ch < img.channels; ++ch) out.at(x, y, ch) = img.Sample(sx, sy, ch);
    }
  }
  return out;
}

}  // namespace

Status PhotoNormalizer::Normalize(const GenericHead& head, const Image& front_in,
                                  const Image& side_in, NormalizedPhotos* out,
                                  const Eigen::Vector4i* face_box) const {
  NormalizedPhotos r;
  r.front = ToRgb(front_in);
  // Front: exactly one face.
  const auto dimg = ToDlib(r.front);
  std::vector<dlib::rectangle> faces;
  if (face_box) {
    faces.emplace_back((*face_box)[0], (*face_box)[1], (*face_box)[0] + (*face_box)[2] - 1,
                       (*face_box)[1] + (*face_box)[3] - 1);
  } else {
    faces = impl_->detector(dimg, 0);
    if (faces.empty()) faces = impl_->detector(dimg, 1);  // small faces: upsample once
  }
  if (faces.empty()) return Status::InputError("no face found in the front photo");
  if (faces.size() > 1) {
    return Status::InputError("the front photo shows " + std::to_string(faces.size()) +
                              " faces; headclone needs one person");
  }
  auto landmarks = [&](const dlib::array2d<dlib::rgb_pixel>& im, const dlib::rectangle& box) {
    const auto shape = impl_->predictor(im, box);
    for (int i = 0; i < 68; ++i)
      r.front_m.landmarks[i] = {shape.part(i).x() + 0.5, shape.part(i).y() + 0.5};
    r.front_m.face_box = {static_cast<int>(box.left()), static_cast<int>(box.top()),
                          static_cast<int>(box.width()), static_cast<int>(box.height())};
  };
  landmarks(dimg, faces[0]);
  // Head roll (paper 2.3: real pairs are never quite upright): measured with Ceres from the
  // level landmark pairs; beyond the threshold the photo is turned upright about the face and
  // the landmarks found again, so that every later stage sees a level head.
  r.front_m.roll_degrees = EstimateRollDegrees(r.front_m.landmarks);
  if (std::abs(r.front_m.roll_degrees) > options_.roll_correction_degrees) {
    Eigen::Vector2d center = Eigen::Vector2d::Zero();
    for (const auto& p : r.front_m.landmarks) center += p / 68.0;
    r.front = Rotate(r.front, center, r.front_m.roll_degrees);
    r.front_m.roll_corrected = true;
    const auto upright = ToDlib(r.front);
    std::vector<dlib::rectangle> again = impl_->detector(upright, 0);
    if (again.empty()) again = impl_->detector(upright, 1);
    if (again.size() != 1)
      return Status::InputError("no single face found in the front photo once turned upright");
    landmarks(upright, again[0]);
  }
  const auto fmask = ForegroundMask(r.front, options_.background_threshold);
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

  if (!side_in.empty()) {
    Image side = ToRgb(side_in);
    const auto smask = ForegroundMask(side, options_.background_threshold);
    std::vector<int> left, right;
    int top = -1;
    RowExtents(smask, side.width, side.height, &left, &right, &top);
    if (top < 0) return Status::InputError("side photo: no subject against the backdrop");
    // Which way does the profile face? Below the chin the face side recedes to the neck much more
    // than the back of the head does to the nape.
    int last = side.height - 1;
    while (last > top && left[last] < 0) --last;
    const int hh = last - top;
    auto band = [&](const std::vector<int>& e, double a, double b, bool want_min) {
      int best = want_min ? 1 << 30 : -1;
      for (int y = top + static_cast<int>(a * hh); y <= top + static_cast<int>(b * hh); ++y)
        if (e[y] >= 0) best = want_min ? std::min(best, e[y]) : std::max(best, e[y]);
      return best;
    };
    const double left_recess = band(left, 0.85, 0.97, true) - band(left, 0.3, 0.6, true);
    const double right_recess = band(right, 0.3, 0.6, false) - band(right, 0.85, 0.97, false);
    r.side_m.was_facing_right = right_recess > left_recess;
    if (std::abs(right_recess - left_recess) < 0.02 * hh) {
      return Status::InputError("side photo: does not look like a profile (no face side found)");
    }
    if (r.side_m.was_facing_right) {  // mirror so that the nose points to image left
      Image m(side.width, side.height, 3);
      for (int y = 0; y < side.height; ++y)
        for (int x = 0; x < side.width; ++x)
          for (int c = 0; c < 3; ++c) m.at(x, y, c) = side.at(side.width - 1 - x, y, c);
      side = std::move(m);
      std::vector<int> nl(side.height), nr(side.height);
      for (int y = 0; y < side.height; ++y) {
        nl[y] = right[y] < 0 ? -1 : side.width - 1 - right[y];
        nr[y] = left[y] < 0 ? -1 : side.width - 1 - left[y];
      }
      left = nl;
      right = nr;
      r.warnings.push_back("side photo faced right: mirrored");
    }
    r.side_m.front_edge = left;
    r.side_m.back_edge = right;
    r.side_m.top_row = top;
    // Nose tip: the most protruding point of the front profile in the middle of the head.
    int nose_y = -1;
    for (int y = top + hh / 4; y < top + 3 * hh / 4; ++y)
      if (left[y] >= 0 && (nose_y < 0 || left[y] < left[nose_y])) nose_y = y;
    // Chin: going down from the nose, the front profile passes lips and chin, then recedes to the
    // neck; the chin's bottom is where it has receded half way from the chin to the neck.
    std::vector<int> neck_rows;
    for (int y = top + static_cast<int>(0.9 * hh); y <= last; ++y)
      if (left[y] >= 0) neck_rows.push_back(left[y]);
    if (neck_rows.empty() || nose_y < 0)
      return Status::InputError("side photo: no neck below the head");
    std::nth_element(neck_rows.begin(), neck_rows.begin() + neck_rows.size() / 2, neck_rows.end());
    const int neck = neck_rows[neck_rows.size() / 2];
    int pogonion = nose_y + 1;
    const int search_end = top + static_cast<int>(0.85 * hh);
    // The chin is the most protruding point between a mouth-height start and the neck.
    for (int y = nose_y + (last - nose_y) / 6; y < search_end; ++y)
      if (left[y] >= 0 && left[y] <= left[pogonion]) pogonion = y;
    int silhouette_chin = pogonion;
    const double half = 0.5 * (left[pogonion] + neck);
    while (silhouette_chin < last && left[silhouette_chin] >= 0 && left[silhouette_chin] < half)
      ++silhouette_chin;
    // The chin's height from the front photo's proportions: top of the head and nose tip are
    // sure in a profile, the chin's lower edge is not (shoulders and collars confuse it), and
    // (chin - nose) / (chin - top) is the same in both views.
    const double rho = (chin_row - L[30].y()) / (chin_row - r.front_m.top_row);
    int chin_y = static_cast<int>(std::lround((nose_y + 0.5 - rho * top) / (1.0 - rho)));
    chin_y = std::clamp(chin_y, nose_y + 1, last);
    if (std::abs(chin_y - silhouette_chin) > 0.08 * hh) {
      r.warnings.push_back(
          "side photo: the chin seen in the silhouette (row " + std::to_string(silhouette_chin) +
          ") disagrees with the front photo's proportions (row " + std::to_string(chin_y) + ")");
    }
    while (left[chin_y] < 0 && chin_y > nose_y) --chin_y;
    r.side_m.nose_tip = {left[nose_y] + 0.5, nose_y + 0.5};
    r.side_m.chin = {left[chin_y] + 0.5, chin_y + 0.5};
    const double h_side = chin_y - top;
    if (h_side < 20) return Status::InputError("side photo: cannot measure the head height");
    ViewFrame& sf = r.side_frame;
    sf.width = side.width;
    sf.height = side.height;
    sf.mirrored = r.side_m.was_facing_right;
    sf.mm_per_pixel = (g_top.y() - g_chin.y()) / h_side;  // heights agree between the views
    sf.h_sign = -1;  // the nose points to image left: image right is -z
    sf.origin = {r.side_m.nose_tip.x(), chin_y + 0.5};  // z = 0 at the nose tip
    sf.y0 = g_chin.y();
    r.side = std::move(side);
    r.has_side = true;
  } else {
    r.warnings.push_back("no side photo: depth comes from the typical-face relation");
  }
  *out = std::move(r);
  return Status::Ok();
}

}  // namespace headclone
