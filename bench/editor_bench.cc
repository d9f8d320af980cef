// editor_bench: how fast the operator editor's head follows an edit (issue #8: under 200 ms), on
// ../shared/data/bench/lps (renders of a real textured scan), as JSON on stdout.
//
// Each edit the issues name (a jaw point dragged, the chin line oversketched, a relief stroke on
// the cheek, a hair silhouette inflated over the top of the head, the stroke that crosses a cross
// sketch's first one on the cheek), a rerun of one contour's snakes
// and an undo is timed on its own, then the head
// rebuilt from the features (EditSession::BuildHead: 3D points, DFFD, the 512-pixel preview
// texture) is timed; each
// --repeat times (undone in between), medians reported, with the rebuild's stages. The window
// adds a frame at most (it takes a finished rebuild on its next frame). Saving (Finalize: the
// photos normalized again and the full-size texture) is timed too.
//
// Usage: editor_bench [--data DIR] [--repeat N]

#include <algorithm>
#include <cstdio>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_common.h"
#include "core/memory.h"
#include "editor/edit_session.h"

namespace headclone {
namespace {

using bench::Median;
using bench::Percentile;
using bench::TimeRun;

// The hair silhouette of the head the session built: an ellipse through the top of the head's
// front outline and its widest above the brows, 8 mm beyond, closed along the brows' row.
std::vector<Eigen::Vector2d> HairOutline(const EditSession& session, const GenericHead& head) {
  const PhotoHead& h = session.head();
  const Camera cam = PhotoCamera(h, View::kFront);
  const Eigen::MatrixXd P = HeadInPhotoFrame(h).V;
  const double brows = session.Position({head.FindPoint("brow_top_l"), View::kFront}).y();
  const std::vector<char> movable = SkinAndHairVertices(h.mesh);
  double top = 1e300, left = 1e300, right = -1e300;
  for (int v = 0; v < P.rows(); ++v) {
    const Eigen::Vector2d px = cam.Project(P.row(v).transpose());
    if (!movable[v] || px.y() > brows) continue;
    top = std::min(top, px.y()), left = std::min(left, px.x()), right = std::max(right, px.x());
  }
  const double grow = 8 * cam.pixels_per_unit / h.to_generic.scale;
  const double xc = 0.5 * (left + right), a = 0.5 * (right - left) + grow, b = brows - top + grow;
  std::vector<Eigen::Vector2d> s;
  for (int i = 0; i <= 200; ++i)
    s.emplace_back(xc + a * std::cos(M_PI * i / 200), brows - b * std::sin(M_PI * i / 200));
  for (int i = 1; i < 100; ++i) s.emplace_back(xc - a + 2 * a * i / 100, brows);
  return s;
}

// Times one edit `repeat` times (each followed by the head's rebuild, then undone): medians of
// the edit, the rebuild and its stages, the update's median and p90; each update onto `all`.
nlohmann::json TimeEdit(EditSession* session, const std::function<Status()>& edit, int repeat,
                        std::vector<double>* all, Status* st) {
  static const char* const kStages[] = {"points", "deform",    "texture",
                                        "relief", "inflation", "cross_sketch"};
  std::vector<double> edit_s, build_s, update_s;
  std::map<std::string, std::vector<double>> stage_s;
  for (int r = 0; r < repeat; ++r) {
    edit_s.push_back(TimeRun([&] { *st = edit(); }));
    if (!st->ok()) return {};
    PhotoHead built;
    build_s.push_back(TimeRun([&] { *st = session->BuildHead(session->state(), &built); }));
    if (!st->ok()) return {};
    for (const char* k : kStages)
      stage_s[k].push_back(built.seconds.count(k) ? built.seconds[k] : 0.0);
    all->push_back(edit_s.back() + build_s.back());
    update_s.push_back(all->back());
    session->SetHead(std::move(built), session->revision());
    session->Undo();
  }
  nlohmann::json stages;
  for (const char* k : kStages) stages[k] = Median(stage_s[k]);
  return {{"edit_seconds_median", Median(edit_s)},
          {"rebuild_seconds_median", Median(build_s)},
          {"rebuild_stage_seconds_median", stages},
          {"update_seconds_median", Median(edit_s) + Median(build_s)},
          {"update_seconds_p90", Percentile(update_s, 0.9)}};
}

// The two strokes of a cross sketch on the cheek at `c`: straight, `half` pixels either way,
// crossing at 70 degrees (a normal tilted toward the image's right).
std::vector<std::vector<Eigen::Vector2d>> CheekCross(const Eigen::Vector2d& c, double half) {
  std::vector<std::vector<Eigen::Vector2d>> out;
  for (const double sign : {1.0, -1.0}) {
    const Eigen::Vector2d d = Eigen::Vector2d(std::cos(0.61), sign * std::sin(0.61));
    out.emplace_back();
    for (int i = 0; i <= static_cast<int>(2 * half); ++i) out.back().push_back(c + (i - half) * d);
  }
  return out;
}

int Run(const std::string& data, int repeat) {
  GenericHead head;
  Image front, side;
  Status st = LoadGenericHead(DefaultGenericModelsFolder(), &head);
  if (st.ok()) st = ReadImage(data + "/bench/lps/front.png", &front);
  if (st.ok()) st = ReadImage(data + "/bench/lps/side.png", &side);
  std::unique_ptr<PhotoPipeline> pipeline;
  if (st.ok()) st = PhotoPipeline::Create(head, PhotoPipelineOptions(), &pipeline);
  std::unique_ptr<EditSession> session;
  const double open_s = TimeRun([&] {
    if (st.ok()) st = EditSession::Create(*pipeline, front, side, nullptr, {}, &session);
  });
  if (!st.ok()) return bench::Fail(st, 3);
  const Contour* outline = nullptr;
  for (const Contour& c : head.front.contours)
    if (c.name == "face_outline") outline = &c;
  const PointRef jaw{head.FindPoint("jaw_middle_l"), View::kFront};
  std::vector<Eigen::Vector2d> chin;
  for (int k = 8; k <= 10; ++k)
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector2d a =
          session->Position({head.FindPoint(outline->nodes[k]), View::kFront});
      const Eigen::Vector2d b =
          session->Position({head.FindPoint(outline->nodes[std::min(k + 1, 10)]), View::kFront});
      chin.push_back(a + (b - a) * i / 20.0 + Eigen::Vector2d(0, 8));
    }
  // A relief on the left cheek: a circle a quarter of the cheeks' distance across and a stroke
  // pulling out 2 mm through it (the head is rebuilt, then the relief applied).
  const Eigen::Vector2d cheek = session->Position({head.FindPoint("cheek_center_l"), View::kFront});
  const double radius =
      (cheek - session->Position({head.FindPoint("cheek_center_r"), View::kFront})).norm() / 4;
  std::vector<Eigen::Vector2d> circle;
  for (int i = 0; i < 72; ++i)
    circle.push_back(cheek +
                     radius * Eigen::Vector2d(std::cos(i * M_PI / 36), std::sin(i * M_PI / 36)));
  if (!(st = session->SetReliefRegion(View::kFront, circle)).ok()) return bench::Fail(st, 3);
  const std::vector<Eigen::Vector2d> pull = {cheek - Eigen::Vector2d(radius / 3, 0), cheek,
                                             cheek + Eigen::Vector2d(radius / 3, 0)};
  // A hair silhouette: the upper half of an ellipse 8 mm beyond the head's top and sides above
  // the brows, closed along the brows' row (as the operator draws round the hair).
  const std::vector<Eigen::Vector2d> hair = HairOutline(*session, head);
  const std::vector<std::pair<std::string, std::function<Status()>>> edits = {
      {"drag_jaw_point",
       [&] { return session->MovePoint(jaw, session->Position(jaw) + Eigen::Vector2d(12, -5)); }},
      {"oversketch_chin", [&] { return session->Oversketch(View::kFront, chin); }},
      {"rerun_snakes_nose", [&] { return session->RerunSnakes(View::kFront, "nose"); }},
      {"relief_stroke_cheek", [&] { return session->AddReliefStroke(pull, 2.0); }},
      {"inflate_hair", [&] { return session->AddInflation(View::kFront, hair); }},
  };
  nlohmann::json out;
  std::vector<double> all;
  for (const auto& [name, edit] : edits) {
    out["edits"][name] = TimeEdit(session.get(), edit, repeat, &all, &st);
    if (!st.ok()) return bench::Fail(st, 4, name);
  }
  // A cross sketch on the right cheek: its first stroke drawn (the head does not change until a
  // stroke crosses it), then the crossing stroke timed.
  const Eigen::Vector2d right = session->Position({head.FindPoint("cheek_center_r"), View::kFront});
  const auto cross = CheekCross(right, 2 * radius);
  if (!(st = session->AddCrossStroke(View::kFront, cross[0])).ok()) return bench::Fail(st, 4);
  out["edits"]["cross_sketch_cheek"] = TimeEdit(
      session.get(), [&] { return session->AddCrossStroke(View::kFront, cross[1]); }, repeat, &all,
      &st);
  if (!st.ok()) return bench::Fail(st, 4, "cross_sketch_cheek");
  session->Undo();
  std::vector<double> undo_s;
  for (int r = 0; r < repeat; ++r) {
    session->MovePoint(jaw, session->Position(jaw) + Eigen::Vector2d(6, 0));
    PhotoHead built;
    undo_s.push_back(TimeRun([&] {
      session->Undo();
      st = session->BuildHead(session->state(), &built);
    }));
  }
  PhotoHead full;
  const double save_s = TimeRun([&] { st = session->Finalize(session->state(), &full); });
  out["update_seconds_median"] = Median(all);
  out["update_seconds_max"] = all.empty() ? 0 : *std::max_element(all.begin(), all.end());
  out["undo_update_seconds_median"] = Median(undo_s);
  out["open_seconds"] = open_s;
  out["finalize_seconds"] = save_s;
  out["preview_texture_size"] = session->options().preview_texture_size;
  out["repeat"] = repeat;
  return bench::PrintJson(out);
}

}  // namespace
}  // namespace headclone

int main(int argc, char** argv) {
  using namespace headclone;
  UseOneRetainingHeap();  // as the CLI does
  std::string data = bench::DefaultDataFolder();
  int repeat = 5;
  return bench::RunBench(
      argc, argv, "Usage: editor_bench [--data DIR] [--repeat N]",
      {bench::TextOption("--data", &data), bench::IntOption("--repeat", &repeat, 1)},
      [&] { return Run(data, repeat); });
}
