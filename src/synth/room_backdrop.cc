#include "synth/room_backdrop.h"

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>

namespace headclone {

Image InARoom(const Image& photo, unsigned seed, std::vector<char>* truth) {
  const int w = photo.width, h = photo.height;
  Image out = photo;
  truth->assign(static_cast<size_t>(w) * h, 0);
  Eigen::Vector3f backdrop(photo.at(0, 0, 0), photo.at(0, 0, 1), photo.at(0, 0, 2));
  struct Box {
    int x0, y0, x1, y1;
    Eigen::Vector3f c;
  };
  std::vector<Box> boxes = {{w * 4 / 5, h / 20, w * 19 / 20, h * 3 / 10, {0.97f, 0.97f, 0.93f}}};
  uint32_t state = seed * 2654435761u + 1;
  auto next = [&] { return (state = state * 1664525u + 1013904223u) >> 8 & 0xffff; };
  for (int k = 0; k < 14; ++k) {
    const int x0 = static_cast<int>(next() % (w / 10)) + (k % 2 ? w * 4 / 5 : 0),
              y0 = static_cast<int>(next() % h);
    boxes.push_back({x0,
                     y0,
                     std::min(k % 2 ? w : w / 5, x0 + 10 + static_cast<int>(next() % (w / 10))),
                     std::min(h, y0 + 10 + static_cast<int>(next() % (h / 5))),
                     {next() / 65535.f, next() / 65535.f, next() / 65535.f}});
  }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Eigen::Vector3f c(photo.at(x, y, 0), photo.at(x, y, 1), photo.at(x, y, 2));
      if ((c - backdrop).norm() > 0.02f) {
        (*truth)[static_cast<size_t>(y) * w + x] = 1;
        continue;
      }
      Eigen::Vector3f wall = Eigen::Vector3f(0.78f, 0.72f, 0.62f) * (0.8f + 0.25f * y / h);
      for (const Box& b : boxes)
        if (x >= b.x0 && x < b.x1 && y >= b.y0 && y < b.y1) wall = b.c;
      for (int ch = 0; ch < 3; ++ch) out.at(x, y, ch) = wall[ch];
    }
  return out;
}

}  // namespace headclone
