#include "features/structured_snake.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <deque>

#include "core/pyramid.h"

namespace headclone {

Status SnakeOptions::Check() const {
  if (alpha < 0 || beta < 0) return Status::InvalidArgument("snake alpha and beta must be >= 0");
  if (!(gamma > 0)) return Status::InvalidArgument("snake gamma must be > 0");
  if (kappa < 0) return Status::InvalidArgument("snake kappa must be >= 0");
  if (max_iterations < 1) return Status::InvalidArgument("snake max_iterations must be >= 1");
  if (!(edge_quantile > 0 && edge_quantile <= 1))
    return Status::InvalidArgument("snake edge_quantile must be in (0, 1]");
  if (max_offset < 0) return Status::InvalidArgument("snake max_offset must be >= 0");
  if (!(max_move > 0) || !(convergence > 0))
    return Status::InvalidArgument("snake max_move and convergence must be > 0");
  return Status::Ok();
}

namespace {
// Sobel derivatives of channel c (per pixel; the 3x3 kernels divided by 8), reflect-101 borders.
void Sobel(const Image& img, int c, Image* gx, Image* gy) {
  const int w = img.width, h = img.height;
  *gx = Image(w, h, 1);
  *gy = Image(w, h, 1);
  auto at = [&](int x, int y) {
    x = x < 0 ? -x : (x >= w ? 2 * w - 2 - x : x);
    y = y < 0 ? -y : (y >= h ? 2 * h - 2 - y : y);
    return img.at(std::clamp(x, 0, w - 1), std::clamp(y, 0, h - 1), c);
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      gx->at(x, y, 0) = (at(x + 1, y - 1) + 2 * at(x + 1, y) + at(x + 1, y + 1) - at(x - 1, y - 1) -
                         2 * at(x - 1, y) - at(x - 1, y + 1)) /
                        8.f;
      gy->at(x, y, 0) = (at(x - 1, y + 1) + 2 * at(x, y + 1) + at(x + 1, y + 1) - at(x - 1, y - 1) -
                         2 * at(x, y - 1) - at(x + 1, y - 1)) /
                        8.f;
    }
  }
}

// Internal-energy matrix A (N by N) assembled from the terms that exist: closed contours wrap,
// open ones get free ends (ALGORITHMS.md 1.2).
Eigen::MatrixXd InternalMatrix(int n, bool closed, double alpha, double beta) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  auto idx = [&](int i) { return (i + n) % n; };
  // Elasticity: 1/2 alpha |v_i - v_{i-1}|^2.
  for (int i = closed ? 0 : 1; i < n; ++i) {
    const int a = idx(i - 1), b = i;
    A(a, a) += alpha;
    A(b, b) += alpha;
    A(a, b) -= alpha;
    A(b, a) -= alpha;
  }
  // Rigidity: 1/2 beta |v_{i-1} - 2 v_i + v_{i+1}|^2.
  for (int i = closed ? 0 : 1; i < (closed ? n : n - 1); ++i) {
    const int k[3] = {idx(i - 1), i, idx(i + 1)};
    const double c[3] = {1, -2, 1};
    for (int r = 0; r < 3; ++r)
      for (int s = 0; s < 3; ++s) A(k[r], k[s]) += beta * c[r] * c[s];
  }
  return A;
}
}  // namespace

Image ComputeEdgeField(const Image& scalar, double quantile) {
  Image gx, gy;
  Sobel(scalar, 0, &gx, &gy);
  Image e(scalar.width, scalar.height, 1);
  for (size_t i = 0; i < e.pixels.size(); ++i)
    e.pixels[i] = gx.pixels[i] * gx.pixels[i] + gy.pixels[i] * gy.pixels[i];
  float emax = 0;
  if (quantile >= 1) {
    for (float v : e.pixels) emax = std::max(emax, v);
  } else if (!e.pixels.empty()) {
    std::vector<float> sorted = e.pixels;
    const size_t k = static_cast<size_t>(std::clamp(quantile, 0.0, 1.0) * (sorted.size() - 1));
    std::nth_element(sorted.begin(), sorted.begin() + k, sorted.end());
    emax = sorted[k];
  }
  if (emax > 0)
    for (float& v : e.pixels) v = std::min(v / emax, 1.f);
  Image ex, ey;
  Sobel(e, 0, &ex, &ey);
  Image field(scalar.width, scalar.height, 3);
  for (size_t i = 0, n = e.pixels.size(); i < n; ++i) {
    field.pixels[3 * i] = e.pixels[i];
    field.pixels[3 * i + 1] = ex.pixels[i];
    field.pixels[3 * i + 2] = ey.pixels[i];
  }
  return field;
}

Image BlendColours(const Image& rgb, const Eigen::Vector3f& w, float lo, float hi) {
  Image out(rgb.width, rgb.height, 1);
  const float span = std::max(hi - lo, 1e-6f);
  for (int y = 0; y < rgb.height; ++y)
    for (int x = 0; x < rgb.width; ++x) {
      float v = 0;
      for (int c = 0; c < 3; ++c) v += w[c] * rgb.at(x, y, std::min(c, rgb.channels - 1));
      out.at(x, y, 0) = std::clamp((v - lo) / span, 0.f, 1.f);
    }
  return out;
}

