// Range scans with known answers: "scans" made from synthetic subjects (the generic head deformed
// by a known shape, then put into other units, axes and poses, cut to what a front range camera
// sees) come back as heads of the generic topology close to the subject; and the LPS scans when
// ../shared/data is present.
#include "rangefit/range_fit.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/mesh_io.h"
#include "eval/shape_error.h"
#include "rangefit/scan_index.h"
#include "support/fixtures.h"
#include "synth/random_subject.h"
#include "synth/synthetic_scan.h"

namespace headclone {
namespace {

class RangeFit : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    head_ = new GenericHead;
    ASSERT_TRUE(LoadGenericHead(DefaultGenericModelsFolder(), head_).ok());
    ASSERT_TRUE(ScanFitter::Create(*head_, ScanFitOptions(), &fitter_).ok());
    ASSERT_TRUE(SubjectGenerator::Create(*head_, &generator_).ok());
  }
  static void TearDownTestSuite() {
    fitter_.reset();
    delete head_;
  }
  static double Median(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    return MeasureShapeError(*head_, a, b).median;
  }
  // As Median over the face only (skin the generic head turns toward +z), aligned by scale and
  // translation on the face.
  static double FaceMedian(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    const Eigen::MatrixXd N = ComputeVertexNormals(head_->mesh.V, head_->mesh.F);
    std::vector<int> face;
    for (int v : PartVertices(head_->mesh, {"skin"}))
      if (N(v, 2) > 0.3) face.push_back(v);
    Eigen::MatrixXd A(face.size(), 3), B(face.size(), 3);
    for (size_t i = 0; i < face.size(); ++i) A.row(i) = a.row(face[i]), B.row(i) = b.row(face[i]);
    const Eigen::MatrixXd aligned = FitScaleTranslation(A, B).Apply(A);
    std::vector<double> d;
    for (int i = 0; i < B.rows(); ++i) d.push_back((aligned.row(i) - B.row(i)).norm());
    std::sort(d.begin(), d.end());
    return d[d.size() / 2];
  }
  static GenericHead* head_;
  static std::unique_ptr<ScanFitter> fitter_;
  static SubjectGenerator generator_;
};
GenericHead* RangeFit::head_ = nullptr;
std::unique_ptr<ScanFitter> RangeFit::fitter_;
SubjectGenerator RangeFit::generator_;

// Median distance from the scan's vertices to the head's surface (the head's space, mm); with
// `around` >= 0 only the scan vertices within `radius` mm of the head's vertex `around`.
double ScanToHead(const ScanHead& r, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                  int around = -1, double radius = 0) {
  SurfaceIndex surface;
  EXPECT_TRUE(SurfaceIndex::Build(V, F, &surface).ok());
  std::vector<double> d;
  for (int v = 0; v < r.scan_in_head.rows(); ++v) {
    if (around >= 0 && (r.scan_in_head.row(v) - V.row(around)).norm() > radius) continue;
    d.push_back(surface.Closest(r.scan_in_head.row(v).transpose()).distance);
  }
  std::sort(d.begin(), d.end());
  return d[d.size() / 2];
}

// How far the fit's own scan -> head similarity puts the scan's vertices from scan_in_head (mm).
double ScanToHeadMismatch(const Mesh& scan, const ScanHead& r) {
  const Eigen::MatrixXd mapped =
      (scan.V * r.scan_to_head.topLeftCorner<3, 3>().transpose()).rowwise() +
      r.scan_to_head.topRightCorner<3, 1>().transpose();
  return (mapped - r.scan_in_head).cwiseAbs().maxCoeff();
}

TEST_F(RangeFit, OptionDefaultsPassTheirCheckAndBadOnesFail) {
  EXPECT_TRUE(ScanFitOptions().Check().ok());
  ScanFitOptions o;
  o.depths.neighbours = 0;
  EXPECT_FALSE(o.Check().ok());
  o = ScanFitOptions();
  o.refine.smoothness = -1;
  EXPECT_FALSE(o.Check().ok());
}

