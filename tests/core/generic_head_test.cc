// The committed generic head (generic_models/) is what every clone is made from: these tests hold
// it to the properties issue #3 asks for.
#include "core/generic_head.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <set>

#include "core/mesh_checks.h"
#include "support/fixtures.h"

namespace headclone {
namespace {
namespace fs = std::filesystem;

class GenericHeadTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    head_ = new GenericHead;
    Status s = LoadGenericHead(DefaultGenericModelsFolder(), head_);
    ASSERT_TRUE(s.ok()) << s.message();
  }
  static void TearDownTestSuite() { delete head_; }
  static std::vector<int> FacesOf(std::initializer_list<const char*> parts) {
    std::vector<int> faces;
    for (const char* name : parts) {
      const int p = head_->mesh.FindPart(name);
      EXPECT_GE(p, 0) << name;
      for (int f = 0; f < head_->mesh.num_faces(); ++f)
        if (head_->mesh.face_part[f] == p) faces.push_back(f);
    }
    return faces;
  }
  static GenericHead* head_;
};
GenericHead* GenericHeadTest::head_ = nullptr;

TEST_F(GenericHeadTest, HasEveryPartWithinTheVertexBudget) {
  const Mesh& m = head_->mesh;
  EXPECT_GE(m.num_vertices(), 1200);
  EXPECT_LE(m.num_vertices(), 5000);
  for (const char* part : {"skin", "hair", "eye_l", "eye_r", "teeth_upper", "teeth_lower"}) {
    const int p = m.FindPart(part);
    ASSERT_GE(p, 0) << part;
    EXPECT_GT(m.PartFaceCount(p), 50) << part;
  }
  EXPECT_TRUE(m.has_uvs());
  // Eye and teeth textures come with the model.
  EXPECT_FALSE(m.materials[m.parts[m.FindPart("eye_l")].material].texture.empty());
  EXPECT_FALSE(m.materials[m.parts[m.FindPart("teeth_upper")].material].texture.empty());
}

TEST_F(GenericHeadTest, SkinIsOneOrientedManifoldOpenAtNeckEyesAndMouth) {
  const std::vector<int> faces = FacesOf({"skin", "hair"});
  const TopologyReport r = AnalyzeTopology(head_->mesh.F, faces);
  EXPECT_TRUE(r.manifold());
  EXPECT_TRUE(r.oriented());
  EXPECT_EQ(r.components, 1);
  ASSERT_EQ(r.boundary_loops.size(), 4u);  // neck, two eye openings, mouth line
  // The outward orientation encloses a positive volume once the openings are ignored.
  EXPECT_GT(SignedVolume(head_->mesh.V, head_->mesh.F, faces), 1e6);
  // One boundary loop lies at the bottom of the neck, the lowest part of the model.
  const double ymin = head_->mesh.V.col(1).minCoeff();
  int at_bottom = 0;
  for (const auto& loop : r.boundary_loops) {
    bool all_low = true;
    for (int v : loop) all_low &= head_->mesh.V(v, 1) < ymin + 1.0;
    at_bottom += all_low;
  }
  EXPECT_EQ(at_bottom, 1);
}

TEST_F(GenericHeadTest, EyesAndTeethAreClosedSurfaces) {
  for (const char* part : {"eye_l", "eye_r", "teeth_upper", "teeth_lower"}) {
    const TopologyReport r = AnalyzeTopology(head_->mesh.F, FacesOf({part}));
    EXPECT_TRUE(r.manifold()) << part;
    EXPECT_TRUE(r.oriented()) << part;
    EXPECT_TRUE(r.boundary_loops.empty()) << part;
    EXPECT_GT(SignedVolume(head_->mesh.V, head_->mesh.F, FacesOf({part})), 0) << part;
  }
}

TEST_F(GenericHeadTest, NoPartIntersectsItselfOrAnother) {
  const auto hits = FindSelfIntersections(head_->mesh.V, head_->mesh.F);
  EXPECT_TRUE(hits.empty()) << hits.size() << " intersecting face pairs, first " << hits[0].first
                            << " and " << hits[0].second;
}

TEST_F(GenericHeadTest, IsSymmetricAboutTheMidplane) {
  const Eigen::MatrixXd& V = head_->mesh.V;
  std::vector<int> order(V.rows());
  for (int i = 0; i < V.rows(); ++i) order[i] = i;
  double worst = 0;
  for (int i = 0; i < V.rows(); ++i) {
    Eigen::RowVector3d m = V.row(i);
    m.x() = -m.x();
    double best = 1e300;
    for (int j = 0; j < V.rows(); ++j) best = std::min(best, (V.row(j) - m).squaredNorm());
    worst = std::max(worst, std::sqrt(best));
  }
  EXPECT_LT(worst, 1e-3);  // mm, the precision of the VRML file
}

