// The operator editor's logic on the photos of a known synthetic subject, driven by synthetic
// pointer events: drags, anchors, oversketch strokes, one contour's snakes, undo and redo.
#include "editor/edit_session.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "animation/mpa_rig.h"
#include "editor/editor_window.h"
#include "editor/edits_file.h"
#include "editor_fixture.h"
#include "features/structured_snake.h"
#include "render/studio_photos.h"
#include "support/fixtures.h"
#include "synth/random_subject.h"

namespace headclone {
namespace {

TEST_F(Editor, OptionDefaultsPassTheirCheckAndBadOnesDoNot) {
  EXPECT_TRUE(EditorOptions().Check().ok());
  EditorOptions o;
  o.sketch_snap_px = 0;
  EXPECT_FALSE(o.Check().ok());
  o = EditorOptions();
  o.preview_texture_size = 100;
  EXPECT_FALSE(o.Check().ok());
}

TEST_F(Editor, TheStrokeIsFilteredAndResampledThroughItsSamples) {
  // Samples 0.5 px apart along a line, then a corner: the kept samples are at least 3 px apart,
  // the spline passes through them about a pixel apart, from the first sample to the last.
  std::vector<Eigen::Vector2d> raw;
  for (int i = 0; i <= 40; ++i) raw.emplace_back(10 + 0.5 * i, 20);
  for (int i = 1; i <= 20; ++i) raw.emplace_back(30, 20 + i);
  const std::vector<Eigen::Vector2d> s = SmoothStroke(raw, 3.0);
  ASSERT_GT(s.size(), 30u);
  EXPECT_EQ(s.front(), raw.front());
  EXPECT_EQ(s.back(), raw.back());
  for (size_t i = 1; i < s.size(); ++i) EXPECT_LT((s[i] - s[i - 1]).norm(), 1.6);
  for (const auto& p : s) EXPECT_LT(DistanceToPolyline(p, raw), 1.0);
}

TEST_F(Editor, AnOversketchMovesExactlyTheStretchBetweenItsEnds) {
  const Contour& outline = FrontContour("face_outline");
  // The chin line of the subject's left, nodes 9..14, drawn 8 pixels wider and lower.
  std::vector<Eigen::Vector2d> through;
  for (int k = 9; k <= 14; ++k) through.push_back(Front(outline.nodes[k]) + Eigen::Vector2d(8, 6));
  const std::vector<Eigen::Vector2d> stroke = Stroke(through);
  const DetectedFeatures before = session_->features();
  OversketchSummary sum;
  const Status s = session_->Oversketch(View::kFront, stroke, &sum);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(sum.contour, "face_outline");
  EXPECT_EQ(sum.stretch, (std::vector<int>{9, 10, 11, 12, 13, 14}));
  const DetectedFeatures& after = session_->features();
  ASSERT_EQ(after.points.size(), before.points.size());
  // The stretch lies on the stroke, in order along it; every other point of either view, and
  // every anchor flag, is as it was, bit for bit.
  double last_along = -1;
  for (int k = 9; k <= 14; ++k) {
    const Eigen::Vector2d p = Front(outline.nodes[k]);
    EXPECT_LT(DistanceToPolyline(p, stroke), 1.5) << outline.nodes[k];
    EXPECT_EQ(after.points[Id(outline.nodes[k])].front.source, PointSource::kSketch);
    double along = 0, best = 1e300;
    for (size_t i = 0; i < stroke.size(); ++i)
      if ((stroke[i] - p).norm() < best) best = (stroke[i] - p).norm(), along = i;
    EXPECT_GT(along, last_along);
    last_along = along;
  }
  for (size_t i = 0; i < after.points.size(); ++i) {
    EXPECT_EQ(after.points[i].front.anchored, before.points[i].front.anchored);
    EXPECT_EQ(after.points[i].side.anchored, before.points[i].side.anchored);
    EXPECT_EQ(after.points[i].side.px, before.points[i].side.px);
    const int k = static_cast<int>(
        std::find(outline.nodes.begin(), outline.nodes.end(), head_->points[i].name) -
        outline.nodes.begin());
    if (k >= 9 && k <= 14) continue;
    EXPECT_EQ(after.points[i].front.px, before.points[i].front.px) << head_->points[i].name;
    EXPECT_EQ(after.points[i].front.source, before.points[i].front.source);
  }
  // The stroke drawn the other way round replaces the same stretch, listed from its start.
  std::vector<Eigen::Vector2d> reversed(stroke.rbegin(), stroke.rend());
  ASSERT_TRUE(session_->Oversketch(View::kFront, reversed, &sum).ok());
  EXPECT_EQ(sum.stretch, (std::vector<int>{14, 13, 12, 11, 10, 9}));
}

TEST_F(Editor, AnOversketchKeepsPinnedNodesWhereTheyAre) {
  const Contour& outline = FrontContour("face_outline");
  const PointRef middle{Id(outline.nodes[11]), View::kFront};
  ASSERT_TRUE(session_->SetAnchored(middle, true).ok());
  const Eigen::Vector2d kept = session_->Position(middle);
  std::vector<Eigen::Vector2d> through;
  for (int k = 9; k <= 14; ++k) through.push_back(Front(outline.nodes[k]) + Eigen::Vector2d(10, 0));
  const std::vector<Eigen::Vector2d> stroke = Stroke(through);
  OversketchSummary sum;
  ASSERT_TRUE(session_->Oversketch(View::kFront, stroke, &sum).ok());
  EXPECT_EQ(sum.anchored, 1);
  EXPECT_EQ(sum.moved, 5);
  EXPECT_EQ(session_->Position(middle), kept);
  EXPECT_TRUE(session_->features().points[middle.point].front.anchored);
  // Its neighbours sit on the stroke, one on each side of the anchor's place along it.
  const Eigen::Vector2d a = Front(outline.nodes[10]), b = Front(outline.nodes[12]);
  EXPECT_LT(DistanceToPolyline(a, stroke), 1.5);
  EXPECT_LT(DistanceToPolyline(b, stroke), 1.5);
  const Eigen::Vector2d dir = (stroke.back() - stroke.front()).normalized();
  EXPECT_LT(a.dot(dir), kept.dot(dir));
  EXPECT_GT(b.dot(dir), kept.dot(dir));
}

TEST_F(Editor, AStrokeAwayFromTheContoursOrAClickBesideThemChangesNothing) {
  const DetectedFeatures before = session_->features();
  const int revision = session_->revision();
  const Status s =
      session_->Oversketch(View::kFront, Stroke({Eigen::Vector2d(5, 5), Eigen::Vector2d(60, 40)}));
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("near two nodes of one contour"), std::string::npos) << s.message();
  session_->PointerDown(View::kFront, {5, 5});
  session_->PointerMove({6, 5});
  EXPECT_TRUE(session_->PointerUp({6, 6}).ok());
  EXPECT_FALSE(session_->selected().valid());
  EXPECT_EQ(session_->revision(), revision);
  EXPECT_FALSE(session_->can_undo());
  ExpectSame(session_->features(), before);
}

TEST_F(Editor, ADragMovesOnePointAnchorsItAndIsOneUndoStep) {
  const PointRef jaw{Id("jaw_middle_l"), View::kFront};
  const DetectedFeatures before = session_->features();
  const Eigen::Vector2d start = session_->Position(jaw), target = start + Eigen::Vector2d(12, -4);
  EXPECT_EQ(session_->Pick(View::kFront, start + Eigen::Vector2d(3, 2)), jaw);
  // Grabbed 3 pixels off its centre, it keeps that offset under the pointer.
  const Eigen::Vector2d grab(3, 2);
  session_->PointerDown(View::kFront, start + grab);
  EXPECT_TRUE(session_->dragging());
  for (int i = 1; i <= 10; ++i) session_->PointerMove(start + grab + (target - start) * i / 10.0);
  ASSERT_TRUE(session_->PointerUp(target + grab).ok());
  const DetectedPoint& d = session_->features().points[jaw.point];
  EXPECT_LT((d.front.px - target).norm(), 1e-9);
  EXPECT_LT((session_->Position(jaw) - target).norm(), 1e-9);
  EXPECT_EQ(d.front.source, PointSource::kOperator);
  EXPECT_TRUE(d.front.anchored);
  EXPECT_EQ(d.front.confidence, 1.0);
  for (size_t i = 0; i < before.points.size(); ++i) {
    if (static_cast<int>(i) == jaw.point) continue;
    EXPECT_EQ(session_->features().points[i].front.px, before.points[i].front.px);
  }
  ASSERT_TRUE(session_->Undo());
  EXPECT_FALSE(session_->can_undo());
  ExpectSame(session_->features(), before);
}

TEST_F(Editor, ZoomedInThePickRadiusShrinksInPhotoPixels) {
  const PointRef jaw{Id("jaw_middle_l"), View::kFront};
  const Eigen::Vector2d near = session_->Position(jaw) + Eigen::Vector2d(6, 0);
  EXPECT_EQ(session_->Pick(View::kFront, near), jaw);  // within 10 pixels
  session_->SetToleranceScale(0.25);                   // the photo zoomed in 4 times
  EXPECT_FALSE(session_->Pick(View::kFront, near).valid());
  EXPECT_EQ(session_->Pick(View::kFront, session_->Position(jaw) + Eigen::Vector2d(2, 0)), jaw);
}

TEST_F(Editor, UndoAndRedoRestoreEveryStateBitForBit) {
  std::vector<DetectedFeatures> states{session_->features()};
  const PointRef jaw{Id("jaw_angle_l"), View::kFront};
  ASSERT_TRUE(session_->MovePoint(jaw, session_->Position(jaw) + Eigen::Vector2d(7.25, 3)).ok());
  states.push_back(session_->features());
  ASSERT_TRUE(session_->SetAnchored(jaw, false).ok());
  states.push_back(session_->features());
  const Contour& outline = FrontContour("face_outline");
  std::vector<Eigen::Vector2d> through;
  for (int k = 8; k <= 11; ++k) through.push_back(Front(outline.nodes[k]) + Eigen::Vector2d(0, 9));
  ASSERT_TRUE(session_->Oversketch(View::kFront, Stroke(through)).ok());
  states.push_back(session_->features());
  const PointRef ear{Id("ear_top_l"), View::kSide};
  ASSERT_TRUE(session_->Placed(ear));
  ASSERT_TRUE(session_->MovePoint(ear, session_->Position(ear) + Eigen::Vector2d(-5, 5)).ok());
  states.push_back(session_->features());
  for (int i = static_cast<int>(states.size()) - 2; i >= 0; --i) {
    ASSERT_TRUE(session_->Undo());
    ExpectSame(session_->features(), states[i]);
  }
  EXPECT_FALSE(session_->Undo());
  for (size_t i = 1; i < states.size(); ++i) {
    ASSERT_TRUE(session_->Redo());
    ExpectSame(session_->features(), states[i]);
  }
  EXPECT_FALSE(session_->Redo());
  // A new edit after an undo drops what could have been redone.
  ASSERT_TRUE(session_->Undo());
  ASSERT_TRUE(session_->SetAnchored(jaw, true).ok());
  EXPECT_FALSE(session_->can_redo());
}

TEST_F(Editor, ASketchNearAnEdgeSnapsOntoItWhenItsContoursSnakesRerun) {
  // The side hairline, whose nodes the detection's snake put on the hair's edge, drawn again
  // 4 pixels behind it: the rerun snake brings the nodes it trusted back onto that edge, and no
  // point of another contour moves.
  const Contour* hairline = nullptr;
  for (const Contour& c : head_->side.contours)
    if (c.name == "side_hairline") hairline = &c;
  ASSERT_NE(hairline, nullptr);
  std::vector<Eigen::Vector2d> detected, through;
  for (const std::string& n : hairline->nodes) {
    detected.push_back(session_->Position({Id(n), View::kSide}));
    through.push_back(detected.back() + Eigen::Vector2d(4, 0));
  }
  ASSERT_TRUE(session_->Oversketch(View::kSide, Stroke(through)).ok());
  const DetectedFeatures before = session_->features();
  int moved = 0;
  const Status s = session_->RerunSnakes(View::kSide, "side_hairline", &moved);
  ASSERT_TRUE(s.ok()) << s.message();
  // The nodes it trusted sit on stronger edges of the photo than the stroke left them, nearer
  // the edge the detection found (a node may slide along it).
  const Image edges = ComputeEdgeField(
      BlendColours(session_->head().photos.side, {0.299f, 0.587f, 0.114f}, 0.f, 1.f), 0.98);
  int snapped = 0;
  double edge_sketched = 0, edge_after = 0, off_sketched = 0, off_after = 0;
  for (size_t k = 0; k < hairline->nodes.size(); ++k) {
    const PointRef p{Id(hairline->nodes[k]), View::kSide};
    if (session_->features().points[p.point].side.source != PointSource::kSnake) continue;
    ++snapped;
    const Eigen::Vector2d a = before.points[p.point].side.px, b = session_->Position(p);
    edge_sketched += edges.Sample(a.x(), a.y(), 0);
    edge_after += edges.Sample(b.x(), b.y(), 0);
    off_sketched += DistanceToPolyline(a, detected);
    off_after += DistanceToPolyline(b, detected);
  }
  ASSERT_GE(snapped, 1);
  EXPECT_GT(edge_after, edge_sketched);
  EXPECT_LT(off_after, off_sketched);
  EXPECT_GE(snapped, 2);
  EXPECT_EQ(moved, snapped);
  for (size_t i = 0; i < before.points.size(); ++i) {
    if (std::find(hairline->nodes.begin(), hairline->nodes.end(), head_->points[i].name) !=
        hairline->nodes.end())
      continue;
    EXPECT_EQ(session_->features().points[i].front.px, before.points[i].front.px);
    EXPECT_EQ(session_->features().points[i].side.px, before.points[i].side.px);
  }
  EXPECT_EQ(session_->RerunSnakes(View::kFront, "no_such_contour").code(),
            StatusCode::kInvalidArgument);
}

TEST_F(Editor, TheHeadFollowsAnEditAndMatchesWhatSavingMakes) {
  const PointRef jaw{Id("jaw_angle_l"), View::kFront};
  const Eigen::Vector3d was = session_->head().fitted_points.row(jaw.point).transpose();
  // 15 pixels toward image right: the subject's left, +x.
  ASSERT_TRUE(session_->MovePoint(jaw, session_->Position(jaw) + Eigen::Vector2d(15, 0)).ok());
  EXPECT_NE(session_->head_revision(), session_->revision());
  ASSERT_TRUE(session_->Rebuild().ok());
  EXPECT_EQ(session_->head_revision(), session_->revision());
  const Eigen::Vector3d now = session_->head().fitted_points.row(jaw.point).transpose();
  const double expected =
      15 * session_->head().photos.front_frame.mm_per_pixel * session_->head().to_generic.scale;
  EXPECT_GT(now.x() - was.x(), 0.5 * expected) << expected;
  EXPECT_EQ(session_->head().texture.image.width, EditorOptions().preview_texture_size);
  // Saving redoes the photo path on these features at the full texture size, with the dense
  // silhouette fit the live head leaves out: the live head with that fit is the saved shape, but
  // for the 1/100 pixel features.json keeps (measured: 0.0023 mm at most without the fit).
  EXPECT_TRUE(session_->head().silhouettes.views.empty());
  PhotoHead full;
  ASSERT_TRUE(session_->Finalize(session_->state(), &full).ok());
  EXPECT_EQ(full.texture.image.width, PhotoPipelineOptions().texture.size);
  EXPECT_EQ(full.silhouettes.views.size(), 2u);
  PhotoHead fitted = session_->head();
  pipeline_->FitSilhouettes(&fitted);
  ASSERT_EQ(full.mesh.V.rows(), fitted.mesh.V.rows());
  EXPECT_GT((full.mesh.V - session_->head().mesh.V).cwiseAbs().maxCoeff(), 0.1);  // the fit
  EXPECT_LT((full.mesh.V - fitted.mesh.V).cwiseAbs().maxCoeff(), 0.01);
}

TEST_F(Editor, AReliefMovesTheVerticesInsideItsRegionAlongTheirNormalsByTheDrawnHeight) {
  const PhotoHead before = session_->head();
  const Eigen::MatrixXd N = ComputeVertexNormals(before.mesh.V, before.mesh.F);
  const Camera cam = PhotoCamera(before, View::kFront);
  const Eigen::MatrixXd P = HeadInPhotoFrame(before).V;
  const Eigen::Vector3d toward = cam.rotation.row(2).transpose();
  // The stroke passes through the skin vertex seen nearest the cheek's centre (the mesh is
  // coarser than the photo: vertices are pixels apart).
  const Eigen::Vector2d c = Front("cheek_center_l");
  Eigen::Vector2d through = c;
  double nearest = 1e300;
  const int skin = before.mesh.FindPart("skin");
  for (int f = 0; f < before.mesh.num_faces(); ++f) {
    if (before.mesh.face_part(f) != skin) continue;
    const int v = before.mesh.F(f, 0);
    const Eigen::Vector2d px = cam.Project(P.row(v).transpose());
    if (N.row(v).dot(toward.transpose()) > 0.5 && (px - c).norm() < nearest)
      nearest = (px - c).norm(), through = px;
  }
  for (const double mm : {3.0, -3.0}) {
    const std::vector<Eigen::Vector2d> stroke = DrawRelief(CheekRadius(), mm, through);
    ASSERT_EQ(session_->reliefs().size(), 1u);
    ASSERT_TRUE(session_->Rebuild().ok());
    const Eigen::MatrixXd& V = session_->head().mesh.V;
    ASSERT_EQ(V.rows(), before.mesh.V.rows());
    int moved = 0, at_stroke = 0;
    for (int v = 0; v < V.rows(); ++v) {
      const Eigen::Vector2d px = cam.Project(P.row(v).transpose());
      const Eigen::Vector3d d = (V.row(v) - before.mesh.V.row(v)).transpose();
      if (!InsidePolygon(session_->relief_region(), px) || N.row(v).dot(toward.transpose()) <= 0) {
        // Outside the region, or turned away from the view: bit for bit as before.
        EXPECT_TRUE(V.row(v) == before.mesh.V.row(v)) << v;
        continue;
      }
      if (d.norm() == 0) continue;
      ++moved;
      // Along the normal, outward for a pull, inward for a push, never beyond the height.
      const Eigen::Vector3d n = N.row(v).transpose();
      EXPECT_LT((d - d.dot(n) * n).norm(), 1e-9 + 1e-9 * d.norm()) << v;
      EXPECT_GT(d.dot(n) * mm, 0) << v;
      EXPECT_LE(d.norm(), std::abs(mm) * 1.001) << v;
      if (DistanceToPolyline(px, stroke) < 1.0) {
        ++at_stroke;
        EXPECT_NEAR(d.dot(n), mm, 0.1 * std::abs(mm)) << v;
      }
    }
    EXPECT_GT(moved, 30);
    EXPECT_GE(at_stroke, 1);
    // Undo takes the relief away: the head is as before, bit for bit.
    ASSERT_TRUE(session_->Undo());
    EXPECT_TRUE(session_->reliefs().empty());
    ASSERT_TRUE(session_->Rebuild().ok());
    EXPECT_TRUE(session_->head().mesh.V == before.mesh.V);
    session_->SetTool(EditorTool::kPoints);
  }
}

TEST_F(Editor, AReliefHoldsThePinsAndTheAnimationStillMovesTheEditedHead) {
  const PointRef pin{Id("cheek_center_l"), View::kFront};
  ASSERT_TRUE(session_->Placed(pin));
  ASSERT_TRUE(session_->SetAnchored(pin, true).ok());
  ASSERT_TRUE(session_->Rebuild().ok());
  const Eigen::MatrixXd before = session_->head().mesh.V;
  DrawRelief(CheekRadius(), 4.0);
  // A stroke outside the region is refused, nothing changed.
  const int revision = session_->revision();
  EXPECT_FALSE(session_->AddReliefStroke({Front("nose_tip")}, 2.0).ok());
  EXPECT_EQ(session_->revision(), revision);
  ASSERT_TRUE(session_->Rebuild().ok());
  const Eigen::MatrixXd& V = session_->head().mesh.V;
  const int vertex = head_->points[pin.point].vertex;
  EXPECT_TRUE(V.row(vertex) == before.row(vertex)) << "the pinned point moved";
  EXPECT_GT((V - before).rowwise().norm().maxCoeff(), 2.0) << "the relief did not pull";
  // The expression rig on the edited head: a displacement action moves its region.
  MpaRig rig;
  ASSERT_TRUE(MpaRig::Create(*head_, session_->head().mesh, &rig).ok());
  int mpa = rig.FindMpa("puff_cheek_l");
  if (mpa < 0) mpa = rig.FindMpa("stretch_cornerlip_l");
  ASSERT_GE(mpa, 0);
  ASSERT_FALSE(rig.muscles(mpa).empty());
  Eigen::MatrixXd neutral = session_->head().mesh.V, posed = neutral;
  rig.Evaluate(Eigen::VectorXd::Zero(rig.num_mpas()), &neutral);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.num_mpas());
  w[mpa] = rig.max(mpa);
  rig.Evaluate(w, &posed);
  EXPECT_GT((posed - neutral).rowwise().norm().maxCoeff(), 1.0);
}

