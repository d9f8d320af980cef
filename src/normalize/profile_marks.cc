// Marks of the profile from the extrema of the side silhouette's front edge, named by the front
// landmarks they pair with.
#include <algorithm>
#include <cmath>

#include "normalize/normalize_steps.h"

namespace headclone::normalize {

// The front landmark rows that pair with profile marks (iBUG numbering).
std::vector<std::pair<std::string, double>> FrontRowsOfMarks(const FrontMeasurements& f) {
  const auto& L = f.landmarks;
  return {{"top", f.top_row + 0.5}, {"nasion", L[27].y()},
          {"nose_tip", L[30].y()},  {"subnasale", L[33].y()},
          {"upper_lip", L[51].y()}, {"stomion", 0.5 * (L[62].y() + L[66].y())},
          {"lower_lip", L[57].y()}, {"chin", L[8].y()}};
}

namespace {

// The nose tip: the most protruding row (smallest front-edge column) of the middle half of the
// head, within the profile cascade's face rows when it found one (-1: none).
int NoseTipRow(const SideSilhouette& s, const Eigen::Vector4i& face_box) {
  const std::vector<int>& e = s.left;
  const int top = s.top, last = s.last, hh = last - top;
  int nose = -1, from = top + hh / 4, to = top + 3 * hh / 4;
  if (face_box[3] > 0) {  // the profile cascade's face: the nose tip is within its rows
    from = std::max(from, face_box[1]);
    to = std::min(to, face_box[1] + face_box[3]);
    if (to - from < hh / 10) from = top + hh / 4, to = top + 3 * hh / 4;
  }
  for (int y = from; y < to; ++y)
    if (e[y] >= 0 && (nose < 0 || e[y] < e[nose])) nose = y;
  return nose;
}

// The front edge smoothed over about 1/150 of the head height (rows without subject repeat the
// previous value); indexed like the edge, set from the top row to the last.
std::vector<double> SmoothedEdge(const SideSilhouette& s) {
  const std::vector<int>& e = s.left;
  const int top = s.top, last = s.last, hh = last - top;
  const int w = std::max(1, hh / 150);
  std::vector<double> sm(e.size(), 0);
  for (int y = top; y <= last; ++y) {
    double sum = 0;
    int n = 0;
    for (int d = -w; d <= w; ++d) {
      const int q = std::clamp(y + d, top, last);
      if (e[q] >= 0) sum += e[q], ++n;
    }
    sm[y] = n ? sum / n : (y > top ? sm[y - 1] : 0);
  }
  return sm;
}

struct Extremum {
  int row;
  bool concave;
};

// Zigzag extrema of `sm` with prominence `delta` from row `from` (a minimum: the nose tip) in
// steps of `step` up to `to`, alternating: after a minimum comes a concave maximum.
std::vector<Extremum> Zigzag(const std::vector<double>& sm, double delta, int from, int to,
                             int step) {
  std::vector<Extremum> out;
  bool want_max = true;  // after the nose tip (a minimum) comes a concave maximum
  int cand = from;
  for (int y = from + step; y != to; y += step) {
    if (want_max) {
      if (sm[y] > sm[cand])
        cand = y;
      else if (sm[y] < sm[cand] - delta)
        out.push_back({cand, true}), want_max = false, cand = y;
    } else {
      if (sm[y] < sm[cand])
        cand = y;
      else if (sm[y] > sm[cand] + delta)
        out.push_back({cand, false}), want_max = true, cand = y;
    }
  }
  return out;
}

// The chin's lower edge: below the most protruding chin row (searched from the lower lip's row
// `from`, past the nose tip, to `to`) the profile recedes toward the neck (the median edge
// column of the lowest tenth of the head); the edge is the row where it has gone half way
// (-1: none).
int ChinLowerEdgeRow(const SideSilhouette& s, int nose, int from, int to) {
  const std::vector<int>& e = s.left;
  const int top = s.top, last = s.last, hh = last - top;
  std::vector<int> neck_rows;
  for (int y = top + static_cast<int>(0.9 * hh); y <= last; ++y)
    if (e[y] >= 0) neck_rows.push_back(e[y]);
  if (neck_rows.empty()) return -1;
  std::nth_element(neck_rows.begin(), neck_rows.begin() + neck_rows.size() / 2, neck_rows.end());
  const int neck = neck_rows[neck_rows.size() / 2];
  int pogonion = -1;
  for (int y = std::max(from, nose + 1); y < to; ++y)
    if (e[y] >= 0 && (pogonion < 0 || e[y] <= e[pogonion])) pogonion = y;
  if (pogonion < 0) return -1;
  const double half = 0.5 * (e[pogonion] + neck);
  int chin = pogonion;
  while (chin < last && e[chin] >= 0 && e[chin] < half) ++chin;
  return chin < last ? chin : -1;
}

}  // namespace

// Profile marks from the front edge of the side silhouette (nose toward image left: a smaller
// edge column is further forward). The nose tip is the most protruding row of the middle of the
// head; the alternating extrema of the smoothed edge (prominence over about 1 mm) around it are
// the concave nasion, subnasale and stomion and the convex lips; each is named by the front
// landmark it lies nearest to once the heights are roughly matched by the top of the head and the
// nose tip. The chin's lower edge is where the profile below the chin has receded half way to
// the neck.
bool FindProfileMarks(const SideSilhouette& s, const FrontMeasurements& front,
                      const Eigen::Vector4i& face_box,
                      std::map<std::string, Eigen::Vector2d>* marks) {
  marks->clear();
  const std::vector<int>& e = s.left;
  const int top = s.top, last = s.last, hh = last - top;
  const int nose = NoseTipRow(s, face_box);
  if (nose < 0) return false;
  auto put = [&](const char* name, double row) {
    const int y = std::clamp(static_cast<int>(row), 0, static_cast<int>(e.size()) - 1);
    if (e[y] >= 0) (*marks)[name] = {e[y] + 0.5, row};
  };
  (*marks)["top"] = {0.5 * (s.left[top] + s.right[top]) + 0.5, top + 0.5};
  put("nose_tip", nose + 0.5);
  // Rough heights: front rows from the top of the head and the nose tip.
  const auto& rows = front.mark_rows;
  const double ft = rows[0].second, fn = rows[2].second;
  if (fn - ft < 10) return false;
  const double k0 = (fn - ft) / (nose - top);
  auto side_row = [&](double front_row) { return top + 0.5 + (front_row - ft) / k0; };
  const std::vector<double> sm = SmoothedEdge(s);
  // Zigzag extrema with prominence delta, from the nose tip down to the neck and up to the brow.
  const double delta = std::max(1.5, 0.004 * hh);
  const int down_end = std::min(last, static_cast<int>(side_row(rows[7].second) + 0.05 * hh));
  const int up_end = std::max(top, static_cast<int>(side_row(rows[1].second) - 0.08 * hh));
  std::vector<Extremum> ext = Zigzag(sm, delta, nose, down_end, 1);
  for (const Extremum& x : Zigzag(sm, delta, nose, up_end, -1)) ext.push_back(x);
  // Name each mark by the nearest extremum of its kind within 3% of the head height.
  const std::pair<const char*, bool> kinds[] = {{"nasion", true},
                                                {"subnasale", true},
                                                {"upper_lip", false},
                                                {"stomion", true},
                                                {"lower_lip", false}};
  for (const auto& [name, concave] : kinds) {
    double want = 0;
    for (const auto& [n, row] : rows)
      if (n == name) want = side_row(row);
    int best = -1;
    for (const Extremum& x : ext) {
      if (x.concave != concave || std::abs(x.row + 0.5 - want) > 0.03 * hh) continue;
      if (best < 0 || std::abs(x.row - want) < std::abs(best - want)) best = x.row;
    }
    if (best >= 0) put(name, best + 0.5);
  }
  const int from = static_cast<int>(side_row(rows[6].second));  // the lower lip's height
  const int to = std::min(last, static_cast<int>(side_row(rows[7].second) + 0.04 * hh));
  if (const int chin = ChinLowerEdgeRow(s, nose, from, to); chin >= 0) put("chin", chin + 0.5);
  return true;
}

}  // namespace headclone::normalize
