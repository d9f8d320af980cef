// The cross sketch tool in the editor, through the same pointer path as the other edits: two
// crossing strokes on the cheek of the front photo give the normal the cubic corner predicts and
// rebuild the patch under them to it, nothing else moving; undo, pins, edits.json and its replay,
// an expression on the edited head; and the real window under Xvfb.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <filesystem>

#include "animation/mpa_rig.h"
#include "editor/editor_window.h"
#include "editor/edits_file.h"
#include "editor_fixture.h"

namespace headclone {
namespace {

double Degrees(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / M_PI;
}

class CrossSketchEditor : public Editor {
 protected:
  static constexpr double kTilt = 25 * M_PI / 180;  // the drawn corner's normal from the view
  /// Draws a stroke through the pointer, with the tool as it is.
  Status Draw(View view, const std::vector<Eigen::Vector2d>& stroke) {
    session_->PointerDown(view, stroke.front());
    for (size_t i = 1; i < stroke.size(); ++i) session_->PointerMove(stroke[i]);
    return session_->PointerUp(stroke.back());
  }
  /// The two strokes of a corner whose normal is tilted kTilt toward the image's +x: straight
  /// lines through `c`, `half` pixels either way, along the projections of the tangents at 45
  /// degrees about the tilt (the cubic corner of such a pair is exactly that normal), a sample a
  /// pixel. Drawn with a ruler: the fixture's half-pixel jitter, thinned by the stroke filter's
  /// 3 pixels, becomes a wobble of about 30 pixels that turns the drawn direction by up to 3
  /// degrees, the whole tolerance.
  /// With `tilt` and `toward` (a unit image direction) the normal is tilted so much toward that.
  static std::vector<std::vector<Eigen::Vector2d>> Corner(
      const Eigen::Vector2d& c, double half, double tilt = kTilt,
      const Eigen::Vector2d& toward = Eigen::Vector2d(1, 0)) {
    const Eigen::Vector2d side(-toward.y(), toward.x());
    const Eigen::Vector2d a = (std::cos(tilt) * toward + side).normalized(),
                          b = (std::cos(tilt) * toward - side).normalized();
    std::vector<std::vector<Eigen::Vector2d>> out;
    for (const Eigen::Vector2d& d : {a, b}) {
      out.emplace_back();
      for (int i = 0; i <= static_cast<int>(2 * half); ++i)
        out.back().push_back(c + (i - half) * d);
    }
    return out;
  }
  /// The normal (model frame) of the plane fitted to the vertices facing the front camera whose
  /// pixels lie within `radius` of `c`.
  static Eigen::Vector3d FittedNormal(const Mesh& mesh, const Camera& cam, const Eigen::Vector2d& c,
                                      double radius) {
    const Eigen::MatrixXd N = ComputeVertexNormals(mesh.V, mesh.F);
    std::vector<Eigen::Vector3d> p;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      const Eigen::Vector3d x = mesh.V.row(v).transpose();
      if (N(v, 2) > 0 && (cam.Project(x) - c).norm() < radius) p.push_back(x), mean += x;
    }
    EXPECT_GT(p.size(), 8u);
    mean /= static_cast<double>(p.size());
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (const auto& x : p) C += (x - mean) * (x - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
    Eigen::Vector3d n = es.eigenvectors().col(0);
    return n.z() < 0 ? Eigen::Vector3d(-n) : n;
  }
  /// The cheek's corner drawn with the cross sketch tool: returns the summary of its application
  /// to the head as it was (what BuildHead does).
  CrossSketchSummary DrawCheekCorner(double half) {
    session_->SetTool(EditorTool::kCrossSketch);
    for (const auto& s : Corner(Front("cheek_center_l"), half)) {
      const Status st = Draw(View::kFront, s);
      EXPECT_TRUE(st.ok()) << st.message();
    }
    PhotoHead copy = before_;
    CrossSketchSummary sum;
    EXPECT_TRUE(ApplyCrossSketch(*head_, session_->cross_sketches().back(), CrossSketchOptions(),
                                 &copy, &sum)
                    .ok());
    return sum;
  }
  PhotoHead before_;
};

TEST_F(CrossSketchEditor, TwoCrossingStrokesGiveThePredictedNormalAndRebuildOnlyThePatch) {
  before_ = session_->head();
  const Camera cam = MeshFrameCamera(before_, View::kFront);
  const Eigen::Vector2d c = Front("cheek_center_l");
  const double half = CheekRadius();
  // The first stroke alone changes nothing on the head (no crossing yet), but is a step.
  session_->SetTool(EditorTool::kCrossSketch);
  const int revision = session_->revision();
  ASSERT_TRUE(Draw(View::kFront, Corner(c, half)[0]).ok());
  EXPECT_EQ(session_->revision(), revision + 1);
  ASSERT_TRUE(session_->Rebuild().ok());
  EXPECT_TRUE(session_->head().mesh.V == before_.mesh.V);
  ASSERT_TRUE(session_->Undo());
  const CrossSketchSummary sum = DrawCheekCorner(half);
  ASSERT_EQ(session_->cross_sketches().size(), 1u);
  EXPECT_EQ(session_->cross_sketches()[0].strokes.size(), 2u);
  EXPECT_EQ(session_->revision(), revision + 4);  // the stroke, its undo, two strokes
  ASSERT_TRUE(sum.crossed);
  EXPECT_EQ(sum.groups[0], 1);
  EXPECT_EQ(sum.groups[1], 1);
  // The prediction: the corner's normal, the Necker candidate nearer the cheek's own normal.
  const Eigen::Vector3d cheek = FittedNormal(before_.mesh, cam, c, 0.4 * half);
  const Eigen::Vector3d right = cam.rotation.row(0).transpose(),
                        toward = cam.rotation.row(2).transpose();
  Eigen::Vector3d predicted = std::sin(kTilt) * right + std::cos(kTilt) * toward;
  const Eigen::Vector3d other = -std::sin(kTilt) * right + std::cos(kTilt) * toward;
  if (other.dot(cheek) > predicted.dot(cheek)) predicted = other;
  EXPECT_LT(Degrees(sum.normal, predicted), 3.0) << sum.normal.transpose();
  ASSERT_TRUE(session_->Rebuild().ok());
  const Mesh& after = session_->head().mesh;
  // The rebuilt patch follows the strokes: its normal at the crossing is the predicted one.
  EXPECT_LT(Degrees(FittedNormal(after, cam, c, 0.4 * half), predicted), 3.0);
  // Only the patch moves (the strokes' parallelogram and the blend band), along the view, in the
  // direction the corner's plane says: toward the camera where the plane is in front of the head.
  const double ppmm = cam.pixels_per_unit;
  int moved = 0, agree = 0, checked = 0;
  const Eigen::Vector3d x0 = [&] {  // the head's point under the crossing
    int best = 0;
    for (int v = 1; v < before_.mesh.num_vertices(); ++v)
      if (before_.mesh.V(v, 2) > 0 &&
          (cam.Project(before_.mesh.V.row(v).transpose()) - c).norm() <
              (cam.Project(before_.mesh.V.row(best).transpose()) - c).norm())
        best = v;
    return Eigen::Vector3d(before_.mesh.V.row(best).transpose());
  }();
  for (int v = 0; v < after.num_vertices(); ++v) {
    const Eigen::Vector3d p = before_.mesh.V.row(v).transpose(), q = after.V.row(v).transpose();
    const Eigen::Vector2d px = cam.Project(p);
    if (p == q) continue;
    ++moved;
    EXPECT_LT((px - c).norm(), 2 * half + CrossSketchOptions().blend_mm * ppmm + 4) << v;
    EXPECT_EQ(p.x(), q.x()) << v;
    EXPECT_EQ(p.y(), q.y()) << v;
    // In the strokes' parallelogram, well inside: the plane's height over the head's there.
    if ((px - c).norm() > 0.6 * half) continue;
    const double plane =
        x0.z() -
        (predicted.x() * (p.x() - x0.x()) + predicted.y() * (p.y() - x0.y())) / predicted.z();
    if (std::abs(plane - p.z()) < 1) continue;
    ++checked;
    agree += (q.z() - p.z() > 0) == (plane - p.z() > 0);
  }
  EXPECT_GT(moved, 50);
  EXPECT_GE(agree, 0.9 * checked) << checked;
  // Undo: the head as before, bit for bit; redo: as sketched.
  const Eigen::MatrixXd sketched = after.V;
  ASSERT_TRUE(session_->Undo());
  ASSERT_TRUE(session_->Undo());
  EXPECT_TRUE(session_->cross_sketches().empty());
  ASSERT_TRUE(session_->Rebuild().ok());
  EXPECT_TRUE(session_->head().mesh.V == before_.mesh.V);
  ASSERT_TRUE(session_->Redo());
  ASSERT_TRUE(session_->Redo());
  ASSERT_TRUE(session_->Rebuild().ok());
  EXPECT_TRUE(session_->head().mesh.V == sketched);
}

TEST_F(CrossSketchEditor, ShortStrokesMakeASmallPatchAndSpaceStartsANewSketch) {
  before_ = session_->head();
  const Camera cam = MeshFrameCamera(before_, View::kFront);
  DrawCheekCorner(CheekRadius());
  ASSERT_TRUE(session_->Rebuild().ok());
  const Eigen::MatrixXd large = session_->head().mesh.V;
  session_->EndCrossSketch();
  // A second, small corner on the other cheek: a new sketch, a small patch.
  const Eigen::Vector2d r = Front("cheek_center_r");
  for (const auto& s : Corner(r, CheekRadius() / 4)) ASSERT_TRUE(Draw(View::kFront, s).ok());
  ASSERT_EQ(session_->cross_sketches().size(), 2u);
  ASSERT_TRUE(session_->Rebuild().ok());
  const Eigen::MatrixXd& V = session_->head().mesh.V;
  double reach = 0;
  for (int v = 0; v < V.rows(); ++v) {
    if (V.row(v) == large.row(v)) continue;
    const Eigen::Vector2d px = cam.Project(before_.mesh.V.row(v).transpose());
    reach = std::max(reach, (px - r).norm());
  }
  EXPECT_GT(reach, 0);
  EXPECT_LT(reach, CheekRadius() / 2 + CrossSketchOptions().blend_mm * cam.pixels_per_unit + 4);
}

TEST_F(CrossSketchEditor, ASketchHoldsPinsReplaysBitForBitAndTheExpressionsMoveTheHead) {
  // A pin on the cheek, inside the patch.
  const PointRef pin{Id("cheek_center_l"), View::kFront};
  ASSERT_TRUE(session_->SetAnchored(pin, true).ok());
  ASSERT_TRUE(session_->Rebuild().ok());
  before_ = session_->head();
  DrawCheekCorner(CheekRadius());
  ASSERT_TRUE(session_->Rebuild().ok());
  const Eigen::MatrixXd& V = session_->head().mesh.V;
  const int vertex = head_->points[pin.point].vertex;
  EXPECT_TRUE(V.row(vertex) == before_.mesh.V.row(vertex)) << "the pinned point moved";
  EXPECT_GT((V - before_.mesh.V).rowwise().norm().maxCoeff(), 1.0) << "nothing moved";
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
  // A file without "cross_sketches" (as the editor wrote before them) has none; a bad stroke is
  // refused with the file's name.
  testing::WriteText(dir.path("old.json"), R"({"inflations": [], "reliefs": []})");
  ASSERT_TRUE(ReadEditsJson(dir.path("old.json"), &read).ok());
  EXPECT_TRUE(read.cross_sketches.empty());
  testing::WriteText(dir.path("bad.json"),
                     R"({"cross_sketches": [{"view": "front", "strokes": [[[1, 2]]]}],
                         "reliefs": []})");
  Status bad = ReadEditsJson(dir.path("bad.json"), &read);
  EXPECT_EQ(bad.code(), StatusCode::kInputError);
  EXPECT_NE(bad.message().find("bad.json: cross sketch 1"), std::string::npos) << bad.message();
  testing::WriteText(dir.path("bad2.json"),
                     R"({"cross_sketches": [{"view": "back", "strokes": []}], "reliefs": []})");
  bad = ReadEditsJson(dir.path("bad2.json"), &read);
  EXPECT_NE(bad.message().find("bad2.json: cross sketch 1"), std::string::npos) << bad.message();
  // The expression rig on the sketched head: an action moves its region of the edited surface.
  ExpectAnExpressionMovesTheHead({"raise_l_cornerlip", "raise_b_midlip", "open_jaw"});
}

// The real window: C, two crossing strokes over the cheek of the front photo (a corner 45 degrees
// from the view, turned toward the cheek's side: the cheek a little flatter), a save; the saved
// head is what `photos --features --edits` makes, and the strokes are drawn on the photo.
TEST_F(CrossSketchEditor, TheWindowSketchesAndSavesWhatThePhotoPathReplays) {
  if (!HaveXvfb()) GTEST_SKIP() << "no xvfb-run";
  testing::TempDir dir;
  ASSERT_TRUE(WriteImage(dir.path("front.png"), photos_->front).ok());
  ASSERT_TRUE(WriteImage(dir.path("side.png"), photos_->side).ok());
  const int W = 1500, H = 640;
  const NormalizedPhotos& ph = session_->head().photos;
  const EditorLayout layout =
      MakeEditorLayout(W, H, ph.front.width, ph.front.height, ph.side.width, ph.side.height);
  auto screen = [&](const Eigen::Vector2d& px) { return layout.ToScreen(View::kFront, px); };
  nlohmann::json script = nlohmann::json::array();
  int frame = 3;
  script.push_back({{"frame", frame++}, {"key", "C"}});
  auto mouse = [&](const Eigen::Vector2d& q) {
    script.push_back({{"frame", frame++}, {"mouse", {q.x(), q.y()}}});
  };
  const Eigen::Vector2d c = Front("cheek_center_l");
  const Eigen::Vector3d cheek =
      FittedNormal(session_->head().mesh, MeshFrameCamera(session_->head(), View::kFront), c, 30);
  const Eigen::Vector2d toward = Eigen::Vector2d(cheek.x(), -cheek.y()).normalized();
  for (const auto& s : Corner(c, 0.6 * CheekRadius(), 45 * M_PI / 180, toward)) {
    mouse(screen(s.front()));
    script.push_back({{"frame", frame++}, {"press", "left"}});
    for (size_t i = 4; i < s.size(); i += 4) mouse(screen(s[i]));
    mouse(screen(s.back()));
    script.push_back({{"frame", frame++}, {"release", "left"}});
    frame += 3;
  }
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
  ASSERT_EQ(edits.cross_sketches.size(), 1u);
  EXPECT_EQ(edits.cross_sketches[0].strokes.size(), 2u);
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
  // The screenshot: the strokes (violet) over the photo near their ends.
  Image shot;
  ASSERT_TRUE(ReadImage(dir.path("shot.png"), &shot).ok());
  ASSERT_EQ(shot.width, W);
  const auto& stroke = edits.cross_sketches[0].strokes[0];
  const Eigen::Vector2d end = screen(stroke[stroke.size() / 8]);
  bool violet = false;
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      const int x = static_cast<int>(end.x()) + dx, y = static_cast<int>(end.y()) + dy;
      violet |= shot.at(x, y, 0) > 0.45f && shot.at(x, y, 0) < 0.8f && shot.at(x, y, 1) < 0.55f &&
                shot.at(x, y, 2) > 0.85f;
    }
  EXPECT_TRUE(violet) << "the strokes are not drawn";
  // HEADCLONE_DOCS_IMAGES=docs/images keeps the screenshot for docs/editor.md.
  if (const char* docs = std::getenv("HEADCLONE_DOCS_IMAGES"))
    std::filesystem::copy_file(dir.path("shot.png"), std::string(docs) + "/editor_cross_sketch.png",
                               std::filesystem::copy_options::overwrite_existing);
}

}  // namespace
}  // namespace headclone