TEST_F(Editor, TheSavedReliefsReplayToTheSavedHeadBitForBit) {
  DrawRelief(CheekRadius(), 2.5);
  session_->SetReliefMm(-1.5);
  ASSERT_TRUE(session_
                  ->AddReliefStroke({Front("cheek_center_l") + Eigen::Vector2d(0, 8)},
                                    session_->relief_mm())
                  .ok());
  ASSERT_EQ(session_->reliefs().size(), 1u);
  ASSERT_EQ(session_->reliefs()[0].strokes.size(), 2u);
  PhotoHead saved;
  ASSERT_TRUE(session_->Finalize(session_->state(), &saved).ok());
  // What `headclone photos --features --edits` does: the features as features.json keeps them,
  // the photo path, the reliefs read back from edits.json.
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
  // A bad file is refused with its name.
  testing::WriteText(dir.path("bad.json"),
                     R"({"reliefs": [{"view": "back", "region": [], "strokes": []}]})");
  const Status bad = ReadEditsJson(dir.path("bad.json"), &read);
  EXPECT_EQ(bad.code(), StatusCode::kInputError);
  EXPECT_NE(bad.message().find("bad.json"), std::string::npos);
}

// The real window under Xvfb: `headclone edit` plays a scripted drag of a jaw point, an
// oversketch of the chin line and a save; the saved outputs are those `headclone photos
// --features` makes from the saved features.json, and the screenshot shows the edited contours
// where the features are.
void EditInTheWindowAndSave(const GenericHead& head, const PhotoPipeline& pipeline,
                            const std::string& front_path, const std::string& side_path,
                            const std::string& shot_copy) {
  testing::TempDir dir;
  Image front, side;
  ASSERT_TRUE(ReadImage(front_path, &front).ok());
  ASSERT_TRUE(ReadImage(side_path, &side).ok());
  // The same session the binary will open, to know where the points are drawn.
  std::unique_ptr<EditSession> session;
  ASSERT_TRUE(EditSession::Create(pipeline, front, side, nullptr, EditorOptions(), &session).ok());
  const int W = 1500, H = 640;
  const NormalizedPhotos& ph = session->head().photos;
  const EditorLayout layout =
      MakeEditorLayout(W, H, ph.front.width, ph.front.height, ph.side.width, ph.side.height);
  auto screen = [&](const Eigen::Vector2d& px) { return layout.ToScreen(View::kFront, px); };
  const int jaw = head.FindPoint("jaw_middle_l");
  const Eigen::Vector2d jaw_from = session->Position({jaw, View::kFront});
  const Eigen::Vector2d jaw_to = jaw_from + Eigen::Vector2d(14, -6);  // photo pixels
  nlohmann::json script = nlohmann::json::array();
  int frame = 3;
  auto mouse = [&](const Eigen::Vector2d& p) {
    script.push_back({{"frame", frame++}, {"mouse", {p.x(), p.y()}}});
  };
  mouse(screen(jaw_from));
  script.push_back({{"frame", frame++}, {"press", "left"}});
  for (int i = 1; i <= 10; ++i) mouse(screen(jaw_from + (jaw_to - jaw_from) * i / 10.0));
  script.push_back({{"frame", frame++}, {"release", "left"}});
  // The chin line, from the node under the right jaw to the one under the left, 14 pixels lower
  // (a press within the pick radius of a point would grab it instead).
  const Contour* outline = nullptr;
  for (const Contour& c : head.front.contours)
    if (c.name == "face_outline") outline = &c;
  std::vector<Eigen::Vector2d> chin;
  for (int k = 8; k <= 10; ++k)
    chin.push_back(session->Position({head.FindPoint(outline->nodes[k]), View::kFront}) +
                   Eigen::Vector2d(0, 14));
  frame += 5;
  mouse(screen(chin.front()));
  script.push_back({{"frame", frame++}, {"press", "left"}});
  for (size_t k = 0; k + 1 < chin.size(); ++k)
    for (int i = 1; i <= 8; ++i) mouse(screen(chin[k] + (chin[k + 1] - chin[k]) * i / 8.0));
  script.push_back({{"frame", frame++}, {"release", "left"}});
  // A relief: E, a circle round the left cheek (the region), O and a stroke across it (pull out,
  // 2 mm), then Space (the region ends).
  frame += 5;
  script.push_back({{"frame", frame++}, {"key", "E"}});
  const Eigen::Vector2d cheek = session->Position({head.FindPoint("cheek_center_l"), View::kFront});
  const double radius =
      (cheek - session->Position({head.FindPoint("cheek_center_r"), View::kFront})).norm() / 4;
  mouse(screen(cheek + Eigen::Vector2d(radius, 0)));
  script.push_back({{"frame", frame++}, {"press", "left"}});
  for (int i = 1; i <= 36; ++i)
    mouse(
        screen(cheek + radius * Eigen::Vector2d(std::cos(i * M_PI / 18), std::sin(i * M_PI / 18))));
  script.push_back({{"frame", frame++}, {"release", "left"}});
  script.push_back({{"frame", frame++}, {"key", "O"}});
  mouse(screen(cheek - Eigen::Vector2d(radius / 3, 0)));
  script.push_back({{"frame", frame++}, {"press", "left"}});
  for (int i = 1; i <= 8; ++i)
    mouse(screen(cheek + Eigen::Vector2d(radius / 3 * (i / 4.0 - 1), 0)));
  script.push_back({{"frame", frame++}, {"release", "left"}});
  script.push_back({{"frame", frame++}, {"key", "Space"}});
  frame += 5;
  script.push_back({{"frame", frame++}, {"key", "S"}, {"ctrl", true}});
  testing::WriteText(dir.path("script.json"), script.dump());

  const std::string common = " --front " + front_path + " --side " + side_path;
  const WindowRun r =
      RunJson("--json edit" + common + " --out " + dir.path("edited") + " --script " +
                  dir.path("script.json") + " --frames " + std::to_string(frame + 10) +
                  " --width " + std::to_string(W) + " --height " + std::to_string(H) +
                  " --no-vsync --screenshot " + dir.path("shot.png"),
              true);
  ASSERT_EQ(r.code, 0) << r.summary.dump();
  EXPECT_EQ(r.summary["saves"].get<int>(), 1) << r.summary.dump();
  EXPECT_GE(r.summary["update_seconds"].size(), 1u) << "the head was not rebuilt in the window";

  // What was saved: the dragged point where it was dropped, the chin line drawn.
  DetectedFeatures saved;
  ASSERT_TRUE(ReadFeaturesJson(dir.path("edited/features.json"), head, &saved).ok());
  // The window sees whole pixels (ImGui floors the pointer), and the point keeps its offset
  // from where it was grabbed.
  auto floored = [&](const Eigen::Vector2d& px) {
    const Eigen::Vector2d q = screen(px);
    return layout.ToPhoto(View::kFront, {std::floor(q.x()), std::floor(q.y())});
  };
  const Eigen::Vector2d dropped = floored(jaw_to) + jaw_from - floored(jaw_from);
  EXPECT_LT((saved.points[jaw].front.px - dropped).norm(), 0.01);
  EXPECT_EQ(saved.points[jaw].front.source, PointSource::kOperator);
  EXPECT_TRUE(saved.points[jaw].front.anchored);
  EXPECT_EQ(saved.points[head.FindPoint(outline->nodes[9])].front.source, PointSource::kSketch);
  // The relief: one region, one stroke pulling out 2 mm (the brush's start).
  SurfaceEdits edits;
  ASSERT_TRUE(ReadEditsJson(dir.path("edited/edits.json"), &edits).ok());
  const std::vector<ReliefEdit>& reliefs = edits.reliefs;
  ASSERT_EQ(reliefs.size(), 1u);
  ASSERT_EQ(reliefs[0].strokes.size(), 1u);
  EXPECT_EQ(reliefs[0].strokes[0].mm, 2.0);
  // The same outputs as the photo path on those features and edits.
  const WindowRun again =
      RunJson("--json photos" + common + " --features " + dir.path("edited/features.json") +
              " --edits " + dir.path("edited/edits.json") + " --out " + dir.path("again"));
  ASSERT_EQ(again.code, 0);
  for (const char* f : {"head.glb", "head.wrl", "edits.json"})
    EXPECT_TRUE(testing::ReadText(dir.path(std::string("edited/") + f)) ==
                testing::ReadText(dir.path(std::string("again/") + f)))
        << f;
  // The relief is in the saved head: without the edits the photo path makes another.
  const WindowRun plain = RunJson("--json photos" + common + " --features " +
                                  dir.path("edited/features.json") + " --out " + dir.path("plain"));
  ASSERT_EQ(plain.code, 0);
  EXPECT_FALSE(testing::ReadText(dir.path("edited/head.obj")) ==
               testing::ReadText(dir.path("plain/head.obj")));
  EXPECT_TRUE(testing::ReadText(dir.path("edited/head.obj")) ==
              testing::ReadText(dir.path("again/head.obj")));
  EXPECT_TRUE(
      nlohmann::json::parse(testing::ReadText(dir.path("edited/features.json")))["points"] ==
      nlohmann::json::parse(testing::ReadText(dir.path("again/features.json")))["points"]);

  // The screenshot: the pinned point's blue square where it was dropped, none where it was.
  Image shot;
  ASSERT_TRUE(ReadImage(dir.path("shot.png"), &shot).ok());
  ASSERT_EQ(shot.width, W);
  auto blue = [&](const Eigen::Vector2d& p) {
    const int x = static_cast<int>(p.x()), y = static_cast<int>(p.y());
    return shot.at(x, y, 2) > 0.8f && shot.at(x, y, 0) < 0.35f;
  };
  EXPECT_TRUE(blue(screen(jaw_to)));
  EXPECT_FALSE(blue(screen(jaw_from)));
  // The sketched chin nodes are drawn in blue too, on the stroke.
  EXPECT_TRUE(blue(screen(saved.points[head.FindPoint(outline->nodes[9])].front.px)));
  if (!shot_copy.empty())
    std::filesystem::copy_file(dir.path("shot.png"), shot_copy,
                               std::filesystem::copy_options::overwrite_existing);
}