TEST_F(GenericHeadTest, HasProportionsOfAnAdultHead) {
  const BoundingBox b = ComputeBoundingBox(head_->mesh.V);
  auto y = [&](const char* n) { return head_->PointPosition(head_->FindPoint(n)).y(); };
  auto x = [&](const char* n) { return head_->PointPosition(head_->FindPoint(n)).x(); };
  // Vertex to chin (head height), nasion to chin (face height), eye and mouth widths, in mm.
  EXPECT_NEAR(y("head_top") - y("chin_bottom"), 232, 12);
  EXPECT_NEAR(y("nasion") - y("chin_bottom"), 121, 8);
  EXPECT_NEAR(x("eye_outer_corner_l") - x("eye_outer_corner_r"), 90, 4);
  EXPECT_NEAR(x("eye_inner_corner_l") - x("eye_inner_corner_r"), 34, 4);
  EXPECT_NEAR(x("lip_corner_l") - x("lip_corner_r"), 55, 6);
  EXPECT_NEAR(x("nose_wing_l") - x("nose_wing_r"), 35, 4);
  EXPECT_NEAR(y("nasion") - y("subnasale"), 53, 4);
  EXPECT_NEAR(b.extent().z(), 215, 20);  // nose tip to back of the head
  EXPECT_GT(head_->PointPosition(head_->FindPoint("nose_tip")).z(),
            head_->PointPosition(head_->FindPoint("lip_upper_mid")).z());
}

TEST_F(GenericHeadTest, FeaturePointsAreBoundAndMirrored) {
  const auto& pts = head_->points;
  EXPECT_GE(pts.size(), 150u);
  EXPECT_LE(pts.size(), 175u);
  std::set<std::string> fdps;
  for (const auto& p : pts) {
    ASSERT_GE(p.vertex, 0) << p.name;
    // Bound to a vertex of the part it names.
    bool in_part = false;
    const int part = head_->mesh.FindPart(p.part);
    for (int f = 0; f < head_->mesh.num_faces() && !in_part; ++f) {
      if (head_->mesh.face_part[f] != part &&
          !(p.part == "skin" && head_->mesh.parts[head_->mesh.face_part[f]].name == "hair"))
        continue;
      in_part = head_->mesh.F.row(f).cwiseEqual(p.vertex).any();
    }
    EXPECT_TRUE(in_part) << p.name << " is not on part " << p.part;
    if (!p.fdp.empty()) {
      EXPECT_TRUE(fdps.insert(p.fdp).second) << "FDP " << p.fdp << " used twice";
    }
    const Eigen::Vector3d pos = head_->PointPosition(head_->FindPoint(p.name));
    if (p.mirror.empty()) {
      EXPECT_NEAR(pos.x(), 0.0, 1e-3) << p.name << " has no mirror but is off the midline";
    } else {
      const int mi = head_->FindPoint(p.mirror);
      ASSERT_GE(mi, 0);
      EXPECT_EQ(head_->points[mi].mirror, p.name);
      const Eigen::Vector3d q = head_->PointPosition(mi);
      EXPECT_LT((q - Eigen::Vector3d(-pos.x(), pos.y(), pos.z())).norm(), 1e-3) << p.name;
      EXPECT_EQ(p.name.back() == 'l', pos.x() > 0)
          << p.name << ": _l points lie at +x (the subject's left)";
    }
    // Rules of paper 2.3: front-only points give x and y, side-only points y and z.
    if (p.view == FeatureView::kFront) {
      EXPECT_TRUE(p.side_coords.empty()) << p.name;
    }
    if (p.view == FeatureView::kSide) {
      EXPECT_TRUE(p.front_coords.empty()) << p.name;
    }
    if (p.group == "ears" && p.view == FeatureView::kBoth) {
      EXPECT_EQ(p.side_coords, "yz") << p.name;
    }
  }
  for (const char* fdp :
       {"2.1", "2.2", "2.3", "3.5", "3.6", "8.3", "8.4", "9.3", "9.15", "4.1", "10.1", "11.4"})
    EXPECT_TRUE(fdps.count(fdp)) << "FDP " << fdp << " missing";
}

