// The inflation tool in the editor, through the same pointer path as the other edits: a hair
// silhouette drawn over the top of the head in the front photo, a profile curve, undo, pins, the
// replay of edits.json and an expression on the inflated head; and the real window under Xvfb.
#include <gtest/gtest.h>

#include <filesystem>

#include "animation/mpa_rig.h"
#include "editor/editor_window.h"
#include "editor/edits_file.h"
#include "editor_fixture.h"

namespace headclone {
namespace {

/// The skin and hair of a head in a view: its vertices' pixels and the bounding box of them.
struct Projected {
  std::vector<Eigen::Vector2d> px;  // every vertex
  std::vector<char> movable;
  Eigen::Vector2d lo, hi;  // over skin and hair
  double px_per_mm = 1;
};

Projected Project(const PhotoHead& head, View view) {
  Projected p;
  const Camera cam = PhotoCamera(head, view);
  p.px_per_mm = cam.pixels_per_unit / head.to_generic.scale;
  const Eigen::MatrixXd P = HeadInPhotoFrame(head).V;
  p.movable = SkinAndHairVertices(head.mesh);
  p.lo = Eigen::Vector2d::Constant(1e300), p.hi = -p.lo;
  for (int v = 0; v < P.rows(); ++v) {
    p.px.push_back(cam.Project(P.row(v).transpose()));
    if (p.movable[v]) p.lo = p.lo.cwiseMin(p.px.back()), p.hi = p.hi.cwiseMax(p.px.back());
  }
  return p;
}

/// A hair silhouette over the top of the head, `grow_mm` beyond it: the upper half of an ellipse
/// through the head's top and its widest above the row `yc` (above the ears), closed along that
/// row, sampled a pixel apart as a hand draws it.
std::vector<Eigen::Vector2d> HairSilhouette(const Projected& p, double grow_mm, double* yc) {
  const double xc = 0.5 * (p.lo.x() + p.hi.x());
  *yc = p.lo.y() + 0.28 * (p.hi.y() - p.lo.y());
  double half = 0;
  for (size_t v = 0; v < p.px.size(); ++v)
    if (p.movable[v] && p.px[v].y() < *yc) half = std::max(half, std::abs(p.px[v].x() - xc));
  const double a = half + grow_mm * p.px_per_mm, b = *yc - p.lo.y() + grow_mm * p.px_per_mm;
  std::vector<Eigen::Vector2d> s;
  for (int i = 0; i <= 400; ++i)
    s.emplace_back(xc + a * std::cos(M_PI * i / 400), *yc - b * std::sin(M_PI * i / 400));
  for (int i = 1; i < 200; ++i) s.emplace_back(xc - a + 2 * a * i / 200, *yc);
  return s;
}

class InflationEditor : public Editor {
 protected:
  /// Draws a stroke through the pointer, with the tool as it is.
  Status Draw(View view, const std::vector<Eigen::Vector2d>& stroke) {
    session_->PointerDown(view, stroke.front());
    for (size_t i = 1; i < stroke.size(); ++i) session_->PointerMove(stroke[i]);
    return session_->PointerUp(stroke.back());
  }
  /// The outline in `view` follows the last silhouette over the cap (above row `yc`): no vertex
  /// beyond it, the vertices that made the outline before (their normals in the image plane, on
  /// the middle surface) on the drawn border, within 2.5 mm (most within 1 mm), the top reached.
  void ExpectOutlineOnSilhouette(const PhotoHead& before, View view, double yc) {
    const Projected p = Project(before, view), q = Project(session_->head(), view);
    const InflationShape& shape = session_->inflations().back().shape;
    const std::vector<Eigen::Vector2d>& drawn = shape.silhouette;
    InflationField field;
    const Camera cam = MeshFrameCamera(before, view);
    ASSERT_TRUE(
        InflationField::Create(shape, before.mesh.V, before.mesh.F, cam, InflationOptions(), &field)
            .ok());
    const Eigen::MatrixXd N = ComputeVertexNormals(before.mesh.V, before.mesh.F);
    const Eigen::Vector3d toward = cam.rotation.row(2).transpose();
    int rim = 0;
    for (size_t v = 0; v < q.px.size(); ++v) {
      if (!q.movable[v] || p.px[v].y() > yc - 20) continue;
      const double d = DistanceToOutline(drawn, q.px[v]);
      if (!InsidePolygon(drawn, q.px[v])) {
        EXPECT_LT(d, 2.0) << v;
      }
      const Eigen::Vector3d x = before.mesh.V.row(v).transpose();
      if (std::abs(N.row(v).dot(toward)) < 0.1 &&
          std::abs(field.Middle(p.px[v]) - cam.Depth(x)) < 2) {
        EXPECT_LT(d, 2.5 * cam.pixels_per_unit) << v;
        ++rim;
      }
    }
    EXPECT_GT(rim, 10);
    Eigen::Vector2d dlo = drawn[0];
    for (const auto& d : drawn) dlo = dlo.cwiseMin(d);
    EXPECT_NEAR(q.lo.y(), dlo.y(), 3.0) << "the top";
  }
  /// A quarter of the profile 1 - s^4 (flat on top), from the border to the middle, 100 pixels.
  static std::vector<Eigen::Vector2d> FlatProfileSketch() {
    std::vector<Eigen::Vector2d> s;
    for (int i = 0; i <= 100; ++i) {
      const double t = 1 - i / 100.0;
      s.emplace_back(600 - 100 * (1 - t), 400 - 100 * (1 - std::pow(t, 4)));
    }
    return s;
  }
};

TEST_F(InflationEditor, AHairSilhouetteMovesTheHeadsOutlineOntoItAndUndoRestoresItBitForBit) {
  const PhotoHead before = session_->head();
  const Projected p = Project(before, View::kFront);
  double yc = 0;
  const std::vector<Eigen::Vector2d> hair = HairSilhouette(p, 10, &yc);
  session_->SetTool(EditorTool::kInflation);
  const int revision = session_->revision();
  const Status s = Draw(View::kFront, hair);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(session_->revision(), revision + 1);
  ASSERT_EQ(session_->inflations().size(), 1u);
  EXPECT_TRUE(session_->inflations()[0].shape.profile.points.empty()) << "round by default";
  ASSERT_TRUE(session_->Rebuild().ok());
  const PhotoHead& after = session_->head();
  const Projected q = Project(after, View::kFront);
  ExpectOutlineOnSilhouette(before, View::kFront, yc);
  // The face, well below the cap, does not move.
  const double mm_per_px =
      before.to_generic.scale / PhotoCamera(before, View::kFront).pixels_per_unit;
  int moved = 0;
  for (int v = 0; v < before.mesh.V.rows(); ++v) {
    if (p.px[v].y() > yc + 70 / mm_per_px) {
      EXPECT_TRUE(after.mesh.V.row(v) == before.mesh.V.row(v)) << v;
    }
    moved += after.mesh.V.row(v) != before.mesh.V.row(v);
  }
  EXPECT_GT(moved, 100);
  // Undo: the head as before, bit for bit; redo: as inflated.
  const Eigen::MatrixXd inflated = after.mesh.V;
  ASSERT_TRUE(session_->Undo());
  EXPECT_TRUE(session_->inflations().empty());
  ASSERT_TRUE(session_->Rebuild().ok());
  EXPECT_TRUE(session_->head().mesh.V == before.mesh.V);
  ASSERT_TRUE(session_->Redo());
  ASSERT_TRUE(session_->Rebuild().ok());
  EXPECT_TRUE(session_->head().mesh.V == inflated);
}

TEST_F(InflationEditor, InTheSidePhotoTheProfilesOutlineFollowsTheSilhouette) {
  // The hair's volume behind and above the head, drawn on the profile photo.
  const PhotoHead before = session_->head();
  const Projected p = Project(before, View::kSide);
  double yc = 0;
  session_->SetTool(EditorTool::kInflation);
  ASSERT_TRUE(Draw(View::kSide, HairSilhouette(p, 10, &yc)).ok());
  EXPECT_EQ(session_->inflations()[0].view, View::kSide);
  ASSERT_TRUE(session_->Rebuild().ok());
  ExpectOutlineOnSilhouette(before, View::kSide, yc);
}

TEST_F(InflationEditor, AProfileCurveReshapesTheLastInflationGloballyOrLocally) {
  const Projected p = Project(session_->head(), View::kFront);
  double yc = 0;
  session_->SetTool(EditorTool::kInflation);
  // A profile before any silhouette is refused.
  session_->SetInflationNext(InflationStroke::kProfile);
  EXPECT_FALSE(Draw(View::kFront, FlatProfileSketch()).ok());
  session_->SetInflationNext(InflationStroke::kSilhouette);
  ASSERT_TRUE(Draw(View::kFront, HairSilhouette(p, 10, &yc)).ok());
  ASSERT_TRUE(session_->Rebuild().ok());
  const Eigen::MatrixXd round = session_->head().mesh.V;
  // The global edit: P (the next stroke is the profile curve), then the curve.
  session_->SetInflationNext(InflationStroke::kProfile);
  ASSERT_TRUE(Draw(View::kFront, FlatProfileSketch()).ok());
  EXPECT_EQ(session_->inflation_next(), InflationStroke::kSilhouette);
  ASSERT_EQ(session_->inflations().size(), 1u);
  const InflationProfile& profile = session_->inflations()[0].shape.profile;
  ASSERT_EQ(profile.points.size(), 33u);
  for (const double s : {0.0, 0.5, 0.75}) EXPECT_NEAR(profile.At(s), 1 - std::pow(s, 4), 0.02);
  ASSERT_TRUE(session_->Rebuild().ok());
  const Eigen::MatrixXd flat = session_->head().mesh.V;
  // The profile shapes the head: another head than the round one.
  EXPECT_FALSE(flat == round);
  // A local edit: L, a region over the left of the cap, then its curve.
  session_->SetInflationNext(InflationStroke::kLocalRegion);
  const double xl = p.lo.x() + 0.25 * (p.hi.x() - p.lo.x());
  const std::vector<Eigen::Vector2d> region = {{p.lo.x() - 40, p.lo.y() - 40},
                                               {xl, p.lo.y() - 40},
                                               {xl, yc},
                                               {p.lo.x() - 40, yc},
                                               {p.lo.x() - 40, p.lo.y() - 40}};
  std::vector<Eigen::Vector2d> drawn;
  for (size_t k = 0; k + 1 < region.size(); ++k)
    for (int i = 0; i < 50; ++i)
      drawn.push_back(region[k] + (region[k + 1] - region[k]) * i / 50.0);
  ASSERT_TRUE(Draw(View::kFront, drawn).ok());
  EXPECT_EQ(session_->inflation_next(), InflationStroke::kProfile);
  EXPECT_FALSE(session_->local_region().empty());
  const int revision = session_->revision();
  std::vector<Eigen::Vector2d> quarter;  // the round one, drawn
  for (int i = 0; i <= 100; ++i)
    quarter.emplace_back(600 - i, 400 - std::sqrt(1 - std::pow(1 - i / 100.0, 2)) * 100);
  ASSERT_TRUE(Draw(View::kFront, quarter).ok());
  EXPECT_EQ(session_->revision(), revision + 1);
  ASSERT_EQ(session_->inflations()[0].shape.local.size(), 1u);
  ASSERT_TRUE(session_->Rebuild().ok());
  const Eigen::MatrixXd local = session_->head().mesh.V;
  // Only the left of the cap changed: the right of the head is as with the global edit.
  int changed = 0;
  for (int v = 0; v < local.rows(); ++v) {
    if (p.px[v].x() > xl + 60) {
      EXPECT_TRUE(local.row(v) == flat.row(v)) << v;
    }
    changed += local.row(v) != flat.row(v);
  }
  EXPECT_GT(changed, 10);
  // Undo takes the local edit, then the global one, away, bit for bit.
  ASSERT_TRUE(session_->Undo());
  ASSERT_TRUE(session_->Rebuild().ok());
  EXPECT_TRUE(session_->head().mesh.V == flat);
  ASSERT_TRUE(session_->Undo());
  ASSERT_TRUE(session_->Rebuild().ok());
  EXPECT_TRUE(session_->head().mesh.V == round);
}

TEST_F(InflationEditor, AnInflationHoldsPinsReplaysBitForBitAndTheExpressionsMoveTheHead) {
  const Projected p = Project(session_->head(), View::kFront);
  // A pin on the head's outline, under the cap.
  const PointRef pin{Id("hair_silhouette_2_l"), View::kFront};
  ASSERT_GE(pin.point, 0);
  ASSERT_TRUE(session_->Placed(pin));
  ASSERT_TRUE(session_->SetAnchored(pin, true).ok());
  ASSERT_TRUE(session_->Rebuild().ok());
  const Eigen::MatrixXd before = session_->head().mesh.V;
  double yc = 0;
  const std::vector<Eigen::Vector2d> hair = HairSilhouette(p, 12, &yc);
  session_->SetTool(EditorTool::kInflation);
  ASSERT_TRUE(Draw(View::kFront, hair).ok());
  ASSERT_TRUE(session_->Rebuild().ok());
  const Eigen::MatrixXd& V = session_->head().mesh.V;
  const int vertex = head_->points[pin.point].vertex;
  EXPECT_TRUE(V.row(vertex) == before.row(vertex)) << "the pinned point moved";
  EXPECT_GT((V - before).rowwise().norm().maxCoeff(), 5.0) << "nothing was inflated";
  // edits.json and `photos --features --edits`: the saved head, bit for bit.
  PhotoHead saved;
  ASSERT_TRUE(session_->Finalize(session_->state(), &saved).ok());
  testing::TempDir dir;
  ASSERT_TRUE(WriteEditsJson(dir.path("edits.json"), session_->state().edits).ok());
  SurfaceEdits read;
  ASSERT_TRUE(ReadEditsJson(dir.path("edits.json"), &read).ok());
  EXPECT_TRUE(read == session_->state().edits);
  DetectedFeatures rounded = session_->features();
  RoundFeaturePixels(&rounded);
  PhotoHead replayed;
  ASSERT_TRUE(pipeline_->RunWithFeatures(photos_->front, photos_->side, rounded, &replayed).ok());
  const Eigen::MatrixXd plain = replayed.mesh.V;
  ASSERT_TRUE(ApplySurfaceEdits(*head_, read, InflationOptions(), ReliefOptions(),
                                CrossSketchOptions(), &replayed)
                  .ok());
  EXPECT_TRUE(replayed.mesh.V == saved.mesh.V);
  EXPECT_FALSE(plain == saved.mesh.V);
  // A bad profile is refused with the file's name.
  testing::WriteText(dir.path("bad.json"),
                     R"({"inflations": [{"view": "front", "silhouette": [[0, 0], [9, 0], [9, 9]],
                         "profile": [[0, 1], [1, 0.5]], "local": []}], "reliefs": []})");
  const Status bad = ReadEditsJson(dir.path("bad.json"), &read);
  EXPECT_EQ(bad.code(), StatusCode::kInputError);
  EXPECT_NE(bad.message().find("bad.json: inflation 1"), std::string::npos) << bad.message();
  // The expression rig on the inflated head: an action moves its region of the edited surface.
  ExpectAnExpressionMovesTheHead({"raise_l_o_eyebrow", "raise_b_midlip", "open_jaw"});
}

