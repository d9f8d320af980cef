#include "normalize/photo_normalize.h"

#include <ceres/ceres.h>

#include <dlib/image_processing.h>
#include <dlib/image_processing/frontal_face_detector.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <future>
#include <memory>

namespace headclone {

std::string DefaultFaceDetectorFile() { return HEADCLONE_FACE_DETECTOR_FILE; }

Status NormalizeOptions::Check() const {
  if (!(background_threshold > 0 && background_threshold < 1)) {
    return Status::InvalidArgument("background_threshold must be in (0, 1)");
  }
  if (!(roll_correction_degrees >= 0 && roll_correction_degrees <= 45))
    return Status::InvalidArgument("roll_correction_degrees must be in 0..45");
  if (!(pitch_correction_degrees >= 0 && pitch_correction_degrees <= 45))
    return Status::InvalidArgument("pitch_correction_degrees must be in 0..45");
  return Status::Ok();
}

Eigen::Vector2d ViewFrame::ToModel(const Eigen::Vector2d& px) const {
  return {h_sign * mm_per_pixel * (px.x() - origin.x()), y0 - mm_per_pixel * (px.y() - origin.y())};
}

Eigen::Vector2d ViewFrame::ToPixel(const Eigen::Vector2d& m) const {
  return {origin.x() + h_sign * m.x() / mm_per_pixel, origin.y() + (y0 - m.y()) / mm_per_pixel};
}

struct PhotoNormalizer::Impl {
  dlib::frontal_face_detector detector;  // each normalizer its own: detection uses its buffers
  std::shared_ptr<const dlib::shape_predictor> predictor;  // read only: shared by the clones
  cv::CascadeClassifier profile;                           // trained on profiles facing image left
};

PhotoNormalizer::~PhotoNormalizer() = default;

Status PhotoNormalizer::Clone(std::unique_ptr<PhotoNormalizer>* out) const {
  std::unique_ptr<PhotoNormalizer> n(new PhotoNormalizer);
  n->impl_ = std::make_unique<Impl>();
  n->impl_->detector = impl_->detector;
  n->impl_->predictor = impl_->predictor;
  // cv::CascadeClassifier copies share their state; each normalizer loads its own.
  if (options_.profile_detector && !n->impl_->profile.load(options_.profile_cascade))
    return Status::InputError(options_.profile_cascade + ": cannot load the profile cascade");
  n->options_ = options_;
  n->calibration_ = calibration_;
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
  const std::string& detector_file = options.face_detector;
  if (!detector_file.empty() && !std::filesystem::is_regular_file(detector_file, ec)) {
    return Status::InputError(detector_file +
                              ": face detector not found (the build writes it; an empty "
                              "face_detector decodes the copy inside dlib)");
  }
  std::unique_ptr<PhotoNormalizer> n(new PhotoNormalizer);
  n->impl_ = std::make_unique<Impl>();
  n->options_ = options;
  // The face detector is read (or decoded from dlib's compressed copy) on a thread of its own
  // while the landmark model loads.
  std::future<Status> detector = std::async(std::launch::async, [&]() -> Status {
    if (detector_file.empty()) {
      n->impl_->detector = dlib::get_frontal_face_detector();
      return Status::Ok();
    }
    try {
      dlib::deserialize(detector_file) >> n->impl_->detector;
    } catch (const std::exception& e) {
      return Status::InputError(detector_file + ": cannot load the face detector: " + e.what());
    }
    if (n->impl_->detector.num_detectors() == 0)
      return Status::InputError(detector_file + ": the face detector has no filters");
    return Status::Ok();
  });
  try {
    auto predictor = std::make_shared<dlib::shape_predictor>();
    dlib::deserialize(options.landmark_model) >> *predictor;
    n->impl_->predictor = std::move(predictor);
  } catch (const std::exception& e) {
    detector.wait();
    return Status::InputError(options.landmark_model +
                              ": cannot load the landmark model: " + e.what());
  }
  if (Status d = detector.get(); !d.ok()) return d;
  if (options.profile_detector && (!std::filesystem::is_regular_file(options.profile_cascade, ec) ||
                                   !n->impl_->profile.load(options.profile_cascade))) {
    return Status::InputError(options.profile_cascade +
                              ": profile cascade not found or unreadable (Debian package "
                              "opencv-data)");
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
      auto c = [&](int k) { return ToByte(img.at(x, y, std::min(k, img.channels - 1))); };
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

// The profile cascade on the side photo (as given, or mirrored): the best detection's box in the
// pixels of the photo as searched (the mirrored photo's when mirrored) and its weight (0: none).
// The photo is searched at 384 pixels wide.
struct ProfileFace {
  Eigen::Vector4i box = Eigen::Vector4i::Zero();
  double weight = 0;
};
ProfileFace DetectProfile(cv::CascadeClassifier& cascade, const Image& img, bool mirrored) {
  const double s = std::min(1.0, 384.0 / img.width);
  const int w = std::max(1, static_cast<int>(img.width * s)),
            h = std::max(1, static_cast<int>(img.height * s));
  cv::Mat grey(h, w, CV_8U);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double sx = (x + 0.5) / s, sy = (y + 0.5) / s;
      const double u = mirrored ? img.width - sx : sx;
      float v = 0;
      for (int c = 0; c < 3; ++c)
        v += (c == 0   ? 0.299f
              : c == 1 ? 0.587f
                       : 0.114f) *
             img.Sample(u, sy, std::min(c, img.channels - 1));
      grey.at<uint8_t>(y, x) = static_cast<uint8_t>(std::clamp(v * 255.f, 0.f, 255.f));
    }
  cv::equalizeHist(grey, grey);
  std::vector<cv::Rect> boxes;
  std::vector<int> levels;
  std::vector<double> weights;
  cascade.detectMultiScale(grey, boxes, levels, weights, 1.05, 3, 0, cv::Size(40, 40), cv::Size(),
                           true);
  ProfileFace best;
  for (size_t k = 0; k < boxes.size(); ++k) {
    if (weights[k] <= best.weight) continue;
    best.weight = weights[k];
    const cv::Rect& b = boxes[k];
    best.box = (Eigen::Vector4d(b.x, b.y, b.width, b.height) / s).cast<int>();
  }
  return best;
}

struct SideSilhouette {
  std::vector<int> left, right;  ///< per row: first and last subject pixel, -1: none
  int top = -1, last = -1;       ///< first and last subject rows
};

bool MeasureSideSilhouette(const Image& side, double threshold, SideSilhouette* s) {
  const auto mask = ForegroundMask(side, threshold);
  RowExtents(mask, side.width, side.height, &s->left, &s->right, &s->top);
  if (s->top < 0) return false;
  s->last = side.height - 1;
  while (s->last > s->top && s->left[s->last] < 0) --s->last;
  return s->last - s->top >= 20;
}

// The silhouette of the photo mirrored left to right (rows keep; first and last swap).
void MirrorSilhouette(int width, SideSilhouette* s) {
  for (size_t y = 0; y < s->left.size(); ++y) {
    const int l = s->left[y], r = s->right[y];
    s->left[y] = r < 0 ? -1 : width - 1 - r;
    s->right[y] = l < 0 ? -1 : width - 1 - l;
  }
}

// The front landmark rows that pair with profile marks (iBUG numbering).
std::vector<std::pair<std::string, double>> FrontRowsOfMarks(const FrontMeasurements& f) {
  const auto& L = f.landmarks;
  return {{"top", f.top_row + 0.5}, {"nasion", L[27].y()},
          {"nose_tip", L[30].y()},  {"subnasale", L[33].y()},
          {"upper_lip", L[51].y()}, {"stomion", 0.5 * (L[62].y() + L[66].y())},
          {"lower_lip", L[57].y()}, {"chin", L[8].y()}};
}

// Profile marks from the front edge of the side silhouette (nose toward image left: a smaller
// edge column is further forward). The nose tip is the most protruding row of the middle of the
// head; the alternating extrema of the smoothed edge (prominence over about 1 mm) around it are
// the concave nasion, subnasale and stomion and the convex lips; each is named by the front
// landmark it lies nearest to once the heights are roughly matched by the top of the head and the
// nose tip. The chin's lower edge is where the profile below the chin has receded half way to
// the neck.
bool FindProfileMarks(const SideSilhouette& s, const FrontMeasurements& front,
                      const Eigen::Vector4i& face_box,
                      std::map<std::string, Eigen::Vector2d>* marks) {
  marks->clear();
  const std::vector<int>& e = s.left;
  const int top = s.top, last = s.last, hh = last - top;
  int nose = -1, from = top + hh / 4, to = top + 3 * hh / 4;
  if (face_box[3] > 0) {  // the profile cascade's face: the nose tip is within its rows
    from = std::max(from, face_box[1]);
    to = std::min(to, face_box[1] + face_box[3]);
    if (to - from < hh / 10) from = top + hh / 4, to = top + 3 * hh / 4;
  }
  for (int y = from; y < to; ++y)
    if (e[y] >= 0 && (nose < 0 || e[y] < e[nose])) nose = y;
  if (nose < 0) return false;
  auto put = [&](const char* name, double row) {
    const int y = std::clamp(static_cast<int>(row), 0, static_cast<int>(e.size()) - 1);
    if (e[y] >= 0) (*marks)[name] = {e[y] + 0.5, row};
  };
  (*marks)["top"] = {0.5 * (s.left[top] + s.right[top]) + 0.5, top + 0.5};
  put("nose_tip", nose + 0.5);
  // Rough heights: front rows from the top of the head and the nose tip.
  const auto rows = FrontRowsOfMarks(front);
  const double ft = rows[0].second, fn = rows[2].second;
  if (fn - ft < 10) return false;
  const double k0 = (fn - ft) / (nose - top);
  auto side_row = [&](double front_row) { return top + 0.5 + (front_row - ft) / k0; };
  // Smoothed edge (rows without subject repeat the previous value).
  const int w = std::max(1, hh / 150);
  std::vector<double> sm(e.size(), 0);
  for (int y = top; y <= last; ++y) {
    double sum = 0;
    int n = 0;
    for (int d = -w; d <= w; ++d) {
      const int q = std::clamp(y + d, top, last);
      if (e[q] >= 0) sum += e[q], ++n;
    }
    sm[y] = n ? sum / n : (y > top ? sm[y - 1] : 0);
  }
  // Zigzag extrema with prominence delta, from the nose tip down to the neck and up to the brow.
  const double delta = std::max(1.5, 0.004 * hh);
  struct Extremum {
    int row;
    bool concave;
  };
  auto zigzag = [&](int from, int to, int step) {
    std::vector<Extremum> out;
    bool want_max = true;  // after the nose tip (a minimum) comes a concave maximum
    int cand = from;
    for (int y = from + step; y != to; y += step) {
      if (want_max) {
        if (sm[y] > sm[cand])
          cand = y;
        else if (sm[y] < sm[cand] - delta)
          out.push_back({cand, true}), want_max = false, cand = y;
      } else {
        if (sm[y] < sm[cand])
          cand = y;
        else if (sm[y] > sm[cand] + delta)
          out.push_back({cand, false}), want_max = true, cand = y;
      }
    }
    return out;
  };
  const int down_end = std::min(last, static_cast<int>(side_row(rows[7].second) + 0.05 * hh));
  const int up_end = std::max(top, static_cast<int>(side_row(rows[1].second) - 0.08 * hh));
  std::vector<Extremum> ext = zigzag(nose, down_end, 1);
  for (const Extremum& x : zigzag(nose, up_end, -1)) ext.push_back(x);
  // Name each mark by the nearest extremum of its kind within 3% of the head height.
  const std::pair<const char*, bool> kinds[] = {{"nasion", true},
                                                {"subnasale", true},
                                                {"upper_lip", false},
                                                {"stomion", true},
                                                {"lower_lip", false}};
  for (const auto& [name, concave] : kinds) {
    double want = 0;
    for (const auto& [n, row] : rows)
      if (n == name) want = side_row(row);
    int best = -1;
    for (const Extremum& x : ext) {
      if (x.concave != concave || std::abs(x.row + 0.5 - want) > 0.03 * hh) continue;
      if (best < 0 || std::abs(x.row - want) < std::abs(best - want)) best = x.row;
    }
    if (best >= 0) put(name, best + 0.5);
  }
  // The chin's lower edge: below the most protruding chin row the profile recedes toward the
  // neck; the edge is where it has gone half way.
  std::vector<int> neck_rows;
  for (int y = top + static_cast<int>(0.9 * hh); y <= last; ++y)
    if (e[y] >= 0) neck_rows.push_back(e[y]);
  if (!neck_rows.empty()) {
    std::nth_element(neck_rows.begin(), neck_rows.begin() + neck_rows.size() / 2, neck_rows.end());
    const int neck = neck_rows[neck_rows.size() / 2];
    const int from = static_cast<int>(side_row(rows[6].second));  // the lower lip's height
    const int to = std::min(last, static_cast<int>(side_row(rows[7].second) + 0.04 * hh));
    int pogonion = -1;
    for (int y = std::max(from, nose + 1); y < to; ++y)
      if (e[y] >= 0 && (pogonion < 0 || e[y] <= e[pogonion])) pogonion = y;
    if (pogonion >= 0) {
      const double half = 0.5 * (e[pogonion] + neck);
      int chin = pogonion;
      while (chin < last && e[chin] >= 0 && e[chin] < half) ++chin;
      if (chin < last) put("chin", chin + 0.5);
    }
  }
  return true;
}

// A front landmark row and the profile mark that pairs with it.
struct HeightPair {
  std::string name;
  double front_row;      ///< pixels of the front photo (bias taken off)
  Eigen::Vector2d side;  ///< pixels of the side photo
  double bias_mm;        ///< the calibration's front - side height difference for this pair
};

struct HeightFit {
  double a = 0, k = 1;  ///< front row = a + k * side row (of the side photo turned by the pitch)
  double pitch_degrees = 0;
};

// Residual of one pair in front pixels: a + k * v'(phi) - front_row, with v' the side row turned
// by phi about the nose tip c: v' = c_v + sin(phi) (u - c_u) + cos(phi) (v - c_v).
struct HeightResidual {
  HeightResidual(const HeightPair& p, const Eigen::Vector2d& c) : p(p), c(c) {}
  template <typename T>
  bool operator()(const T* a, const T* k, const T* phi, T* r) const {
    const T v =
        T(c.y()) + sin(phi[0]) * T(p.side.x() - c.x()) + cos(phi[0]) * T(p.side.y() - c.y());
    r[0] = a[0] + k[0] * v - T(p.front_row);
    return true;
  }
  HeightPair p;
  Eigen::Vector2d c;
};

HeightFit FitSideHeights(const std::vector<HeightPair>& pairs, const Eigen::Vector2d& nose,
                         bool fit_pitch) {
  // Start from the top of the head and the nose tip.
  const HeightPair *top = nullptr, *tip = nullptr;
  for (const HeightPair& p : pairs) {
    if (p.name == "top") top = &p;
    if (p.name == "nose_tip") tip = &p;
  }
  double k = 1, a = 0, phi = 0;
  if (top && tip && std::abs(tip->side.y() - top->side.y()) > 1) {
    k = (tip->front_row - top->front_row) / (tip->side.y() - top->side.y());
    a = top->front_row - k * top->side.y();
  }
  ceres::Problem problem;
  for (const HeightPair& p : pairs) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<HeightResidual, 1, 1, 1, 1>(new HeightResidual(p, nose)),
        new ceres::HuberLoss(2.0), &a, &k, &phi);
  }
  if (fit_pitch) {
    problem.SetParameterLowerBound(&phi, 0, -0.35);  // 20 degrees: beyond that it is no profile
    problem.SetParameterUpperBound(&phi, 0, 0.35);
  } else {
    problem.SetParameterBlockConstant(&phi);
  }
  problem.SetParameterLowerBound(&k, 0, 0.2);
  problem.SetParameterUpperBound(&k, 0, 5.0);
  ceres::Solver::Options o;
  o.max_num_iterations = 30;
  o.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(o, &problem, &summary);
  return {a, k, phi * 180 / M_PI};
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
    const auto shape = (*impl_->predictor)(im, box);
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
    SideSilhouette sil;
    if (!MeasureSideSilhouette(side, options_.background_threshold, &sil))
      return Status::InputError("side photo: no subject against the backdrop");
    // Which way does the profile face? Below the chin the face side recedes to the neck much more
    // than the back of the head does to the nape.
    const int hh = sil.last - sil.top;
    auto band = [&](const std::vector<int>& e, double a, double b, bool want_min) {
      int best = want_min ? 1 << 30 : -1;
      for (int y = sil.top + static_cast<int>(a * hh); y <= sil.top + static_cast<int>(b * hh); ++y)
        if (e[y] >= 0) best = want_min ? std::min(best, e[y]) : std::max(best, e[y]);
      return best;
    };
    const double left_recess = band(sil.left, 0.85, 0.97, true) - band(sil.left, 0.3, 0.6, true);
    const double right_recess =
        band(sil.right, 0.3, 0.6, false) - band(sil.right, 0.85, 0.97, false);
    // The profile cascade, both ways round: it decides when the silhouette cannot (a beard or a
    // scarf hides the chin's recess), and says so when it disagrees with the silhouette.
    ProfileFace as_is, mirrored;
    if (options_.profile_detector) {
      as_is = DetectProfile(impl_->profile, side, false);
      mirrored = DetectProfile(impl_->profile, side, true);
    }
    const bool silhouette_sure = std::abs(right_recess - left_recess) >= 0.02 * hh;
    const bool cascade_sure = (as_is.weight > 0) != (mirrored.weight > 0);
    if (silhouette_sure) {
      r.side_m.was_facing_right = right_recess > left_recess;
      if (cascade_sure && (mirrored.weight > 0) != r.side_m.was_facing_right) {
        r.warnings.push_back(
            "side photo: the profile detector and the silhouette disagree on which way the "
            "profile faces; the silhouette is followed");
      }
    } else if (cascade_sure) {
      r.side_m.was_facing_right = mirrored.weight > 0;
    } else {
      return Status::InputError("side photo: does not look like a profile (no face side found)");
    }
    const ProfileFace& face = r.side_m.was_facing_right ? mirrored : as_is;
    if (face.weight > 0) {
      r.side_m.face_box = face.box;  // in the photo as normalized (mirrored when it faced right)
    } else if (options_.profile_detector) {
      r.warnings.push_back(
          "side photo: the profile detector finds no face; the silhouette alone is used");
    }
    if (r.side_m.was_facing_right) {  // mirror so that the nose points to image left
      Image m(side.width, side.height, 3);
      for (int y = 0; y < side.height; ++y)
        for (int x = 0; x < side.width; ++x)
          for (int c = 0; c < 3; ++c) m.at(x, y, c) = side.at(side.width - 1 - x, y, c);
      side = std::move(m);
      MirrorSilhouette(side.width, &sil);
      r.warnings.push_back("side photo faced right: mirrored");
    }
    // The heights of the profile's marks against the front landmarks they pair with: a scale, an
    // offset and the head's pitch between the views (Ceres, Huber loss). The top of the head pairs
    // too: it is far behind the nose tip, so the pitch moves it most (the skull is round there,
    // so its highest row moves with the skull, not with one point of it). The chin's lower edge
    // is only checked: a soft or double chin and collars move it in a profile.
    std::vector<HeightPair> pairs;
    const double mm_f = ff.mm_per_pixel;
    auto collect = [&](const SideSilhouette& sl, std::map<std::string, Eigen::Vector2d>* marks) {
      pairs.clear();
      if (!FindProfileMarks(sl, r.front_m, r.side_m.face_box, marks)) return false;
      for (const auto& [name, front_row] : FrontRowsOfMarks(r.front_m)) {
        const auto it = marks->find(name);
        if (it == marks->end()) continue;
        const auto bias = calibration_.side_height_bias_mm.find(name);
        // The bias is a height difference (front - side, mm): in front rows it is -bias / mm.
        const double b = bias == calibration_.side_height_bias_mm.end() ? 0 : bias->second;
        if (name != "chin") pairs.push_back({name, front_row + b / mm_f, it->second, b});
      }
      return pairs.size() >= 4;
    };
    std::map<std::string, Eigen::Vector2d> marks;
    if (!collect(sil, &marks)) {
      return Status::InputError(
          "side photo: cannot find the nose, lips and chin on the profile silhouette");
    }
    // Until calibrated (the generic head's own photos, which are the reference) no pitch is fitted.
    const bool calibrated = !calibration_.side_height_bias_mm.empty();
    HeightFit fit = FitSideHeights(pairs, marks.at("nose_tip"), calibrated);
    r.side_m.pitch_degrees = fit.pitch_degrees;
    if (std::abs(fit.pitch_degrees) > options_.pitch_correction_degrees) {
      // The fit on a pitched profile falls a little short (its marks move along the profile as
      // it turns): turn the original photo by the total, refit, up to three times.
      const Image original = side;
      const Eigen::Vector2d c = marks.at("nose_tip");
      for (int round = 0; round < 3; ++round) {
        // p' = c + R(phi) (p - c): Rotate(image, c, -phi) samples the input at c + R(-phi)(p-c).
        side = Rotate(original, c, -r.side_m.pitch_degrees);
        if (!MeasureSideSilhouette(side, options_.background_threshold, &sil) ||
            !collect(sil, &marks)) {
          return Status::InputError("side photo: the profile is lost once the head pitch (" +
                                    std::to_string(r.side_m.pitch_degrees) + " degrees) is undone");
        }
        const double more = FitSideHeights(pairs, marks.at("nose_tip"), true).pitch_degrees;
        if (std::abs(more) < 0.3) break;
        r.side_m.pitch_degrees += more;
      }
      r.side_m.pitch_corrected = true;
      r.warnings.push_back("side photo: head pitched by " + std::to_string(r.side_m.pitch_degrees) +
                           " degrees against the front photo; turned to agree");
    }
    // Scale and offset alone, on the photo as it now is.
    fit = FitSideHeights(pairs, marks.at("nose_tip"), false);
    r.side_m.front_edge = sil.left;
    r.side_m.back_edge = sil.right;
    r.side_m.top_row = sil.top;
    r.side_m.marks = marks;
    // Front rows v_f = a + k v_s: the side frame shares the front frame's heights.
    const double chin_side = (ff.origin.y() - fit.a) / fit.k;
    for (const HeightPair& p : pairs) {
      const double v = fit.a + fit.k * p.side.y();
      r.side_m.height_residual_mm[p.name] = mm_f * (v - p.front_row) + p.bias_mm;
    }
    const auto chin_mark = marks.find("chin");
    if (chin_mark != marks.end() && std::abs(chin_mark->second.y() - chin_side) > 0.08 * hh) {
      r.warnings.push_back("side photo: the chin seen in the silhouette (row " +
                           std::to_string(static_cast<int>(chin_mark->second.y())) +
                           ") disagrees with the front photo's heights (row " +
                           std::to_string(static_cast<int>(chin_side)) + ")");
    }
    int chin_row_side = std::clamp(static_cast<int>(chin_side), 0, side.height - 1);
    while (chin_row_side > 0 && sil.left[chin_row_side] < 0) --chin_row_side;
    r.side_m.nose_tip = marks.at("nose_tip");
    r.side_m.chin = {sil.left[chin_row_side] + 0.5, chin_side};
    ViewFrame& sf = r.side_frame;
    sf.width = side.width;
    sf.height = side.height;
    sf.mirrored = r.side_m.was_facing_right;
    sf.mm_per_pixel = mm_f * fit.k;  // heights agree between the views
    sf.h_sign = -1;                  // the nose points to image left: image right is -z
    sf.origin = {r.side_m.nose_tip.x(), chin_side};  // z = 0 at the nose tip
    sf.y0 = ff.y0;
    r.side = std::move(side);
    r.has_side = true;
  } else {
    r.warnings.push_back("no side photo: depth comes from the typical-face relation");
  }
  *out = std::move(r);
  return Status::Ok();
}

}  // namespace headclone