TEST_F(RangeFit, FullScanOfAKnownSubjectComesBack) {
  RandomSubject subject;
  ASSERT_TRUE(generator_.Make(3, {}, &subject).ok());
  // Scan units: 50 mm each, somewhere else.
  const Mesh scan =
      SyntheticScan(subject.mesh, 0.02, Eigen::Matrix3d::Identity(), {1, -2, 0.5}, false);
  ScanHead r;
  Status s = fitter_->Run(scan, &r);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_FALSE(r.summary.orientation_searched);
  EXPECT_TRUE(r.summary.covers_back);
  EXPECT_GT(r.summary.front_depths, 20);
  EXPECT_GT(r.summary.reliable_points, 30);
  EXPECT_GT(r.summary.fine_vertices, 200);
  // The scale the fit found: about 50 mm per scan unit (the generic head's size sets the mm).
  const double mm_per_unit = r.head.to_generic.scale * r.scan_to_frame.scale;
  EXPECT_NEAR(mm_per_unit, 50.0, 5.0);
  EXPECT_LT(ScanToHeadMismatch(scan, r), 1e-9);
  // The surface comes onto the scan, stage by stage.
  const Eigen::MatrixXi& F = head_->mesh.F;
  const double coarse = ScanToHead(r, r.coarse, F), fitted = ScanToHead(r, r.head.mesh.V, F);
  EXPECT_LT(fitted, 0.4);  // mm
  EXPECT_LT(fitted, 0.3 * coarse);
  // Vertex for vertex the head is the subject's shape, far closer than the generic head.
  EXPECT_LT(Median(r.head.mesh.V, subject.mesh.V), 0.85 * Median(head_->mesh.V, subject.mesh.V));
  EXPECT_LT(Median(r.coarse, subject.mesh.V), 0.75 * Median(head_->mesh.V, subject.mesh.V));
  EXPECT_LT(FaceMedian(r.head.mesh.V, subject.mesh.V), 3.0);  // mm
  // Eyes keep their generic shape: moved and scaled only.
  const std::vector<int> eye = PartVertices(head_->mesh, {"eye_l"});
  auto ratio = [&](int i, int j) {
    return (r.head.mesh.V.row(eye[i]) - r.head.mesh.V.row(eye[j])).norm() /
           (head_->mesh.V.row(eye[i]) - head_->mesh.V.row(eye[j])).norm();
  };
  EXPECT_NEAR(ratio(0, static_cast<int>(eye.size()) - 1),
              ratio(1, static_cast<int>(eye.size()) / 2), 1e-6);
  // The texture comes from the scan's own colours.
  EXPECT_GT(r.head.texture.photo_coverage, 0.5);
}

TEST_F(RangeFit, FrontOnlyScanKeepsTheFaceAndTakesTheBackFromTheRelation) {
  RandomSubject subject;
  ASSERT_TRUE(generator_.Make(5, {}, &subject).ok());
  const Mesh scan = SyntheticScan(subject.mesh, 0.02, Eigen::Matrix3d::Identity(), {0, 0, 0}, true);
  ScanHead r;
  Status s = fitter_->Run(scan, &r);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_TRUE(r.summary.open_scan);
  EXPECT_FALSE(r.summary.covers_back);
  EXPECT_GT(r.summary.side_points_dropped, 3);  // the back of the head is not in the scan
  const Eigen::MatrixXi& F = head_->mesh.F;
  EXPECT_LT(ScanToHead(r, r.head.mesh.V, F), 0.4);
  // The face (what the scan shows) vertex for vertex; the back of the head only follows the
  // typical-face relation.
  // Vertex for vertex (a feature's vertex at that feature) the face stays within detection
  // accuracy of the subject: the 3D features of a front view are as good as the photo path's.
  EXPECT_LT(FaceMedian(r.head.mesh.V, subject.mesh.V), 4.0);  // mm
}

TEST_F(RangeFit, ScanInOtherAxesIsTurnedBack) {
  RandomSubject subject;
  ASSERT_TRUE(generator_.Make(3, {}, &subject).ok());
  // z up, face toward -y (a common scanner convention): rotate +90 degrees about x.
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Mesh scan = SyntheticScan(subject.mesh, 0.02, R, {0, 0, 0}, false);
  ScanHead r;
  Status s = fitter_->Run(scan, &r);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_TRUE(r.summary.orientation_searched);
  EXPECT_TRUE((r.summary.orientation * R).isApprox(Eigen::Matrix3d::Identity(), 1e-6))
      << r.summary.orientation;
  EXPECT_LT(ScanToHeadMismatch(scan, r), 1e-9);
  EXPECT_LT(ScanToHead(r, r.head.mesh.V, head_->mesh.F), 0.4);
  EXPECT_LT(Median(r.head.mesh.V, subject.mesh.V), 0.85 * Median(head_->mesh.V, subject.mesh.V));
}

