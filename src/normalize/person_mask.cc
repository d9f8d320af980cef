// The person told from any background: a plain backdrop is the easy case (its colour, the
// median of the border, decides); a room, a wall with a shelf or a window is separated by
// OpenCV's GrabCut seeded from the face the detectors found, and the garment is cut off below
// the chin by a skin colour model learnt on the face itself.
#include <Eigen/LU>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "normalize/normalize_steps.h"

namespace headclone::normalize {

namespace {

// The fraction of the border pixels (those BorderMedian reads) within `threshold` of their
// median colour.
double BorderAgreement(const Image& img, double threshold) {
  const Eigen::Vector3f median = BorderMedian(img);
  size_t agree = 0, n = 0;
  auto count = [&](int x, int y) {
    agree += (Eigen::Vector3f(img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2)) - median).norm() <=
             threshold;
    ++n;
  };
  for (int x = 0; x < img.width; ++x) count(x, 0);
  for (int y = 0; y < img.height; ++y) count(0, y), count(img.width - 1, y);
  return static_cast<double>(agree) / n;
}

// The photo (RGB, as Normalize makes it) at the working size, 8-bit.
cv::Mat WorkingCopy(const Image& img, double scale) {
  const cv::Mat full(img.height, img.width, CV_32FC3, const_cast<float*>(img.pixels.data()));
  cv::Mat small;
  const cv::Size size(std::max(1, static_cast<int>(std::lround(img.width * scale))),
                      std::max(1, static_cast<int>(std::lround(img.height * scale))));
  cv::resize(full, small, size, 0, 0, cv::INTER_AREA);
  cv::Mat bytes;
  small.convertTo(bytes, CV_8UC3, 255.0);
  return bytes;
}

// GrabCut's initial labels from the face (working-size pixels). Front: the face box's core is
// the person for sure; a head ellipse above and around the face, the neck and the shoulders
// widening below the chin probably are; far to the sides at head height and far above the head
// is background for sure. Profile (nose to image left; mirrored by `dir`): the cheek in the
// face box's back half is sure, the head reaches back about a box width and a half behind it.
cv::Mat SeedLabels(const cv::Size& size, const PersonSeed& seed, double scale) {
  cv::Mat m(size, CV_8U, cv::Scalar(cv::GC_PR_BGD));
  const double bx = seed.box[0] * scale, by = seed.box[1] * scale, bw = seed.box[2] * scale,
               bh = seed.box[3] * scale, chin = seed.chin_row * scale;
  const bool front = seed.kind == PersonSeed::Kind::kFront;
  const double dir = seed.kind == PersonSeed::Kind::kProfileNoseRight ? -1 : 1;
  // Profile boxes are described as if the nose pointed left: x measured from the nose side.
  const double x0 = dir > 0 ? bx : bx + bw;
  auto along = [&](double x) { return dir * (x - x0); };  // 0 at the nose side, bw at the back
  auto ellipse = [](double dx, double dy, double ax, double ay) {
    return (dx / ax) * (dx / ax) + (dy / ay) * (dy / ay) < 1;
  };
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      uint8_t& l = m.at<uint8_t>(y, x);
      const double below = std::max(0.0, py - (chin + 0.2 * bh));
      if (front) {
        const double cx = bx + 0.5 * bw;
        const bool head = ellipse(px - cx, py - (by + 0.25 * bh), 0.85 * bw, 1.05 * bh);
        const bool body = py > chin - 0.2 * bh && std::abs(px - cx) < 0.35 * bw + 1.2 * below;
        if (head || body) l = cv::GC_PR_FGD;
        if (ellipse(px - cx, py - (by + 0.5 * bh), 0.3 * bw, 0.38 * bh)) l = cv::GC_FGD;
        if ((std::abs(px - cx) > 1.5 * bw && py < chin) || py < by - 1.3 * bh) l = cv::GC_BGD;
      } else {
        const double a = along(px);
        const bool head = ellipse(a - 0.9 * bw, py - (by + 0.25 * bh), 1.15 * bw, 0.95 * bh);
        const bool body =
            py > chin - 0.2 * bh && a > 0.3 * bw - 0.3 * below && a < 1.8 * bw + 0.6 * below;
        if (head || body) l = cv::GC_PR_FGD;
        if (ellipse(a - 0.6 * bw, py - (by + 0.5 * bh), 0.18 * bw, 0.25 * bh)) l = cv::GC_FGD;
        if ((a < -0.5 * bw && py < chin + 0.5 * bh) || (a > 3.2 * bw && py < chin) ||
            py < by - 1.4 * bh)
          l = cv::GC_BGD;
      }
    }
  }
  // The top and side borders are background (the bottom one is where the person leaves the
  // frame).
  m.row(0).setTo(cv::GC_BGD);
  m.col(0).setTo(cv::GC_BGD);
  m.col(size.width - 1).setTo(cv::GC_BGD);
  return m;
}

