#include "normalize/photo_normalize.h"

// dlib (the face detector and the landmark model) and OpenCV's profile cascade stay inside this
// file; the steps that need neither are in normalize_steps.h.
#include <dlib/image_processing.h>
#include <dlib/image_processing/frontal_face_detector.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <future>
#include <memory>

#include "core/data_folder.h"
#include "normalize/normalize_steps.h"

namespace headclone {

using normalize::EstimateRollDegrees;
using normalize::FocalPixels;
using normalize::MeasureFrontFrame;
using normalize::NormalizeSide;
using normalize::ProfileFace;
using normalize::Rotate;
using normalize::Turned;

std::string DefaultFaceDetectorFile() {
  return FindDataPath(nullptr, "models/frontal_face_detector.dat", HEADCLONE_FACE_DETECTOR_FILE);
}

Status NormalizeOptions::Check() const {
  if (!(background_threshold > 0 && background_threshold < 1)) {
    return Status::InvalidArgument("background_threshold must be in (0, 1)");
  }
  if (!(roll_correction_degrees >= 0 && roll_correction_degrees <= 45))
    return Status::InvalidArgument("roll_correction_degrees must be in 0..45");
  if (!(pitch_correction_degrees >= 0 && pitch_correction_degrees <= 45))
    return Status::InvalidArgument("pitch_correction_degrees must be in 0..45");
  if (!(max_photo_side >= 256 && max_photo_side <= 16384))
    return Status::InvalidArgument("max_photo_side must be in 256..16384");
  return Status::Ok();
}

Status PhotoCameras::Check() const {
  for (const double f : {front_focal_35mm, side_focal_35mm})
    if (!(f == 0 || (f >= 5 && f <= 2000)))
      return Status::InvalidArgument("focal lengths must be 0 (orthographic) or 5..2000 mm");
  return Status::Ok();
}

Eigen::Vector2d ViewFrame::ToModel(const Eigen::Vector2d& px) const {
  return {h_sign * mm_per_pixel * (px.x() - origin.x()), y0 - mm_per_pixel * (px.y() - origin.y())};
}

Eigen::Vector2d ViewFrame::ToPixel(const Eigen::Vector2d& m) const {
  return {origin.x() + h_sign * m.x() / mm_per_pixel, origin.y() + (y0 - m.y()) / mm_per_pixel};
}

// A point at depth d in front of the reference plane, seen from D = f * mm away, is magnified by
// D / (D - d) about the principal point.
Eigen::Vector2d ViewFrame::Orthographic(const Eigen::Vector2d& px, double depth_mm) const {
  if (focal_px <= 0) return px;
  const double D = focal_px * mm_per_pixel;
  return principal + (px - principal) * ((D - depth_mm) / D);
}

Eigen::Vector2d ViewFrame::OrthographicModel(const Eigen::Vector2d& model, double depth_mm) const {
  if (focal_px <= 0) return model;
  return ToModel(Orthographic(ToPixel(model), depth_mm));
}

Eigen::Vector2d ViewFrame::PerspectiveModel(const Eigen::Vector2d& model, double depth_mm) const {
  if (focal_px <= 0) return model;
  const double D = focal_px * mm_per_pixel;
  return ToModel(principal + (ToPixel(model) - principal) * (D / (D - depth_mm)));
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
  n->cameras_ = cameras_;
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

// The photo scaled down (area average) so that its longer side is at most `max_side`; `scale`
// receives the factor (1: unchanged, the photo itself returned).
Image FitToSide(Image img, int max_side, double* scale) {
  const int longer = std::max(img.width, img.height);
  *scale = 1;
  if (longer <= max_side) return img;
  *scale = static_cast<double>(max_side) / longer;
  const cv::Mat full(img.height, img.width, CV_32FC(img.channels), img.pixels.data());
  const int w = std::max(1, static_cast<int>(std::lround(img.width * *scale))),
            h = std::max(1, static_cast<int>(std::lround(img.height * *scale)));
  Image out(w, h, img.channels);
  cv::Mat small(h, w, CV_32FC(img.channels), out.pixels.data());
  cv::resize(full, small, small.size(), 0, 0, cv::INTER_AREA);
  return out;
}

// The profile cascade on the side photo (as given, or mirrored): the best detection's box in the
// pixels of the photo as searched (the mirrored photo's when mirrored) and its weight (0: none).
// The photo is searched at 384 pixels wide.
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

// Front: exactly one face, its landmarks (dlib) and its roll; beyond the threshold the photo is
// turned upright about the face and the landmarks found again (r->front is then the turned
// photo).
Status FindFrontLandmarks(dlib::frontal_face_detector& detector,
                          const dlib::shape_predictor& predictor, double roll_correction_degrees,
                          const Eigen::Vector4i* face_box, NormalizedPhotos* out) {
  NormalizedPhotos& r = *out;
  const auto dimg = ToDlib(r.front);
  std::vector<dlib::rectangle> faces;
  if (face_box) {
    faces.emplace_back((*face_box)[0], (*face_box)[1], (*face_box)[0] + (*face_box)[2] - 1,
                       (*face_box)[1] + (*face_box)[3] - 1);
  } else {
    faces = detector(dimg, 0);
    if (faces.empty()) faces = detector(dimg, 1);  // small faces: upsample once
  }
  if (faces.empty()) return Status::InputError("no face found in the front photo");
  if (faces.size() > 1) {
    return Status::InputError("the front photo shows " + std::to_string(faces.size()) +
                              " faces; headclone needs one person");
  }
  auto landmarks = [&](const dlib::array2d<dlib::rgb_pixel>& im, const dlib::rectangle& box) {
    const auto shape = predictor(im, box);
    for (int i = 0; i < 68; ++i)
      r.front_m.landmarks[i] = {shape.part(i).x() + 0.5, shape.part(i).y() + 0.5};
    r.front_m.face_box = {static_cast<int>(box.left()), static_cast<int>(box.top()),
                          static_cast<int>(box.width()), static_cast<int>(box.height())};
  };
  landmarks(dimg, faces[0]);
  // Head roll (paper 2.3: real pairs are never quite upright): measured with Ceres from the
  // level landmark pairs, so that every later stage sees a level head.
  r.front_m.roll_degrees = EstimateRollDegrees(r.front_m.landmarks);
  if (std::abs(r.front_m.roll_degrees) > roll_correction_degrees) {
    Eigen::Vector2d center = Eigen::Vector2d::Zero();
    for (const auto& p : r.front_m.landmarks) center += p / 68.0;
    r.front = Rotate(r.front, center, r.front_m.roll_degrees);
    r.front_frame.principal = Turned(r.front_frame.principal, center, r.front_m.roll_degrees);
    r.front_m.roll_corrected = true;
    const auto upright = ToDlib(r.front);
    std::vector<dlib::rectangle> again = detector(upright, 0);
    if (again.empty()) again = detector(upright, 1);
    if (again.size() != 1)
      return Status::InputError("no single face found in the front photo once turned upright");
    landmarks(upright, again[0]);
  }
  return Status::Ok();
}

}  // namespace

Status PhotoNormalizer::Normalize(const GenericHead& head, const Image& front_in,
                                  const Image& side_in, NormalizedPhotos* out,
                                  const Eigen::Vector4i* face_box, PhotoInput* failed) const {
  if (failed) *failed = PhotoInput::kFront;
  NormalizedPhotos r;
  r.front = FitToSide(ToRgb(front_in), options_.max_photo_side, &r.front_m.photo_scale);
  r.front_frame.principal = {0.5 * r.front.width, 0.5 * r.front.height};
  r.front_frame.focal_px = FocalPixels(cameras_.front_focal_35mm, r.front.width, r.front.height);
  Status s = FindFrontLandmarks(impl_->detector, *impl_->predictor,
                                options_.roll_correction_degrees, face_box, &r);
  if (s.ok()) s = MeasureFrontFrame(head, options_.background_threshold, &r);
  if (!s.ok()) return s;
  if (!side_in.empty()) {
    Image side = FitToSide(ToRgb(side_in), options_.max_photo_side, &r.side_m.photo_scale);
    // The profile cascade, both ways round (NormalizeSide weighs it against the silhouette).
    ProfileFace as_is, mirrored;
    if (options_.profile_detector) {
      as_is = DetectProfile(impl_->profile, side, false);
      mirrored = DetectProfile(impl_->profile, side, true);
    }
    s = NormalizeSide(options_, calibration_, cameras_.side_focal_35mm, std::move(side), as_is,
                      mirrored, &r);
    if (!s.ok() && (options_.require_side || s.code() != StatusCode::kInputError)) {
      if (failed) *failed = PhotoInput::kSide;
      return s;
    }
    // The side photo left out (NormalizeSide wrote nothing into r): the pair is cloned as from
    // the front alone.
    if (!s.ok()) {
      r.warnings.push_back(s.message() +
                           " (the side photo is left out: depth comes from the typical-face "
                           "relation)");
    }
  } else {
    r.warnings.push_back("no side photo: depth comes from the typical-face relation");
  }
  *out = std::move(r);
  return Status::Ok();
}

}  // namespace headclone
