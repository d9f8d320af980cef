#include "points/feature_points_3d.h"

#include <algorithm>
#include <cmath>

namespace headclone {

namespace {
// Least-squares y = a x + b; returns false when x does not vary.
bool FitLine(const std::vector<double>& x, const std::vector<double>& y, double* a, double* b) {
  const size_t n = x.size();
  if (n < 2) return false;
  double mx = 0, my = 0;
  for (size_t i = 0; i < n; ++i) mx += x[i], my += y[i];
  mx /= n;
  my /= n;
  double sxx = 0, sxy = 0;
  for (size_t i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  if (sxx <= 1e-12) return false;
  *a = sxy / sxx;
  *b = my - *a * mx;
  return true;
}
}  // namespace

Similarity FitScaleTranslation(const Eigen::MatrixXd& P, const Eigen::MatrixXd& T) {
  Similarity s;
  const Eigen::RowVector3d cp = P.colwise().mean(), ct = T.colwise().mean();
  const Eigen::MatrixXd a = P.rowwise() - cp, b = T.rowwise() - ct;
  const double den = a.squaredNorm();
  s.scale = den > 0 ? (a.array() * b.array()).sum() / den : 1.0;
  s.translation = (ct - s.scale * cp).transpose();
  return s;
}

Status BuildFeaturePoints3d(const GenericHead& head, const std::vector<FeatureObservation>& obs,
                            const FeaturePoints3dOptions& options, FeaturePoints3dResult* result) {
  const int n = static_cast<int>(head.points.size());
  if (static_cast<int>(obs.size()) != n) {
    return Status::InvalidArgument("one observation per generic feature point is needed (" +
                                   std::to_string(n) + ")");
  }
  FeaturePoints3dResult r;
  r.points = Eigen::MatrixXd::Zero(n, 3);
  r.source.assign(n, "");
  auto gen = [&](int i) { return head.PointPosition(i); };
  auto mirror_of = [&](int i) {
    return head.points[i].mirror.empty() ? -1 : head.FindPoint(head.points[i].mirror);
  };
  auto is_ear = [&](int i) { return head.points[i].group == "ears"; };

  // The side view shows one side; a point's side measurement may come from its mirror partner.
  auto side_obs = [&](int i) -> const FeatureObservation* {
    if (obs[i].in_side) return &obs[i];
    const int m = mirror_of(i);
    return m >= 0 && obs[m].in_side ? &obs[m] : nullptr;
  };

  // Midline and width relation from the front: x = midline + width_scale * x_generic.
  std::vector<double> gx, mx, mid;
  for (int i = 0; i < n; ++i) {
    if (!obs[i].in_front) continue;
    if (head.points[i].mirror.empty()) mid.push_back(obs[i].front.x());
    gx.push_back(gen(i).x());
    mx.push_back(obs[i].front.x());
  }
  double a = 1, b = 0;
  if (gx.size() < 6 || !FitLine(gx, mx, &a, &b) || a <= 0) {
    return Status::ProcessingError(
        "too few front feature points to relate the face to the generic head");
  }
  r.width_scale = a;
  r.midline_x = b;

  // Depth relation: z = depth_scale * z_generic + depth_offset, fitted on points with a side value.
  std::vector<double> gz, mz;
  for (int i = 0; i < n; ++i) {
    const FeatureObservation* s = side_obs(i);
    if (!s) continue;
    gz.push_back(gen(i).z());
    mz.push_back(s->side.x());
  }
  double dz_a = a, dz_b = 0;
  r.side_used = gz.size() >= 4;
  if (r.side_used) {
    if (options.fit_depth_scale) {
      if (!FitLine(gz, mz, &dz_a, &dz_b)) r.side_used = false;
    } else {
      double sum = 0;
      for (size_t k = 0; k < gz.size(); ++k) sum += mz[k] - a * gz[k];
      dz_b = sum / gz.size();
    }
  }
  if (!r.side_used) {
    r.warnings.push_back("no usable side view: every z comes from the typical-face relation");
    // Without a side view the generic depth is scaled like the width, centred like the front.
    dz_a = a;
    dz_b = 0;
  }
  r.depth_scale = dz_a;

  // The face's own relief along the profile: where the profile stands out of the relation (a
  // fuller mouth, a flatter brow), the face beside it does too, fading with the distance from the
  // midline. Residuals of the midline points the side view measured, by height.
  std::vector<std::pair<double, double>> relief;  // (y, measured z - relation z)
  const double nose_gz = gen(head.FindPoint("nose_tip")).z();
  if (r.side_used && options.profile_relief_mm > 0) {
    for (int i = 0; i < n; ++i) {
      if (!head.points[i].mirror.empty() || !obs[i].in_side) continue;
      if (gen(i).z() < nose_gz - 60) continue;  // the face's profile, not the skull's
      relief.emplace_back(obs[i].side.y(), obs[i].side.x() - (dz_a * gen(i).z() + dz_b));
    }
    std::sort(relief.begin(), relief.end());
  }
  auto relief_at = [&](double y, double x) {
    if (relief.size() < 3 || y < relief.front().first || y > relief.back().first) return 0.0;
    size_t k = 1;
    while (k + 1 < relief.size() && relief[k].first < y) ++k;
    const auto& [y0, r0] = relief[k - 1];
    const auto& [y1, r1] = relief[k];
    const double t = y1 > y0 ? (y - y0) / (y1 - y0) : 0.5;
    const double w =
        std::exp(-0.5 * std::pow((x - r.midline_x) / (a * options.profile_relief_mm), 2));
    return w * ((1 - t) * r0 + t * r1);
  };

  for (int i = 0; i < n; ++i) {
    const FeaturePoint& p = head.points[i];
    const FeatureObservation* s = side_obs(i);
    const bool midline = p.mirror.empty();
    const Eigen::Vector3d g = gen(i);
    Eigen::Vector3d q;
    std::string src;
    if (obs[i].in_front) {
      q.x() = midline ? r.midline_x : obs[i].front.x();
      q.y() = obs[i].front.y();
      src = "front x,y";
    } else if (s) {
      q.x() = midline ? r.midline_x : r.midline_x + a * g.x();
      q.y() = s->side.y();
      src = midline ? "side y, midline x" : "side y, relation x";
    } else {
      // Seen by neither view: the generic position carried by the relations (y is set below).
      q.x() = r.midline_x + a * g.x();
      q.y() = 0;
      src = "relation x,y";
    }
    if (s && r.side_used) {
      q.z() = s->side.x();
      if (is_ear(i)) q.y() = s->side.y();  // the ears: y from the side (paper 2.3)
      src += s == &obs[i] ? ", side z" : ", side z of mirror";
      if (is_ear(i)) src += ", side y";
    } else {
      q.z() = dz_a * g.z() + dz_b;
      if (g.z() > nose_gz - 60) q.z() += relief_at(q.y(), q.x());
      src += ", relation z";
    }
    r.points.row(i) = q.transpose();
    r.source[i] = src;
  }
  // Points seen by neither view need y consistent with the rest: fit y = a_y * y_gen + b_y.
  std::vector<double> gy, my;
  for (int i = 0; i < n; ++i) {
    if (obs[i].in_front) {
      gy.push_back(gen(i).y());
      my.push_back(obs[i].front.y());
    }
  }
  double ya = a, yb = 0;
  FitLine(gy, my, &ya, &yb);
  for (int i = 0; i < n; ++i) {
    if (r.source[i].rfind("relation x,y", 0) == 0) r.points(i, 1) = ya * gen(i).y() + yb;
  }
  *result = std::move(r);
  return Status::Ok();
}

}  // namespace headclone