// Below the chin, the first row where the person's pixels are mostly not skin (a collar, a
// shirt, a scarf) and every row after it leave the mask; so do rows more than `neck` rows below
// the chin. Skin: the face core's colour in YCrCb's chroma, within 3.5
// standard deviations (a floor keeps the model from being too narrow on an even face).
void CutBelowNeck(const cv::Mat& bytes, const cv::Mat& labels, double chin, double neck,
                  cv::Mat* person) {
  cv::Mat ycc;
  cv::cvtColor(bytes, ycc, cv::COLOR_RGB2YCrCb);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  int n = 0;
  for (int y = 0; y < ycc.rows; ++y)
    for (int x = 0; x < ycc.cols; ++x)
      if (labels.at<uint8_t>(y, x) == cv::GC_FGD) {
        const cv::Vec3b p = ycc.at<cv::Vec3b>(y, x);
        const Eigen::Vector2d c(p[1], p[2]);
        mean += c;
        cov += c * c.transpose();
        ++n;
      }
  const int last_row = std::min(person->rows, static_cast<int>(std::ceil(chin + neck)));
  int cut = last_row;
  if (n > 10) {
    mean /= n;
    cov = cov / n - mean * mean.transpose();
    cov += Eigen::Matrix2d::Identity() * 4.0;  // at least 2 levels of chroma spread
    const Eigen::Matrix2d inv = cov.inverse();
    for (int y = std::max(0, static_cast<int>(chin + 0.15 * neck)); y < last_row; ++y) {
      int count = 0, skin = 0;
      for (int x = 0; x < ycc.cols; ++x) {
        if (!person->at<uint8_t>(y, x)) continue;
        const cv::Vec3b p = ycc.at<cv::Vec3b>(y, x);
        const Eigen::Vector2d d = Eigen::Vector2d(p[1], p[2]) - mean;
        ++count;
        skin += d.dot(inv * d) < 3.5 * 3.5;
      }
      if (count > 0 && skin < 0.6 * count) {
        cut = y;
        break;
      }
    }
  }
  if (cut < person->rows) person->rowRange(cut, person->rows).setTo(0);
}

// Only the connected part of the mask that holds the face core.
void KeepFacePart(const cv::Mat& labels, cv::Mat* person) {
  cv::Mat parts;
  cv::connectedComponents(*person, parts, 8, CV_32S);
  std::vector<int> votes;
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x)
      if (labels.at<uint8_t>(y, x) == cv::GC_FGD && person->at<uint8_t>(y, x)) {
        const int k = parts.at<int>(y, x);
        if (k >= static_cast<int>(votes.size())) votes.resize(k + 1, 0);
        ++votes[k];
      }
  if (votes.empty()) return;
  const int keep = static_cast<int>(std::max_element(votes.begin(), votes.end()) - votes.begin());
  *person = parts == keep;
  person->setTo(1, *person);
}

}  // namespace

PersonSeed FrontSeed(const std::array<Eigen::Vector2d, 68>& landmarks) {
  // A box about the head's width (1.25 jaw widths, jaw points 0 and 16), its bottom just above the
  // chin (point 8): the proportions of a frontal face detector's box around a whole head.
  const double jaw = (landmarks[16] - landmarks[0]).norm();
  const double cx = 0.5 * (landmarks[0].x() + landmarks[16].x()), chin = landmarks[8].y();
  PersonSeed s;
  s.kind = PersonSeed::Kind::kFront;
  const double side = 1.25 * jaw;
  s.box = {cx - 0.5 * side, chin - 1.07 * side, side, side};
  s.chin_row = chin;
  return s;
}