// The real window: G, a hair silhouette drawn over the front photo, a save; the saved head is
// what `photos --features --edits` makes, and the silhouette is drawn on the photo.
TEST_F(InflationEditor, TheWindowInflatesAndSavesWhatThePhotoPathReplays) {
  if (!HaveXvfb()) GTEST_SKIP() << "no xvfb-run";
  testing::TempDir dir;
  ASSERT_TRUE(WriteImage(dir.path("front.png"), photos_->front).ok());
  ASSERT_TRUE(WriteImage(dir.path("side.png"), photos_->side).ok());
  const int W = 1500, H = 640;
  const NormalizedPhotos& ph = session_->head().photos;
  const EditorLayout layout =
      MakeEditorLayout(W, H, ph.front.width, ph.front.height, ph.side.width, ph.side.height);
  auto screen = [&](const Eigen::Vector2d& px) { return layout.ToScreen(View::kFront, px); };
  const Projected p = Project(session_->head(), View::kFront);
  double yc = 0;
  const std::vector<Eigen::Vector2d> hair = HairSilhouette(p, 10, &yc);
  nlohmann::json script = nlohmann::json::array();
  int frame = 3;
  script.push_back({{"frame", frame++}, {"key", "G"}});
  auto mouse = [&](const Eigen::Vector2d& q) {
    script.push_back({{"frame", frame++}, {"mouse", {q.x(), q.y()}}});
  };
  mouse(screen(hair.front()));
  script.push_back({{"frame", frame++}, {"press", "left"}});
  for (size_t i = 8; i < hair.size(); i += 8) mouse(screen(hair[i]));
  mouse(screen(hair.front()));
  script.push_back({{"frame", frame++}, {"release", "left"}});
  frame += 5;
  script.push_back({{"frame", frame++}, {"key", "S"}, {"ctrl", true}});
  testing::WriteText(dir.path("script.json"), script.dump());
  const std::string common =
      " --front " + dir.path("front.png") + " --side " + dir.path("side.png");
  const WindowRun r =
      RunJson("--json edit" + common + " --out " + dir.path("edited") + " --script " +
                  dir.path("script.json") + " --frames " + std::to_string(frame + 10) +
                  " --width " + std::to_string(W) + " --height " + std::to_string(H) +
                  " --no-vsync --screenshot " + dir.path("shot.png"),
              true);
  ASSERT_EQ(r.code, 0) << r.summary.dump();
  EXPECT_EQ(r.summary["saves"].get<int>(), 1) << r.summary.dump();
  SurfaceEdits edits;
  ASSERT_TRUE(ReadEditsJson(dir.path("edited/edits.json"), &edits).ok());
  ASSERT_EQ(edits.inflations.size(), 1u);
  EXPECT_TRUE(edits.reliefs.empty());
  const WindowRun again =
      RunJson("--json photos" + common + " --features " + dir.path("edited/features.json") +
              " --edits " + dir.path("edited/edits.json") + " --out " + dir.path("again"));
  ASSERT_EQ(again.code, 0);
  for (const char* f : {"head.glb", "head.wrl", "head.obj", "edits.json"})
    EXPECT_TRUE(testing::ReadText(dir.path(std::string("edited/") + f)) ==
                testing::ReadText(dir.path(std::string("again/") + f)))
        << f;
  const WindowRun plain = RunJson("--json photos" + common + " --features " +
                                  dir.path("edited/features.json") + " --out " + dir.path("plain"));
  ASSERT_EQ(plain.code, 0);
  EXPECT_FALSE(testing::ReadText(dir.path("edited/head.obj")) ==
               testing::ReadText(dir.path("plain/head.obj")));
  // The screenshot: the silhouette (cyan) over the photo at the cap's top.
  Image shot;
  ASSERT_TRUE(ReadImage(dir.path("shot.png"), &shot).ok());
  ASSERT_EQ(shot.width, W);
  Eigen::Vector2d top = edits.inflations[0].shape.silhouette[0];
  for (const auto& q : edits.inflations[0].shape.silhouette)
    if (q.y() < top.y()) top = q;
  top = screen(top);
  bool cyan = false;
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      const int x = static_cast<int>(top.x()) + dx, y = static_cast<int>(top.y()) + dy;
      cyan |= shot.at(x, y, 0) < 0.4f && shot.at(x, y, 1) > 0.75f && shot.at(x, y, 2) > 0.75f;
    }
  EXPECT_TRUE(cyan) << "the silhouette is not drawn";
  // HEADCLONE_DOCS_IMAGES=docs/images keeps the screenshot for docs/editor.md.
  if (const char* docs = std::getenv("HEADCLONE_DOCS_IMAGES"))
    std::filesystem::copy_file(dir.path("shot.png"), std::string(docs) + "/editor_inflation.png",
                               std::filesystem::copy_options::overwrite_existing);
}

}  // namespace
}  // namespace headclone
