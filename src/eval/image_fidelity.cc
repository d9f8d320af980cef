#include "eval/image_fidelity.h"

#include <algorithm>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/quality/qualityssim.hpp>

namespace headclone {
namespace {

// SSIM's window (cv::quality::QualitySSIM blurs with an 11x11 Gaussian).
constexpr int kSsimWindow = 11;

// The image as CV_32FC3 RGB (grey replicated, alpha dropped).
cv::Mat RgbMat(const Image& im) {
  cv::Mat m(im.height, im.width, CV_32FC3);
  for (int y = 0; y < im.height; ++y) {
    cv::Vec3f* row = m.ptr<cv::Vec3f>(y);
    for (int x = 0; x < im.width; ++x)
      for (int c = 0; c < 3; ++c) row[x][c] = im.at(x, y, std::min(c, im.channels - 1));
  }
  return m;
}

}  // namespace

ImageFidelity CompareImages(const Image& a, const Image& b, const Image& mask) {
  ImageFidelity out;
  if (a.width != b.width || a.height != b.height || mask.width != a.width ||
      mask.height != a.height || a.empty())
    return out;
  const cv::Mat ma = RgbMat(a), mb = RgbMat(b);
  cv::Mat inside(a.height, a.width, CV_8U);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) inside.at<uint8_t>(y, x) = mask.at(x, y, 0) > 0.5f ? 255 : 0;
  out.pixels = cv::countNonZero(inside);
  if (out.pixels == 0) return out;
  // cv::PSNR takes whole arrays: the masked pixels, gathered into one row each.
  cv::Mat pa(1, out.pixels, CV_32FC3), pb(1, out.pixels, CV_32FC3);
  int n = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      if (inside.at<uint8_t>(y, x)) {
        pa.at<cv::Vec3f>(0, n) = ma.at<cv::Vec3f>(y, x);
        pb.at<cv::Vec3f>(0, n) = mb.at<cv::Vec3f>(y, x);
        ++n;
      }
  out.psnr_db = cv::PSNR(pa, pb, 1.0);
  // SSIM on luminance in 0..255 (QualitySSIM's constants C1 = (0.01 * 255)^2, C2 = (0.03 * 255)^2
  // are for that range). Its quality map holds each pixel's windowed SSIM; the mean is taken over
  // the pixels whose whole window lies inside the mask (the mask eroded by the window, the image
  // border counting as outside), as a window reaching the backdrop would compare it too.
  cv::Mat ya, yb;
  cv::cvtColor(ma, ya, cv::COLOR_RGB2GRAY);
  cv::cvtColor(mb, yb, cv::COLOR_RGB2GRAY);
  ya *= 255.0;
  yb *= 255.0;
  cv::Mat quality_map;
  cv::quality::QualitySSIM::compute(ya, yb, quality_map);
  cv::Mat windows;
  cv::erode(inside, windows,
            cv::getStructuringElement(cv::MORPH_RECT, cv::Size(kSsimWindow, kSsimWindow)),
            cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  if (cv::countNonZero(windows) > 0) out.ssim = cv::mean(quality_map, windows)[0];
  return out;
}

}  // namespace headclone