bool PlainBackdrop(const Image& img, double threshold) {
  if (BorderAgreement(img, threshold) < 0.9) return false;
  // The border agrees; so must the rest: against a plain backdrop everything that differs from
  // its colour is one person (specks aside), not a shelf, a picture or a lamp beside them.
  const double scale = std::min(1.0, 640.0 / std::max(img.width, img.height));
  const cv::Mat bytes = WorkingCopy(img, scale);
  std::vector<uint8_t> r, g, b;
  auto push = [&](int x, int y) {
    const cv::Vec3b p = bytes.at<cv::Vec3b>(y, x);
    r.push_back(p[0]), g.push_back(p[1]), b.push_back(p[2]);
  };
  for (int x = 0; x < bytes.cols; ++x) push(x, 0);
  for (int y = 0; y < bytes.rows; ++y) push(0, y), push(bytes.cols - 1, y);
  auto median = [](std::vector<uint8_t> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return static_cast<double>(v[v.size() / 2]);
  };
  const cv::Vec3d backdrop(median(r), median(g), median(b));
  cv::Mat subject(bytes.size(), CV_8U);
  for (int y = 0; y < bytes.rows; ++y)
    for (int x = 0; x < bytes.cols; ++x)
      subject.at<uint8_t>(y, x) =
          cv::norm(cv::Vec3d(bytes.at<cv::Vec3b>(y, x)) - backdrop) > 255.0 * threshold;
  cv::Mat parts, stats, centroids;
  const int n = cv::connectedComponentsWithStats(subject, parts, stats, centroids, 8, CV_32S);
  int largest = 0, total = 0;
  for (int k = 1; k < n; ++k) {
    const int area = stats.at<int>(k, cv::CC_STAT_AREA);
    largest = std::max(largest, area);
    total += area;
  }
  return total - largest <= 0.005 * bytes.rows * bytes.cols;
}

Image PersonMask(const Image& img, const PersonSeed& seed) {
  const double scale = std::min(1.0, 640.0 / std::max(img.width, img.height));
  const cv::Mat bytes = WorkingCopy(img, scale);
  const cv::Mat seeds = SeedLabels(bytes.size(), seed, scale);
  cv::Mat labels = seeds.clone(), bgd, fgd;
  try {
    cv::grabCut(bytes, labels, cv::Rect(), bgd, fgd, 5, cv::GC_INIT_WITH_MASK);
  } catch (const cv::Exception&) {
    return Image();  // no background or no person sample (a face filling the frame)
  }
  cv::Mat person = (labels == cv::GC_FGD) | (labels == cv::GC_PR_FGD);
  person.setTo(1, person);
  // A neck's length: the generic head's neck ends 75 mm below the chin, a third of the head's
  // height (about 0.45 of the front box, half the profile box).
  const double neck = (seed.kind == PersonSeed::Kind::kFront ? 0.45 : 0.5) * seed.box[3] * scale;
  CutBelowNeck(bytes, seeds, seed.chin_row * scale, neck, &person);
  KeepFacePart(seeds, &person);
  // Back to the photo's size: the working mask smoothed, bilinear, halfway.
  cv::Mat soft, full;
  person.convertTo(soft, CV_32F);
  cv::resize(soft, full, cv::Size(img.width, img.height), 0, 0, cv::INTER_LINEAR);
  Image out(img.width, img.height, 1);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) out.at(x, y, 0) = full.at<float>(y, x) >= 0.5f ? 1.f : 0.f;
  return out;
}

std::vector<char> MaskPixels(const Image& mask) {
  std::vector<char> out(static_cast<size_t>(mask.width) * mask.height);
  for (size_t i = 0; i < out.size(); ++i) out[i] = mask.pixels[i] >= 0.5f;
  return out;
}

}  // namespace headclone::normalize