TEST_F(GenericHeadTest, WireframeContoursRunInTheirDocumentedOrder) {
  auto pos = [&](const std::string& n) { return head_->PointPosition(head_->FindPoint(n)); };
  auto contour = [&](const Wireframe& w, const std::string& name) -> const Contour& {
    for (const auto& c : w.contours)
      if (c.name == name) return c;
    ADD_FAILURE() << "no contour " << name;
    return w.contours.front();
  };
  // Open front contours run from the subject's right (x < 0) to the left, through the midline.
  for (const char* name : {"face_outline", "hair_silhouette", "hairline"}) {
    const Contour& c = contour(head_->front, name);
    EXPECT_FALSE(c.closed);
    EXPECT_LT(pos(c.nodes.front()).x(), 0) << name;
    EXPECT_GT(pos(c.nodes.back()).x(), 0) << name;
    EXPECT_NEAR(pos(c.nodes[c.nodes.size() / 2]).x(), 0, 1e-3) << name;
  }
  // Eyes: closed, inner corner first, upper lid above the lower lid.
  for (const char* name : {"eye_l", "eye_r"}) {
    const Contour& c = contour(head_->front, name);
    ASSERT_EQ(c.nodes.size(), 8u);
    EXPECT_TRUE(c.closed);
    for (int k = 1; k <= 3; ++k) EXPECT_GT(pos(c.nodes[k]).y(), pos(c.nodes[8 - k]).y()) << name;
    EXPECT_LT(std::abs(pos(c.nodes[0]).x()), std::abs(pos(c.nodes[4]).x())) << name;
  }
  // The profile runs down the face: y never increases from the top of the head to the throat.
  const Contour& profile = contour(head_->side, "profile");
  for (size_t k = 1; k < profile.nodes.size(); ++k)
    EXPECT_LE(pos(profile.nodes[k]).y(), pos(profile.nodes[k - 1]).y() + 1e-6) << profile.nodes[k];
  for (size_t k = 0; k < profile.nodes.size(); ++k) EXPECT_NEAR(pos(profile.nodes[k]).x(), 0, 1e-3);
  // The side wireframe shows the subject's left side.
  for (const auto& n : contour(head_->side, "ear").nodes) EXPECT_GT(pos(n).x(), 0) << n;
}

TEST_F(GenericHeadTest, AnimationStructureIsComplete) {
  std::set<std::string> names;
  for (const auto& m : head_->mpas) {
    names.insert(m.name);
    EXPECT_LT(m.min, m.max) << m.name;
    if (m.kind == "displace") {
      EXPECT_FALSE(m.vertices.empty()) << m.name;
    } else {
      for (const auto& r : m.rotations) EXPECT_FALSE(r.vertices.empty()) << m.name;
    }
  }
  for (const char* n : {"open_jaw",
                        "raise_cornerlip_l",
                        "raise_cornerlip_r",
                        "stretch_cornerlip_l",
                        "stretch_cornerlip_r",
                        "pucker_lips",
                        "press_lips",
                        "raise_upper_lip",
                        "lower_lower_lip",
                        "puff_cheek_l",
                        "puff_cheek_r",
                        "raise_inner_brow_l",
                        "raise_inner_brow_r",
                        "raise_outer_brow_l",
                        "raise_outer_brow_r",
                        "squeeze_brows",
                        "close_upper_lid_l",
                        "close_upper_lid_r",
                        "close_lower_lid_l",
                        "close_lower_lid_r",
                        "wrinkle_nose",
                        "look_left",
                        "look_right",
                        "look_up",
                        "look_down"})
    EXPECT_TRUE(names.count(n)) << "missing MPA " << n;
  // FAPU of an adult face (mm).
  EXPECT_NEAR(head_->fapu0.at("ES0"), 63, 3);
  EXPECT_NEAR(head_->fapu0.at("MW0"), 55, 7);
  EXPECT_GT(head_->fapu0.at("IRISD0"), 5);
  EXPECT_GT(head_->fapu0.at("ENS0"), 30);
  EXPECT_GT(head_->fapu0.at("MNS0"), 12);
  std::set<int> faps;
  for (const auto& f : head_->fap_mappings) faps.insert(f.fap);
  for (int fap :
       {3, 4, 5, 6, 7, 12, 13, 19, 20, 21, 22, 23, 25, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40})
    EXPECT_TRUE(faps.count(fap)) << "FAP " << fap << " unmapped";
}

TEST_F(GenericHeadTest, RaisingALipCornerMovesOnlyTheMouthRegionUp) {
  for (const auto& m : head_->mpas) {
    if (m.name != "raise_cornerlip_l") continue;
    const Eigen::Vector3d corner = head_->PointPosition(head_->FindPoint("lip_corner_l"));
    for (size_t i = 0; i < m.vertices.size(); ++i) {
      EXPECT_LT((head_->mesh.V.row(m.vertices[i]).transpose() - corner).norm(), 45.0);
      EXPECT_GE(m.displacements[i].y(), 0.0);
    }
  }
}

// The generator is deterministic and the committed files are what it writes today.
TEST(GenericHeadGenerator, WritesTheCommittedFilesByteForByte) {
  testing::TempDir a, b;
  for (const auto* dir : {&a, &b}) {
    const std::string cmd =
        std::string(HEADCLONE_MAKE_GENERIC_HEAD) + " " + dir->dir().string() + " > /dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
  }
  int compared = 0;
  for (const auto& e : fs::directory_iterator(a.dir())) {
    const std::string name = e.path().filename().string();
    const std::string first = testing::ReadText(e.path().string());
    EXPECT_TRUE(first == testing::ReadText(b.path(name))) << name << " differs between two runs";
    const std::string committed =
        testing::ReadText((fs::path(DefaultGenericModelsFolder()) / name).string());
    EXPECT_TRUE(first == committed)
        << "generic_models/" << name
        << " is stale: run `cmake --build build --target generic_models`";
    ++compared;
  }
  EXPECT_GE(compared, 6);
}

}  // namespace
}  // namespace headclone
