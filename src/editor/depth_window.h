#pragma once
// The nearest and the farthest surface behind each sample of a window of a view (depth buffers,
// as Relief's depth and ID buffer queries): the triangles of a mesh projected by a camera and
// rasterized at the centres of a grid of cells. The relief's visibility test and the inflation's
// chords' ends read it.

#include <vector>

#include "render/camera.h"

namespace headclone {

class DepthWindow {
 public:
  /// The window's cells: `nx` by `ny`, each `cell` pixels, cell (0, 0)'s corner at `origin`.
  DepthWindow(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Camera& camera,
              const Eigen::Vector2d& origin, double cell, int nx, int ny);
  /// The farthest of the nearest surfaces at the four cell centres around `px` (infinity outside
  /// the window): a vertex nearer than that (plus a tolerance) is seen.
  double Around(const Eigen::Vector2d& px) const;
  /// The nearest and the farthest surface's depth (Camera::Depth) at cell (x, y): +infinity and
  /// -infinity where no surface is (or outside the window).
  double Near(int x, int y) const;
  double Far(int x, int y) const;

 private:
  void Raster(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);
  Eigen::Vector2d origin_;
  double cell_;
  int w_, h_;
  std::vector<double> near_, far_;
};

}  // namespace headclone