namespace {
// `start`: the contour the shape and the offset limit refer to (#N by 2).
Status RunSnakeFrom(const Image& field, const SnakeOptions& options, const Eigen::MatrixX2d& start,
                    Snake* snake, SnakeSummary* summary) {
  Status s = options.Check();
  if (!s.ok()) return s;
  const int n = static_cast<int>(snake->nodes.rows());
  if (n < (snake->closed ? 3 : 2))
    return Status::InvalidArgument("a snake needs at least 2 nodes (3 when closed)");
  if (!snake->anchored.empty() && static_cast<int>(snake->anchored.size()) != n) {
    return Status::InvalidArgument("snake anchor flags must match its nodes");
  }
  if (field.channels != 3 || field.empty())
    return Status::InvalidArgument("snake needs an edge field (ComputeEdgeField)");
  auto anchored = [&](int i) { return !snake->anchored.empty() && snake->anchored[i]; };

  // M = A + gamma I with Dirichlet rows for anchors; factored once (precompute, then iterate).
  const Eigen::MatrixXd A = InternalMatrix(n, snake->closed, options.alpha, options.beta);
  // Keeping the shape: the internal force is -A (x - x0), so A x0 joins the right-hand side.
  const Eigen::MatrixX2d shape_force =
      options.keep_shape ? Eigen::MatrixX2d(A * start) : Eigen::MatrixX2d::Zero(n, 2);
  Eigen::MatrixXd M = A;
  M.diagonal().array() += options.gamma;
  for (int i = 0; i < n; ++i) {
    if (!anchored(i)) continue;
    M.row(i).setZero();
    M(i, i) = 1.0;
  }
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(M);

  Eigen::MatrixX2d x = snake->nodes;
  std::deque<Eigen::MatrixX2d> history;
  SnakeSummary sum;
  for (int it = 0; it < options.max_iterations; ++it) {
    Eigen::MatrixX2d rhs = options.gamma * x + shape_force;
    for (int i = 0; i < n; ++i) {
      if (anchored(i)) {
        rhs.row(i) = x.row(i);
        continue;
      }
      // Unit normal from the neighbours (one-sided at the ends of open contours).
      const int a = snake->closed ? (i + n - 1) % n : std::max(i - 1, 0);
      const int b = snake->closed ? (i + 1) % n : std::min(i + 1, n - 1);
      Eigen::Vector2d t = (x.row(b) - x.row(a)).transpose();
      if (t.norm() < 1e-9) continue;
      const Eigen::Vector2d normal = Eigen::Vector2d(-t.y(), t.x()).normalized();
      const Eigen::Vector2d grad(field.Sample(x(i, 0), x(i, 1), 1),
                                 field.Sample(x(i, 0), x(i, 1), 2));
      rhs.row(i) += options.kappa * normal.dot(grad) * normal.transpose();
    }
    Eigen::MatrixX2d next = lu.solve(rhs);
    // Clamp each node's step: m * tanh(d / m).
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < 2; ++c) {
        const double d = next(i, c) - x(i, c);
        next(i, c) = x(i, c) + options.max_move * std::tanh(d / options.max_move);
      }
      if (options.max_offset > 0) {
        const Eigen::Vector2d d = (next.row(i) - start.row(i)).transpose();
        if (d.norm() > options.max_offset)
          next.row(i) = start.row(i) + (d * (options.max_offset / d.norm())).transpose();
      }
      next(i, 0) = std::clamp(next(i, 0), 0.0, static_cast<double>(field.width));
      next(i, 1) = std::clamp(next(i, 1), 0.0, static_cast<double>(field.height));
    }
    x = next;
    ++sum.iterations;
    history.push_back(x);
    if (history.size() > 10) history.pop_front();
    if (history.size() == 10) {
      sum.last_move = (history.back() - history.front()).rowwise().norm().maxCoeff();
      if (sum.last_move < options.convergence) {
        sum.converged = true;
        break;
      }
    }
  }
  snake->nodes = x;
  if (summary) *summary = sum;
  return Status::Ok();
}
}  // namespace

Status RunSnake(const Image& field, const SnakeOptions& options, Snake* snake,
                SnakeSummary* summary) {
  const Eigen::MatrixX2d start = snake->nodes;
  return RunSnakeFrom(field, options, start, snake, summary);
}

Status RunSnakeMultiresolution(const Image& scalar, int levels, const SnakeOptions& options,
                               Snake* snake, SnakeSummary* summary) {
  if (levels < 1) return Status::InvalidArgument("snake pyramid needs at least 1 level");
  if (scalar.channels != 1)
    return Status::InvalidArgument("snake pyramid needs a 1-channel image (BlendColours)");
  const std::vector<Image> pyramid = GaussianPyramid(scalar, levels);
  const Eigen::MatrixX2d start = snake->nodes;
  SnakeSummary last;
  for (int l = static_cast<int>(pyramid.size()) - 1; l >= 0; --l) {
    // REDUCE puts sample i of level l over sample 2i of level l-1. With pixel centres at +0.5
    // that maps continuous coordinates as u_l = (u_0 + o) / 2^l with o = (2^l - 1) / 2.
    const double scale = std::ldexp(1.0, l), offset = 0.5 * (scale - 1.0);
    Snake level = *snake;
    level.nodes = (level.nodes.array() + offset) / scale;
    // The shape and the offset limit refer to where the contour started, at every level.
    SnakeOptions at_level = options;
    at_level.max_offset = options.max_offset / scale;
    const Eigen::MatrixX2d origin = (start.array() + offset) / scale;
    Status s = RunSnakeFrom(ComputeEdgeField(pyramid[l], options.edge_quantile), at_level, origin,
                            &level, &last);
    if (!s.ok()) return s;
    snake->nodes = level.nodes.array() * scale - offset;
  }
  if (summary) *summary = last;
  return Status::Ok();
}

}  // namespace headclone
