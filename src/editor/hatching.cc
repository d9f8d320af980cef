#include "editor/hatching.h"

#include <algorithm>
#include <cmath>

namespace headclone {

Polyline2::Polyline2(std::vector<Eigen::Vector2d> points) : p(std::move(points)), s(p.size(), 0) {
  for (size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
}

Eigen::Vector2d Polyline2::At(double t) const {
  if (t <= 0 || p.size() < 2) return p.front();
  if (t >= length()) return p.back();
  const size_t i = std::upper_bound(s.begin(), s.end(), t) - s.begin();  // s[i-1] <= t < s[i]
  const double seg = s[i] - s[i - 1];
  return seg > 0 ? Eigen::Vector2d(p[i - 1] + (t - s[i - 1]) / seg * (p[i] - p[i - 1])) : p[i];
}

Eigen::Vector2d Polyline2::Tangent(double t, double half) const {
  const double h = std::min(half, 0.5 * length());
  const double a = std::clamp(t - h, 0.0, length() - 2 * h), b = a + 2 * h;
  const Eigen::Vector2d d = At(b) - At(a);
  return d.norm() > 0 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d(1, 0);
}

Eigen::Vector2d Polyline2::FittedTangent(double t, double h) const {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> q;
  for (size_t i = 0; i < p.size(); ++i)
    if (std::abs(s[i] - t) <= h) q.push_back(p[i]), mean += p[i];
  const Eigen::Vector2d along = Tangent(t, h);
  if (q.size() < 3) return along;
  mean /= static_cast<double>(q.size());
  double xx = 0, xy = 0, yy = 0;
  for (const auto& x : q) {
    const Eigen::Vector2d d = x - mean;
    xx += d.x() * d.x(), xy += d.x() * d.y(), yy += d.y() * d.y();
  }
  const double angle = 0.5 * std::atan2(2 * xy, xx - yy);  // the scatter's major axis
  const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
  return dir.dot(along) < 0 ? Eigen::Vector2d(-dir) : dir;
}

bool FirstCrossing(const Polyline2& a, const Polyline2& b, double* sa, double* sb) {
  for (size_t i = 0; i + 1 < a.p.size(); ++i) {
    const Eigen::Vector2d p = a.p[i], r = a.p[i + 1] - a.p[i];
    for (size_t j = 0; j + 1 < b.p.size(); ++j) {
      const Eigen::Vector2d q = b.p[j], e = b.p[j + 1] - b.p[j];
      const double den = r.x() * e.y() - r.y() * e.x();
      if (den == 0) continue;
      const Eigen::Vector2d w = q - p;
      const double t = (w.x() * e.y() - w.y() * e.x()) / den,
                   u = (w.x() * r.y() - w.y() * r.x()) / den;
      if (t < 0 || t >= 1 || u < 0 || u >= 1) continue;
      *sa = a.s[i] + t * (a.s[i + 1] - a.s[i]);
      *sb = b.s[j] + u * (b.s[j + 1] - b.s[j]);
      return true;
    }
  }
  return false;
}

namespace {

std::vector<Eigen::Vector2d> Resample(const Polyline2& a, int n) {
  std::vector<Eigen::Vector2d> out;
  for (int i = 0; i < n; ++i) out.push_back(a.At(a.length() * i / (n - 1)));
  return out;
}

// The directed Hausdorff distance from a + t to b.
double Directed(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b,
                const Eigen::Vector2d& t) {
  double worst = 0;
  for (const auto& x : a) {
    double best = 1e300;
    for (const auto& y : b) best = std::min(best, (x + t - y).squaredNorm());
    worst = std::max(worst, best);
  }
  return std::sqrt(worst);
}

// The signed turn (radians) from direction u to direction v.
double Turn(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return std::atan2(u.x() * v.y() - u.y() * v.x(), u.dot(v));
}

// The points of `line` appended with the extension of its end.
void ExtendEnd(const Polyline2& line, double length, std::vector<Eigen::Vector2d>* out) {
  const double L = line.length();
  const double k_mean = L > 8 ? Turn(line.Tangent(L - 8), line.Tangent(L)) / 8 : 0;
  const double k_last = L > 2 ? Turn(line.Tangent(L - 2), line.Tangent(L)) / 2 : 0;
  double k = std::abs(k_last) < std::abs(k_mean) ? k_last : k_mean;
  double heading = std::atan2(line.Tangent(L).y(), line.Tangent(L).x());
  Eigen::Vector2d q = line.p.back();
  for (int i = 0; i < static_cast<int>(std::ceil(length)); ++i) {
    heading += k;
    k *= 0.97;
    q += Eigen::Vector2d(std::cos(heading), std::sin(heading));
    out->push_back(q);
  }
}

Polyline2 Reversed(const Polyline2& a) {
  return Polyline2(std::vector<Eigen::Vector2d>(a.p.rbegin(), a.p.rend()));
}

// The part of `a` between arc lengths s0 and s1.
Polyline2 Trim(const Polyline2& a, double s0, double s1) {
  std::vector<Eigen::Vector2d> out{a.At(s0)};
  for (size_t i = 0; i < a.p.size(); ++i)
    if (a.s[i] > s0 && a.s[i] < s1) out.push_back(a.p[i]);
  out.push_back(a.At(s1));
  return Polyline2(std::move(out));
}

// `line` as a hatching line of the backbone `other`: where they cross, the line extended (and
// trimmed to its drawn part and the crossing) when it must be to reach it. False: it does not.
bool Meet(const Polyline2& line, const Polyline2& other, double extend_px, HatchLine* out) {
  double sa = 0, sb = 0;
  if (FirstCrossing(line, other, &sa, &sb)) {
    *out = {line, sb, sa};
    return true;
  }
  if (!(extend_px > 0)) return false;
  const Polyline2 e = ExtendStroke(line, extend_px);
  if (!FirstCrossing(e, other, &sa, &sb)) return false;
  const double start = e.length() - line.length() - std::ceil(extend_px);  // the drawn start
  const double s0 = std::min(sa, std::max(0.0, start)), s1 = std::max(sa, start + line.length());
  *out = {Trim(e, s0, s1), sb, sa - s0};
  return true;
}

// One side of a hatching line from its root: the headings of its one-pixel segments.
std::vector<double> Headings(const HatchLine& h, int direction) {
  std::vector<double> out;
  const double L = h.line.length();
  for (double t = h.root; direction > 0 ? t + 1 <= L : t - 1 >= 0; t += direction) {
    const Eigen::Vector2d d = h.line.At(t + direction) - h.line.At(t);
    double a = std::atan2(d.y(), d.x());
    if (!out.empty()) a = out.back() + Turn({std::cos(out.back()), std::sin(out.back())}, d);
    out.push_back(a);
  }
  return out;
}

// The structure of the full strokes so far: the backbones' crossing, each stroke's place.
void Assemble(const std::vector<Polyline2> full[2], const HatchingParams& params, Hatching* h) {
  h->group[0].clear(), h->group[1].clear();
  h->crossed = false;
  if (full[0].empty() || full[1].empty()) return;
  HatchLine b0, b1;
  double s0 = 0, s1 = 0;
  if (FirstCrossing(full[0][0], full[1][0], &s0, &s1)) {
    b0 = {full[0][0], s1, s0}, b1 = {full[1][0], s0, s1};
  } else {
    // Extend the first backbone to the second, then the second to it.
    if (!Meet(full[0][0], full[1][0], params.extend_px, &b0) &&
        !Meet(full[1][0], full[0][0], params.extend_px, &b1))
      return;
    if (b0.line.p.empty()) b0 = {full[0][0], b1.root, b1.at};
    if (b1.line.p.empty()) b1 = {full[1][0], b0.root, b0.at};
  }
  h->crossed = true;
  h->crossing = b0.line.At(b0.root);
  h->group[0].push_back(b0), h->group[1].push_back(b1);
  for (int g = 0; g < 2; ++g) {
    for (size_t k = 1; k < full[g].size(); ++k) {
      HatchLine l;
      if (Meet(full[g][k], h->group[1 - g][0].line, params.extend_px, &l))
        h->group[g].push_back(std::move(l));
    }
    std::sort(h->group[g].begin() + 1, h->group[g].end(),
              [](const HatchLine& a, const HatchLine& b) { return a.at < b.at; });
  }
}

// A correction stroke spliced into the rib of its group it redraws (6.3): the rib before it,
// the stroke, the rib after it.
Polyline2 Splice(const Hatching& h, int g, const Polyline2& stroke) {
  const std::vector<HatchLine> ribs = Ribs(h, g, 1.0);
  const Eigen::Vector2d mid = stroke.At(0.5 * stroke.length());
  const HatchLine* best = nullptr;
  double best_d = 1e300;
  for (const HatchLine& r : ribs)
    for (const auto& q : r.line.p)
      if ((q - mid).squaredNorm() < best_d) best_d = (q - mid).squaredNorm(), best = &r;
  if (!best) return stroke;
  auto nearest = [&](const Eigen::Vector2d& x) {
    size_t k = 0;
    for (size_t i = 1; i < best->line.p.size(); ++i)
      if ((best->line.p[i] - x).squaredNorm() < (best->line.p[k] - x).squaredNorm()) k = i;
    return k;
  };
  size_t i0 = nearest(stroke.p.front()), i1 = nearest(stroke.p.back());
  std::vector<Eigen::Vector2d> middle = stroke.p;
  if (i0 > i1) std::swap(i0, i1), std::reverse(middle.begin(), middle.end());
  std::vector<Eigen::Vector2d> out(best->line.p.begin(), best->line.p.begin() + i0);
  out.insert(out.end(), middle.begin(), middle.end());
  out.insert(out.end(), best->line.p.begin() + i1 + 1, best->line.p.end());
  return Polyline2(std::move(out));
}

// The group of a stroke that crosses none (5.2): its most similar stroke's, or the second group
// when the first is the only one and is not similar.
int SimilarGroup(const std::vector<Polyline2> full[2], const Polyline2& st,
                 const HatchingParams& params) {
  double best[2] = {1e300, 1e300};
  for (int g = 0; g < 2; ++g)
    for (const Polyline2& l : full[g]) best[g] = std::min(best[g], TranslatedHausdorff(st, l));
  if (full[1].empty()) return best[0] < params.similarity_ratio * st.length() ? 0 : 1;
  return best[0] <= best[1] ? 0 : 1;
}

}  // namespace

double TranslatedHausdorff(const Polyline2& a, const Polyline2& b) {
  const std::vector<Eigen::Vector2d> pa = Resample(a, 32), pb = Resample(b, 32);
  Eigen::Vector2d ca = Eigen::Vector2d::Zero(), cb = Eigen::Vector2d::Zero();
  for (int i = 0; i < 32; ++i) ca += pa[i] / 32, cb += pb[i] / 32;
  Eigen::Vector2d t = cb - ca;
  double d = Directed(pa, pb, t);
  for (double step = 0.125 * std::max(a.length(), b.length()); step > 0.25; step /= 2) {
    for (bool moved = true; moved;) {
      moved = false;
      for (const Eigen::Vector2d& dt : {Eigen::Vector2d(step, 0), Eigen::Vector2d(-step, 0),
                                        Eigen::Vector2d(0, step), Eigen::Vector2d(0, -step)}) {
        const double e = Directed(pa, pb, t + dt);
        if (e < d) d = e, t += dt, moved = true;
      }
    }
  }
  return d;
}

Polyline2 ExtendStroke(const Polyline2& stroke, double length) {
  if (stroke.p.size() < 2 || !(length > 0)) return stroke;
  std::vector<Eigen::Vector2d> head;
  ExtendEnd(Reversed(stroke), length, &head);
  std::vector<Eigen::Vector2d> out(head.rbegin(), head.rend());
  out.insert(out.end(), stroke.p.begin(), stroke.p.end());
  ExtendEnd(stroke, length, &out);
  return Polyline2(std::move(out));
}

Hatching BuildHatching(const std::vector<std::vector<Eigen::Vector2d>>& strokes,
                       const HatchingParams& params) {
  Hatching h;
  h.stroke_group.assign(strokes.size(), -1);
  h.correction.assign(strokes.size(), false);
  std::vector<Polyline2> full[2];  // each group's full hatching strokes, in drawing order
  for (size_t k = 0; k < strokes.size(); ++k) {
    Polyline2 st(strokes[k]);
    if (st.p.size() < 2 || st.length() < 1) continue;
    int g = -1;
    for (int gg = 0; gg < 2 && g < 0; ++gg)
      for (const Polyline2& l : full[gg]) {
        double sa = 0, sb = 0;
        if (FirstCrossing(st, l, &sa, &sb)) {
          g = 1 - gg;
          break;
        }
      }
    if (g < 0) g = full[0].empty() ? 0 : SimilarGroup(full, st, params);
    double mean = 0;
    for (const Polyline2& l : full[g]) mean += l.length() / full[g].size();
    h.stroke_group[k] = g;
    if (h.crossed && st.length() < params.correction_ratio * mean) {
      h.correction[k] = true;
      st = Splice(h, g, st);
    }
    full[g].push_back(std::move(st));
    Assemble(full, params, &h);
  }
  return h;
}

std::vector<HatchLine> Ribs(const Hatching& h, int g, double spacing) {
  std::vector<HatchLine> out;
  if (!h.crossed || !(spacing > 0)) return out;
  const Polyline2& other = h.group[1 - g][0].line;
  std::vector<const HatchLine*> refs;
  for (const HatchLine& l : h.group[g]) refs.push_back(&l);
  std::sort(refs.begin(), refs.end(),
            [](const HatchLine* a, const HatchLine* b) { return a->at < b->at; });
  std::vector<std::vector<double>> fwd, bwd;
  for (const HatchLine* r : refs) fwd.push_back(Headings(*r, 1)), bwd.push_back(Headings(*r, -1));
  // Headings of neighbouring strokes brought within half a turn of each other.
  auto align = [](std::vector<double>* a, const std::vector<double>& to) {
    if (a->empty() || to.empty()) return;
    const double k = std::round(((*a)[0] - to[0]) / (2 * M_PI)) * 2 * M_PI;
    for (double& x : *a) x -= k;
  };
  for (size_t k = 1; k < refs.size(); ++k) align(&fwd[k], fwd[k - 1]), align(&bwd[k], bwd[k - 1]);
  for (double a = 0; a <= other.length(); a += spacing) {
    size_t k = 0;
    while (k + 1 < refs.size() && refs[k + 1]->at <= a) ++k;
    const size_t k1 = std::min(k + 1, refs.size() - 1);
    const double t = k1 == k || a <= refs[k]->at
                         ? 0
                         : std::min(1.0, (a - refs[k]->at) / (refs[k1]->at - refs[k]->at));
    auto side = [&](const std::vector<std::vector<double>>& series) {
      const size_t n = std::min(series[k].size(), series[k1].size());
      std::vector<double> out(t == 0 ? series[k].size() : n);
      for (size_t i = 0; i < out.size(); ++i)
        out[i] = t == 0 ? series[k][i] : (1 - t) * series[k][i] + t * series[k1][i];
      return out;
    };
    const std::vector<double> f = side(fwd), b = side(bwd);
    std::vector<Eigen::Vector2d> p(b.size() + 1 + f.size());
    const size_t root = b.size();
    p[root] = other.At(a);
    for (size_t i = 0; i < b.size(); ++i)
      p[root - 1 - i] = p[root - i] + Eigen::Vector2d(std::cos(b[i]), std::sin(b[i]));
    for (size_t i = 0; i < f.size(); ++i)
      p[root + 1 + i] = p[root + i] + Eigen::Vector2d(std::cos(f[i]), std::sin(f[i]));
    out.push_back({Polyline2(std::move(p)), a, static_cast<double>(root)});
  }
  return out;
}

}  // namespace headclone
