// The subject against the studio backdrop: the foreground mask and the silhouette's per-row
// extents, on the front and the side photo.
#include <algorithm>
#include <cmath>

#include "normalize/normalize_steps.h"

namespace headclone::normalize {

// Per channel, the median of the top row's and the side columns' pixels.
Eigen::Vector3f BorderMedian(const Image& img) {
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
  return {median(r), median(g), median(b)};
}

// The backdrop colour: the median of the border pixels; the subject is what differs from it.
std::vector<char> ForegroundMask(const Image& img, double threshold) {
  const Eigen::Vector3f backdrop = BorderMedian(img);
  const float br = backdrop[0], bg = backdrop[1], bb = backdrop[2];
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

bool MeasureSideSilhouette(const Image& side, double threshold, SideSilhouette* s) {
  return SideSilhouetteFromMask(ForegroundMask(side, threshold), side.width, side.height, s);
}

bool SideSilhouetteFromMask(const std::vector<char>& mask, int w, int h, SideSilhouette* s) {
  RowExtents(mask, w, h, &s->left, &s->right, &s->top);
  if (s->top < 0) return false;
  s->last = h - 1;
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

}  // namespace headclone::normalize
