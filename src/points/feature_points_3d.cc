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

// The side view shows one side; a point's side measurement may come from its mirror partner.
const FeatureObservation* SideObservation(const GenericHead& head,
                                          const std::vector<FeatureObservation>& obs, int i) {
  if (obs[i].in_side) return &obs[i];
  const int m = head.points[i].mirror.empty() ? -1 : head.FindPoint(head.points[i].mirror);
  return m >= 0 && obs[m].in_side ? &obs[m] : nullptr;
}

// The typical-face relation that carries the generic head's coordinates onto the measured ones:
// x = midline_x + width_scale * x_generic, z = depth_scale * z_generic + depth_offset.
struct Relation {
  double width_scale = 1, midline_x = 0;
  double depth_scale = 1, depth_offset = 0;
  bool side_used = false;  ///< the depth relation was fitted on the side view
};

// Midline and width relation from the front: x = midline + width_scale * x_generic.
Status FitWidthRelation(const GenericHead& head, const std::vector<FeatureObservation>& obs,
                        Relation* rel) {
  std::vector<double> gx, mx;
  for (int i = 0; i < static_cast<int>(obs.size()); ++i) {
    if (!obs[i].in_front) continue;
    gx.push_back(head.PointPosition(i).x());
    mx.push_back(obs[i].front.x());
  }
  double a = 1, b = 0;
  if (gx.size() < 6 || !FitLine(gx, mx, &a, &b) || a <= 0) {
    return Status::ProcessingError(
        "too few front feature points to relate the face to the generic head");
  }
  rel->width_scale = a;
  rel->midline_x = b;
  return Status::Ok();
}

// Depth relation: z = depth_scale * z_generic + depth_offset, fitted on points with a side value
// (with options.fit_depth_scale false, the slope is the width's and only the offset is fitted).
// Without a usable side view (fewer than 4 such points) the generic depth is scaled like the
// width, centred like the front, and side_used is false.
void FitDepthRelation(const GenericHead& head, const std::vector<FeatureObservation>& obs,
                      const FeaturePoints3dOptions& options, Relation* rel) {
  std::vector<double> gz, mz;
  for (int i = 0; i < static_cast<int>(obs.size()); ++i) {
    const FeatureObservation* s = SideObservation(head, obs, i);
    if (!s) continue;
    gz.push_back(head.PointPosition(i).z());
    mz.push_back(s->side.x());
  }
  const double a = rel->width_scale;
  double dz_a = a, dz_b = 0;
  rel->side_used = gz.size() >= 4;
  if (rel->side_used) {
    if (options.fit_depth_scale) {
      if (!FitLine(gz, mz, &dz_a, &dz_b)) rel->side_used = false;
    } else {
      double sum = 0;
      for (size_t k = 0; k < gz.size(); ++k) sum += mz[k] - a * gz[k];
      dz_b = sum / gz.size();
    }
  }
  if (!rel->side_used) {
    dz_a = a;
    dz_b = 0;
  }
  rel->depth_scale = dz_a;
  rel->depth_offset = dz_b;
}

// The face's own relief along the profile: where the profile stands out of the relation (a
// fuller mouth, a flatter brow), the face beside it does too, fading with the distance from the
// midline. Residuals of the midline points the side view measured, by height.
struct ProfileRelief {
  std::vector<std::pair<double, double>> by_height;  // (y, measured z - relation z)
  double midline_x = 0, sigma = 1;  // the fading's centre and Gaussian sigma (front frame)

  // The relief at height y for a point at x; 0 outside the measured heights.
  double At(double y, double x) const {
    if (by_height.size() < 3 || y < by_height.front().first || y > by_height.back().first)
      return 0.0;
    size_t k = 1;
    while (k + 1 < by_height.size() && by_height[k].first < y) ++k;
    const auto& [y0, r0] = by_height[k - 1];
    const auto& [y1, r1] = by_height[k];
    const double t = y1 > y0 ? (y - y0) / (y1 - y0) : 0.5;
    const double w = std::exp(-0.5 * std::pow((x - midline_x) / sigma, 2));
    return w * ((1 - t) * r0 + t * r1);
  }
};

