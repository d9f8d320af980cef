#include "synth/random_subject.h"

#include <gtest/gtest.h>

#include "core/mesh_checks.h"
#include "points/feature_points_3d.h"
#include "support/generic_head_suite.h"

namespace headclone {
namespace {

class Subjects : public testing::GenericHeadSuite {};

TEST_F(Subjects, OptionDefaultsPassTheirCheck) { EXPECT_TRUE(RandomSubjectOptions().Check().ok()); }

TEST_F(Subjects, SameSeedGivesTheSameSubjectAndOtherSeedsDiffer) {
  RandomSubject a, b, c;
  ASSERT_TRUE(generator_->Make(7, {}, &a).ok());
  ASSERT_TRUE(generator_->Make(7, {}, &b).ok());
  ASSERT_TRUE(generator_->Make(8, {}, &c).ok());
  EXPECT_EQ(a.mesh.V, b.mesh.V);
  const double diff = (a.mesh.V - c.mesh.V).rowwise().norm().mean();
  EXPECT_GT(diff, 1.0);  // mm
  EXPECT_LT(diff, 25.0);
}

TEST_F(Subjects, ZeroVariationReproducesTheGenericHead) {
  RandomSubjectOptions none;
  none.variation = 0;
  none.asymmetry_mm = 0;
  RandomSubject s;
  ASSERT_TRUE(generator_->Make(3, none, &s).ok());
  EXPECT_LE((s.mesh.V - head_->mesh.V).cwiseAbs().maxCoeff(), 1e-6);
}

TEST_F(Subjects, SubjectsStayCleanHeadsWithTheirFeaturePointsOnTheMesh) {
  for (unsigned seed : {1u, 2u, 3u}) {
    RandomSubject s;
    ASSERT_TRUE(generator_->Make(seed, {}, &s).ok());
    const auto hits = FindSelfIntersections(s.mesh.V, s.mesh.F, {}, 5);
    EXPECT_TRUE(hits.empty()) << "seed " << seed << ": parts "
                              << (hits.empty()
                                      ? ""
                                      : s.mesh.parts[s.mesh.face_part[hits[0].first]].name +
                                            " and " +
                                            s.mesh.parts[s.mesh.face_part[hits[0].second]].name);
    for (size_t i = 0; i < head_->points.size(); ++i)
      EXPECT_EQ(s.feature_points.row(i), s.mesh.V.row(head_->points[i].vertex));
    // The eyes keep their generic shape: an exact scaled and translated copy.
    for (const char* part : {"eye_l", "teeth_lower"}) {
      const std::vector<int> unique = PartVertices(s.mesh, {part});
      Eigen::MatrixXd G(unique.size(), 3), S(unique.size(), 3);
      int k = 0;
      for (int v : unique) {
        G.row(k) = head_->mesh.V.row(v);
        S.row(k++) = s.mesh.V.row(v);
      }
      const Similarity fit = FitScaleTranslation(G, S);
      EXPECT_LE((fit.Apply(G) - S).cwiseAbs().maxCoeff(), 1e-9) << part;
      EXPECT_NEAR(fit.scale, 1.0, 0.2) << part;
    }
  }
}

}  // namespace
}  // namespace headclone
