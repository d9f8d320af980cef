#pragma once
// The editor tests' fixture: a session on the photos of a known synthetic subject, driven by
// synthetic pointer events, and the real window's runs under Xvfb.

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>

#include "animation/mpa_rig.h"
#include "editor/edit_session.h"
#include "render/studio_photos.h"
#include "support/fixtures.h"
#include "synth/random_subject.h"

namespace headclone {

class Editor : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    head_ = new GenericHead;
    ASSERT_TRUE(LoadGenericHead(DefaultGenericModelsFolder(), head_).ok());
    ASSERT_TRUE(PhotoPipeline::Create(*head_, PhotoPipelineOptions(), &pipeline_).ok());
    SubjectGenerator generator;
    ASSERT_TRUE(SubjectGenerator::Create(*head_, &generator).ok());
    RandomSubject subject;
    ASSERT_TRUE(generator.Make(4, {}, &subject).ok());
    photos_ = new SubjectPhotos;
    ASSERT_TRUE(RenderSubjectPhotos(pipeline_->renderer(), subject.mesh, 1024, photos_).ok());
  }
  static void TearDownTestSuite() {
    pipeline_.reset();
    delete photos_;
    delete head_;
  }
  void SetUp() override {
    const Status s = EditSession::Create(*pipeline_, photos_->front, photos_->side, nullptr,
                                         EditorOptions(), &session_);
    ASSERT_TRUE(s.ok()) << s.message();
  }
  static int Id(const std::string& name) { return head_->FindPoint(name); }
  const Contour& FrontContour(const std::string& name) const {
    for (const Contour& c : head_->front.contours)
      if (c.name == name) return c;
    ADD_FAILURE() << name;
    return head_->front.contours[0];
  }
  Eigen::Vector2d Front(const std::string& name) const {
    return session_->Position({Id(name), View::kFront});
  }
  /// A stroke through the given points, one sample a pixel, with a deterministic half-pixel
  /// jitter (a hand is not a ruler).
  static std::vector<Eigen::Vector2d> Stroke(const std::vector<Eigen::Vector2d>& through) {
    std::vector<Eigen::Vector2d> s;
    for (size_t i = 0; i + 1 < through.size(); ++i) {
      const int n = std::max(1, static_cast<int>((through[i + 1] - through[i]).norm()));
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector2d j(0.5 * std::sin(1.7 * s.size()), 0.5 * std::cos(2.3 * s.size()));
        s.push_back(through[i] + (through[i + 1] - through[i]) * k / n + j);
      }
    }
    s.push_back(through.back());
    return s;
  }
  static double DistanceToPolyline(const Eigen::Vector2d& q,
                                   const std::vector<Eigen::Vector2d>& p) {
    double best = 1e300;
    for (size_t i = 0; i + 1 < p.size(); ++i) {
      const Eigen::Vector2d d = p[i + 1] - p[i];
      const double t = std::clamp((q - p[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (p[i] + t * d - q).norm());
    }
    return best;
  }
  static void ExpectSame(const DetectedFeatures& a, const DetectedFeatures& b) {
    ASSERT_EQ(a.points.size(), b.points.size());
    for (size_t i = 0; i < a.points.size(); ++i) {
      EXPECT_TRUE(a.points[i] == b.points[i]) << head_->points[i].name;
    }
  }
  /// A relief through the pointer, as the window does: the relief tool, a circle of `radius`
  /// photo pixels round the left cheek (the region), then a horizontal stroke `mm` high through
  /// its middle, or through `through` when given. Returns the stroke as drawn.
  std::vector<Eigen::Vector2d> DrawRelief(double radius, double mm,
                                          Eigen::Vector2d through = {-1, -1}) {
    session_->SetTool(EditorTool::kRelief);
    const int revision = session_->revision();
    const Eigen::Vector2d c = Front("cheek_center_l");
    session_->PointerDown(View::kFront, c + Eigen::Vector2d(radius, 0));
    for (int i = 1; i <= 72; ++i)
      session_->PointerMove(
          c + radius * Eigen::Vector2d(std::cos(i * M_PI / 36), std::sin(i * M_PI / 36)));
    EXPECT_TRUE(session_->PointerUp(c + Eigen::Vector2d(radius, 0)).ok());
    EXPECT_FALSE(session_->relief_region().empty());
    EXPECT_EQ(session_->revision(), revision) << "a region alone changes nothing";
    session_->SetReliefMm(mm);
    if (through.x() < 0) through = c;
    const std::vector<Eigen::Vector2d> stroke = Stroke(
        {through - Eigen::Vector2d(radius / 3, 0), through + Eigen::Vector2d(radius / 3, 0)});
    session_->PointerDown(View::kFront, stroke.front());
    for (size_t i = 1; i < stroke.size(); ++i) session_->PointerMove(stroke[i]);
    const Status s = session_->PointerUp(stroke.back());
    EXPECT_TRUE(s.ok()) << s.message();
    return stroke;
  }
  /// The expression rig built on the session's head: its neutral face is the head, and the first
  /// of `actions` the rig has, at its maximum, moves the head by more than a millimetre.
  void ExpectAnExpressionMovesTheHead(std::initializer_list<const char*> actions) const {
    const Eigen::MatrixXd& V = session_->head().mesh.V;
    MpaRig rig;
    ASSERT_TRUE(MpaRig::Create(*head_, session_->head().mesh, &rig).ok());
    for (const char* name : actions) {
      const int mpa = rig.FindMpa(name);
      if (mpa < 0) continue;
      Eigen::MatrixXd neutral = V, posed = V;
      rig.Evaluate(Eigen::VectorXd::Zero(rig.num_mpas()), &neutral);
      Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.num_mpas());
      w[mpa] = rig.max(mpa);
      rig.Evaluate(w, &posed);
      EXPECT_TRUE(neutral == V) << "the neutral face is the edited head";
      EXPECT_GT((posed - neutral).rowwise().norm().maxCoeff(), 1.0) << name;
      return;
    }
    ADD_FAILURE() << "no action found";
  }
  /// The radius of the cheek's region: a third of the distance between the cheeks' centres.
  double CheekRadius() const {
    return (Front("cheek_center_l") - Front("cheek_center_r")).norm() / 3;
  }
  static inline GenericHead* head_ = nullptr;
  static inline std::unique_ptr<PhotoPipeline> pipeline_;
  static inline SubjectPhotos* photos_ = nullptr;
  std::unique_ptr<EditSession> session_;
};

/// A run of the binary: its exit code and its --json summary.
struct WindowRun {
  int code = -1;
  nlohmann::json summary;
};

inline WindowRun RunJson(const std::string& args, bool display = false) {
  const testing::CommandResult r = testing::RunHeadclone(args, display);
  return {r.code, nlohmann::json::parse(r.out, nullptr, false)};
}

inline bool HaveXvfb() { return std::system("command -v xvfb-run > /dev/null 2>&1") == 0; }

}  // namespace headclone