// The relief measured on the face's profile (generic z at least `face_z_min`: not the skull's);
// empty without a side view or with options.profile_relief_mm 0.
ProfileRelief MeasureProfileRelief(const GenericHead& head,
                                   const std::vector<FeatureObservation>& obs,
                                   const FeaturePoints3dOptions& options, const Relation& rel,
                                   double face_z_min) {
  ProfileRelief relief;
  relief.midline_x = rel.midline_x;
  relief.sigma = rel.width_scale * options.profile_relief_mm;
  if (!(rel.side_used && options.profile_relief_mm > 0)) return relief;
  for (int i = 0; i < static_cast<int>(obs.size()); ++i) {
    if (!head.points[i].mirror.empty() || !obs[i].in_side) continue;
    const Eigen::Vector3d g = head.PointPosition(i);
    if (g.z() < face_z_min) continue;  // the face's profile, not the skull's
    relief.by_height.emplace_back(obs[i].side.y(),
                                  obs[i].side.x() - (rel.depth_scale * g.z() + rel.depth_offset));
  }
  std::sort(relief.by_height.begin(), relief.by_height.end());
  return relief;
}

// Point i by the rules (feature_points_3d.h), and in `source` how its coordinates were obtained.
// A point seen by neither view gets y = 0 here (FitUnseenHeights sets it).
Eigen::Vector3d PlacePoint(const GenericHead& head, const std::vector<FeatureObservation>& obs,
                           int i, const Relation& rel, const ProfileRelief& relief,
                           double face_z_min, std::string* source) {
  const FeaturePoint& p = head.points[i];
  const FeatureObservation* s = SideObservation(head, obs, i);
  const bool midline = p.mirror.empty(), ear = p.group == "ears";
  const Eigen::Vector3d g = head.PointPosition(i);
  Eigen::Vector3d q;
  std::string src;
  if (obs[i].in_front) {
    q.x() = midline ? rel.midline_x : obs[i].front.x();
    q.y() = obs[i].front.y();
    src = "front x,y";
  } else if (s) {
    q.x() = midline ? rel.midline_x : rel.midline_x + rel.width_scale * g.x();
    q.y() = s->side.y();
    src = midline ? "side y, midline x" : "side y, relation x";
  } else {
    // Seen by neither view: the generic position carried by the relations (y is set later).
    q.x() = rel.midline_x + rel.width_scale * g.x();
    q.y() = 0;
    src = "relation x,y";
  }
  if (s && rel.side_used) {
    q.z() = s->side.x();
    if (ear) q.y() = s->side.y();  // the ears: y from the side (paper 2.3)
    src += s == &obs[i] ? ", side z" : ", side z of mirror";
    if (ear) src += ", side y";
  } else {
    q.z() = rel.depth_scale * g.z() + rel.depth_offset;
    if (g.z() > face_z_min) q.z() += relief.At(q.y(), q.x());
    src += ", relation z";
  }
  *source = std::move(src);
  return q;
}

// Points seen by neither view need y consistent with the rest: y = a_y * y_generic + b_y, fitted
// on the front points (the width's slope and 0 when that fit fails).
void FitUnseenHeights(const GenericHead& head, const std::vector<FeatureObservation>& obs,
                      double width_scale, FeaturePoints3dResult* r) {
  std::vector<double> gy, my;
  for (int i = 0; i < static_cast<int>(obs.size()); ++i) {
    if (obs[i].in_front) {
      gy.push_back(head.PointPosition(i).y());
      my.push_back(obs[i].front.y());
    }
  }
  double ya = width_scale, yb = 0;
  FitLine(gy, my, &ya, &yb);
  for (int i = 0; i < static_cast<int>(obs.size()); ++i) {
    if (r->source[i].rfind("relation x,y", 0) == 0)
      r->points(i, 1) = ya * head.PointPosition(i).y() + yb;
  }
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
  Relation rel;
  Status s = FitWidthRelation(head, obs, &rel);
  if (!s.ok()) return s;
  FitDepthRelation(head, obs, options, &rel);
  FeaturePoints3dResult r;
  r.width_scale = rel.width_scale;
  r.midline_x = rel.midline_x;
  r.depth_scale = rel.depth_scale;
  r.side_used = rel.side_used;
  if (!r.side_used)
    r.warnings.push_back("no usable side view: every z comes from the typical-face relation");
  // The face (as opposed to the skull) is what lies less than 60 generic mm behind the nose tip.
  const double face_z_min = head.PointPosition(head.FindPoint("nose_tip")).z() - 60;
  const ProfileRelief relief = MeasureProfileRelief(head, obs, options, rel, face_z_min);
  r.points = Eigen::MatrixXd::Zero(n, 3);
  r.source.assign(n, "");
  for (int i = 0; i < n; ++i)
    r.points.row(i) = PlacePoint(head, obs, i, rel, relief, face_z_min, &r.source[i]).transpose();
  FitUnseenHeights(head, obs, rel.width_scale, &r);
  *result = std::move(r);
  return Status::Ok();
}

}  // namespace headclone