TEST_F(Editor, TheWindowEditsAndSavesWhatThePhotoPathMakesFromTheSavedFeatures) {
  if (!HaveXvfb()) GTEST_SKIP() << "no xvfb-run";
  testing::TempDir dir;
  ASSERT_TRUE(WriteImage(dir.path("front.png"), photos_->front).ok());
  ASSERT_TRUE(WriteImage(dir.path("side.png"), photos_->side).ok());
  // HEADCLONE_DOCS_IMAGES=docs/images keeps the screenshot for docs/editor.md.
  const char* docs = std::getenv("HEADCLONE_DOCS_IMAGES");
  EditInTheWindowAndSave(*head_, *pipeline_, dir.path("front.png"), dir.path("side.png"),
                         docs ? std::string(docs) + "/editor_synthetic.png" : "");
  // No display: the documented exit code, before any model is loaded, and nothing written.
  if (std::getenv("DISPLAY") == nullptr) {
    EXPECT_EQ(RunJson("edit --front " + dir.path("front.png") + " --out " + dir.path("none")).code,
              4);
    EXPECT_FALSE(std::filesystem::exists(dir.path("none")));
  }
}

TEST_F(Editor, TheWindowEditsTheLpsRenders) {
  if (!HaveXvfb()) GTEST_SKIP() << "no xvfb-run";
  const std::string data = testing::SharedDataDir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent: LPS renders not tried";
  EditInTheWindowAndSave(*head_, *pipeline_, data + "/bench/lps/front.png",
                         data + "/bench/lps/side.png", "");
}

}  // namespace
}  // namespace headclone
