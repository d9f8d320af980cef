#pragma once
// Structured snakes (paper section 2.2; Kass, Witkin & Terzopoulos 1988; ALGORITHMS.md section
// 1): discrete active contours with elasticity alpha, rigidity beta and viscosity gamma, pulled
// along their normals by the gradient of the edge potential E = |grad I|^2 (Sobel), with anchored
// nodes that keep the structure, open or closed, and a fixed node count so that node k always
// maps to the same feature point. Coarse-to-fine over a Burt-Adelson pyramid (a = 0.4).

#include <Eigen/Core>
#include <vector>

#include "core/image.h"
#include "core/status.h"

namespace headclone {

struct SnakeOptions {
  double alpha = 0.1;         ///< elasticity (per squared pixel of node spacing)
  double beta = 0.3;          ///< rigidity
  double gamma = 1.0;         ///< viscosity: inverse time step
  double kappa = 3.0;         ///< weight of the image force (E normalised to [0, 1])
  int max_iterations = 300;   ///< per pyramid level
  double max_move = 1.0;      ///< pixels a node may move per iteration (tanh clamp)
  double convergence = 0.05;  ///< stop when no node moved more than this over 10 iterations
  /// Internal energy on the deformation from the starting contour (alpha |d(v - v0)|^2, beta
  /// |d2(v - v0)|^2) instead of on the contour itself: the snake keeps the shape it started with
  /// (a wireframe's) and does not shrink where the image has no edge.
  bool keep_shape = false;
  /// Nodes stay within this many pixels of where they started (0: no limit).
  double max_offset = 0;
  /// E is normalised by this quantile of its values (1: the maximum), then clamped to 1: below 1,
  /// one very strong edge (a silhouette) does not flatten the weaker ones around it.
  double edge_quantile = 1.0;
  Status Check() const;
};

/// A contour in pixel coordinates (x right, y down, pixel centres at +0.5).
struct Snake {
  Eigen::MatrixX2d nodes;  ///< #N by 2
  bool closed = false;
  std::vector<bool> anchored;  ///< #N; anchored nodes do not move (empty: none)
};

struct SnakeSummary {
  int iterations = 0;
  double last_move = 0;  ///< largest node motion over the last 10 iterations, pixels
  bool converged = false;
};

/// The edge potential and its gradient: channel 0 E = |grad I|^2 / q, clamped to 1, where q is
/// the `quantile` of |grad I|^2 over the image (1: the maximum); channels 1-2 dE/dx, dE/dy.
Image ComputeEdgeField(const Image& scalar, double quantile = 1.0);

/// Scalar image for a region: I = w . RGB, then stretched to [0, 1] between lo and hi
/// (the paper's colour blending and clamping, different for hair and face).
Image BlendColours(const Image& rgb, const Eigen::Vector3f& weights, float lo = 0.f,
                   float hi = 1.f);

/// Runs the snake on one edge field until it converges or max_iterations.
Status RunSnake(const Image& edge_field, const SnakeOptions& options, Snake* snake,
                SnakeSummary* summary = nullptr);

/// Coarse to fine: the snake runs on level `levels - 1` of the scalar image's Gaussian pyramid
/// (coordinates scaled by 2^-l), then on each finer level. Widens the capture range.
Status RunSnakeMultiresolution(const Image& scalar, int levels, const SnakeOptions& options,
                               Snake* snake, SnakeSummary* summary = nullptr);

}  // namespace headclone