TEST_F(RangeFit, RolledHeadIsTurnedUpright) {
  RandomSubject subject;
  ASSERT_TRUE(generator_.Make(3, {}, &subject).ok());
  const double degrees = 8;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(degrees * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Mesh scan = SyntheticScan(subject.mesh, 0.02, R, {0, 0, 0}, false);
  ScanHead r;
  Status s = fitter_->Run(scan, &r);
  ASSERT_TRUE(s.ok()) << s.message();
  // The found orientation undoes the roll.
  const Eigen::AngleAxisd left(r.summary.orientation * R);
  EXPECT_LT(std::abs(left.angle()) * 180 / M_PI, 2.0) << r.summary.roll_degrees;
  EXPECT_LT(ScanToHeadMismatch(scan, r), 1e-9);
  // Measured: 2.30 mm against the generic head's 2.70 (2.27 before the feature stage's snakes and
  // the profile marks).
  EXPECT_LT(Median(r.head.mesh.V, subject.mesh.V), 0.86 * Median(head_->mesh.V, subject.mesh.V));
}

TEST_F(RangeFit, MalformedScansAreRefused) {
  ScanHead r;
  EXPECT_EQ(fitter_->Run(Mesh(), &r).code(), StatusCode::kInputError);
  RandomSubject subject;
  ASSERT_TRUE(generator_.Make(1, {}, &subject).ok());
  Mesh scan = SyntheticScan(subject.mesh, 1, Eigen::Matrix3d::Identity(), {0, 0, 0}, false);
  scan.V(3, 1) = std::nan("");
  EXPECT_EQ(fitter_->Run(scan, &r).code(), StatusCode::kInputError);
  scan = SyntheticScan(subject.mesh, 1, Eigen::Matrix3d::Identity(), {0, 0, 0}, false);
  scan.F(0, 0) = static_cast<int>(scan.V.rows());
  EXPECT_EQ(fitter_->Run(scan, &r).code(), StatusCode::kInputError);
}

TEST_F(RangeFit, SomethingThatIsNotAHeadIsReportedNotFitted) {
  Mesh box = testing::MakeTwoPartTexturedMesh();
  ScanHead r;
  const Status s = fitter_->Run(box, &r);
  EXPECT_EQ(s.code(), StatusCode::kProcessingError);
  EXPECT_NE(s.message().find("no frontal face"), std::string::npos) << s.message();
}

TEST_F(RangeFit, LeePerrySmithScansFitTheirSurface) {
  const std::string data = testing::SharedDataDir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent: LPS scans not tried";
  const std::string dir = data + "/scans/lee-perry-smith/";
  for (const std::string name : {"lps_front_scan", "lps_full_scan"}) {
    Mesh scan;
    ASSERT_TRUE(ReadMesh(dir + name + ".wrl", &scan).ok());
    ScanHead r;
    Status s = fitter_->Run(scan, &r);
    ASSERT_TRUE(s.ok()) << name << ": " << s.message();
    EXPECT_FALSE(r.summary.orientation_searched) << name;
    EXPECT_EQ(r.summary.covers_back, name == "lps_full_scan") << name;
    // Half of the scan's face (within 100 mm of the nose tip, the generic head's millimetres)
    // lies within 0.3 mm of the head (0.8 mm for the full scan, whose ears, neck, hidden surfaces
    // and closed eyes the head does not follow: its lids stay open over the eyeballs).
    const int nose = head_->points[head_->FindPoint("nose_tip")].vertex;
    EXPECT_LT(ScanToHead(r, r.head.mesh.V, head_->mesh.F, nose, 100),
              name == "lps_full_scan" ? 0.8 : 0.3)
        << name;
    EXPECT_GT(r.head.texture.photo_coverage, name == "lps_full_scan" ? 0.5 : 0.3) << name;
  }
}

TEST(ScanIndex, InverseSquareDistanceAndClosestPoints) {
  EXPECT_DOUBLE_EQ(InverseSquareDistance({1, 1}, {2, 4}), 3);
  EXPECT_DOUBLE_EQ(InverseSquareDistance({1, 4}, {0, 5}), 1);  // weights 1 and 1/4
  EXPECT_DOUBLE_EQ(InverseSquareDistance({0, 4}, {7, 5}), 7);  // a sample exactly there
  // A unit square of two triangles at z = 0: closest points above, beside and on its edge.
  Eigen::MatrixXd V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  Eigen::MatrixXi F(2, 3);
  F << 0, 1, 2, 0, 2, 3;
  SurfaceIndex s;
  ASSERT_TRUE(SurfaceIndex::Build(V, F, &s).ok());
  SurfaceIndex::Hit h = s.Closest({0.3, 0.6, 2});
  EXPECT_NEAR(h.distance, 2, 1e-12);
  EXPECT_TRUE(h.point.isApprox(Eigen::Vector3d(0.3, 0.6, 0)));
  EXPECT_NEAR(std::abs(h.normal.z()), 1, 1e-12);
  EXPECT_FALSE(h.on_boundary);
  h = s.Closest({2, 0.5, 0});  // beyond the edge x = 1
  EXPECT_NEAR(h.distance, 1, 1e-12);
  EXPECT_TRUE(h.on_boundary);
  EXPECT_TRUE(s.BoundaryVertex(0));
  std::vector<int> near;
  s.Within({0, 0, 0}, 1.01, &near);
  std::sort(near.begin(), near.end());
  EXPECT_EQ(near, (std::vector<int>{0, 1, 3}));
  PlanarNeighbours p;
  Eigen::MatrixX2d P(3, 2);
  P << 0, 0, 5, 0, 1, 1;
  p.Build(P);
  std::vector<int> idx;
  std::vector<double> d2;
  p.Find({0.9, 0.9}, 2, &idx, &d2);
  ASSERT_EQ(idx.size(), 2u);
  EXPECT_EQ(idx[0], 2);
  EXPECT_EQ(idx[1], 0);
  EXPECT_NEAR(d2[0], 0.02, 1e-12);
}

}  // namespace
}  // namespace headclone
