// The photo texture on synthetic subjects with a known appearance: a subject coloured by a 3D
// pattern is photographed, cloned, and every surface point of the clone must show, through its
// texture coordinates, the colour the photos recorded at the same point of the subject.
#include "texture/photo_texture.h"
#include "core/image.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "pipeline/photo_pipeline.h"
#include "support/generic_head_suite.h"
#include "synth/subject_photos.h"

namespace headclone {
namespace {

class PhotoTextureTest : public testing::GenericHeadSuite {
 protected:
  static void SetUpTestSuite() {
    GenericHeadSuite::SetUpTestSuite();
    PhotoPipelineOptions o;
    o.texture.size = 1024;
    ASSERT_TRUE(PhotoPipeline::Create(*head_, o, &pipeline_).ok());
  }
  static void TearDownTestSuite() {
    pipeline_.reset();
    GenericHeadSuite::TearDownTestSuite();
  }

  // A subject whose skin carries a smooth 3D colour pattern (period ~40 mm), so that a texture
  // registered to the wrong place shows.
  static RandomSubject PatternedSubject(unsigned seed) {
    RandomSubject s;
    EXPECT_TRUE(generator_->Make(seed, {}, &s).ok());
    s.mesh.C.resize(s.mesh.num_vertices(), 3);
    for (int v = 0; v < s.mesh.num_vertices(); ++v) {
      const Eigen::Vector3d p = s.mesh.V.row(v).transpose();
      const double a = 0.5 + 0.5 * std::sin(p.x() / 7.0) * std::cos(p.y() / 6.0);
      const double b = 0.5 + 0.5 * std::sin((p.z() + p.y()) / 8.0);
      s.mesh.C.row(v) << 0.55 + 0.35 * a, 0.4 + 0.3 * b, 0.35 + 0.2 * a * b;
    }
    for (Material& m : s.mesh.materials) m.base_color = {1, 1, 1};
    return s;
  }

  static inline std::unique_ptr<PhotoPipeline> pipeline_;
};

// Colour of a mesh's texture at corner j of face f.
Eigen::Vector3f TextureAt(const Mesh& m, int f, int j) {
  const Image& tex = m.materials[m.parts[m.face_part(f)].material].texture;
  const Eigen::Vector2d uv = m.UV.row(m.FUV(f, j)).transpose();
  const double x = uv.x() * tex.width, y = (1 - uv.y()) * tex.height;
  return {tex.Sample(x, y, 0), tex.Sample(x, y, 1), tex.Sample(x, y, 2)};
}

TEST_F(PhotoTextureTest, OptionChecksRefuseNonsense) {
  EXPECT_TRUE(PhotoTextureOptions().Check().ok());
  PhotoTextureOptions o;
  o.size = 100;
  EXPECT_FALSE(o.Check().ok());
  o = PhotoTextureOptions();
  o.min_view_cosine = 1.5;
  EXPECT_FALSE(o.Check().ok());
}

TEST_F(PhotoTextureTest, KnownSubjectComesBackWithItsAppearance) {
  const RandomSubject subject = PatternedSubject(2);
  SubjectPhotos photos;
  ASSERT_TRUE(RenderSubjectPhotos(pipeline_->renderer(), subject.mesh, 1024, &photos).ok());
  PhotoHead r;
  ASSERT_TRUE(pipeline_->Run(photos.front, photos.side, &r).ok());
  const Mesh& clone = r.mesh;
  ASSERT_TRUE(clone.has_uvs());
  ASSERT_TRUE(clone.has_texture());

  // Visibility of the subject's vertices in each photo (depth test against its own render).
  RenderResult front_depth, side_depth;
  RenderOptions ro;
  ASSERT_TRUE(
      pipeline_->renderer()->Render(subject.mesh, photos.front_camera, ro, &front_depth).ok());
  ASSERT_TRUE(pipeline_->renderer()->Render(subject.mesh, photos.side_camera, ro, &side_depth).ok());
  const Eigen::MatrixXd N = ComputeVertexNormals(subject.mesh.V, subject.mesh.F);
  const int skin = clone.FindPart("skin");
  double se[2] = {0, 0};
  int n[2] = {0, 0};
  for (int f = 0; f < clone.num_faces(); ++f) {
    if (clone.face_part(f) != skin) continue;
    for (int j = 0; j < 3; ++j) {
      const int v = clone.F(f, j);
      const Eigen::Vector3d p = subject.mesh.V.row(v).transpose();
      // Front photo for points facing the front camera, side photo for the subject's left.
      for (int view = 0; view < 2; ++view) {
        const Camera& cam = view == 0 ? photos.front_camera : photos.side_camera;
        const RenderResult& depth = view == 0 ? front_depth : side_depth;
        const Image& photo = view == 0 ? photos.front : photos.side;
        const double facing = view == 0 ? N(v, 2) : N(v, 0);
        if (facing < 0.7) continue;
        const Eigen::Vector2d px = cam.Project(p);
        const int x = static_cast<int>(px.x()), y = static_cast<int>(px.y());
        if (x < 0 || y < 0 || x >= depth.width || y >= depth.height) continue;
        if (std::abs(depth.DepthAt(x, y) - cam.Depth(p)) > 1.0) continue;  // hidden
        const Eigen::Vector3f want(photo.Sample(px.x(), px.y(), 0), photo.Sample(px.x(), px.y(), 1),
                                   photo.Sample(px.x(), px.y(), 2));
        se[view] += (TextureAt(clone, f, j) - want).squaredNorm() / 3;
        ++n[view];
      }
    }
  }
  ASSERT_GT(n[0], 2000);
  ASSERT_GT(n[1], 1000);
  const double psnr_front = 10 * std::log10(n[0] / se[0]);
  const double psnr_side = 10 * std::log10(n[1] / se[1]);
  // The clone's shape is off by about 2 mm (median) and the pattern changes by up to ~0.1 per mm,
  // so a perfectly registered texture still differs by a few hundredths: ~25 dB. A texture taken
  // from the wrong place (a mirrored side, a shifted piece, a swapped axis) falls below 15 dB.
  EXPECT_GT(psnr_front, 22.0);
  EXPECT_GT(psnr_side, 20.0);
  RecordProperty("psnr_front_db", std::to_string(psnr_front));
  RecordProperty("psnr_side_db", std::to_string(psnr_side));

  // Coverage and seam figures of the stage itself.
  EXPECT_GT(r.texture.photo_coverage, 0.85);
  EXPECT_LT(r.texture.seam_gradient_ratio, 1.5);
}

TEST_F(PhotoTextureTest, NoFaceTakesCoordinatesFromTwoPieces) {
  SubjectPhotos photos;
  ASSERT_TRUE(RenderSubjectPhotos(pipeline_->renderer(), head_->mesh, 768, &photos).ok());
  PhotoHead r;
  ASSERT_TRUE(pipeline_->Run(photos.front, photos.side, &r).ok());
  const Mesh& m = r.mesh;
  const int skin = m.FindPart("skin"), hair = m.FindPart("hair");
  double worst_ratio = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    if (m.face_part(f) != skin && m.face_part(f) != hair) continue;
    Eigen::Vector2d uv[3];
    for (int j = 0; j < 3; ++j) {
      uv[j] = m.UV.row(m.FUV(f, j)).transpose();
      ASSERT_GE(uv[j].minCoeff(), 0.0);
      ASSERT_LE(uv[j].maxCoeff(), 1.0);
    }
    // Texture extent against 3D extent: a face spanning the back seam would jump across the
    // whole mosaic (ratio ~ 100x the usual).
    double e3 = 0, e2 = 0;
    for (int j = 0; j < 3; ++j) {
      e3 = std::max(e3, (m.V.row(m.F(f, j)) - m.V.row(m.F(f, (j + 1) % 3))).norm());
      e2 = std::max(e2, (uv[j] - uv[(j + 1) % 3]).norm());
    }
    worst_ratio = std::max(worst_ratio, e2 / std::max(e3, 1e-6));
  }
  // The mosaic is ~450 mm wide: 1/450 per mm; stretched side faces reach a few times that.
  EXPECT_LT(worst_ratio, 0.03);
  // Eyes and teeth keep their own textures.
  for (const char* part : {"eye_l", "teeth_upper"}) {
    const int p = m.FindPart(part);
    ASSERT_GE(p, 0);
    EXPECT_FALSE(m.materials[m.parts[p].material].texture.empty()) << part;
  }
}

TEST_F(PhotoTextureTest, RerenderWithThePhotoCameraReproducesTheFrontPhoto) {
  const RandomSubject subject = PatternedSubject(4);
  SubjectPhotos photos;
  ASSERT_TRUE(RenderSubjectPhotos(pipeline_->renderer(), subject.mesh, 1024, &photos).ok());
  PhotoHead r;
  ASSERT_TRUE(pipeline_->Run(photos.front, photos.side, &r).ok());
  // The clone in the photo's frame, seen by the normalization's camera, unlit.
  Mesh m = r.mesh;
  m.V = (m.V.rowwise() - r.to_generic.translation.transpose()) / r.to_generic.scale;
  const ViewFrame& fr = r.photos.front_frame;
  Camera cam;
  cam.width = fr.width, cam.height = fr.height;
  cam.pixels_per_unit = 1 / fr.mm_per_pixel;
  const Eigen::Vector2d c = fr.ToModel({fr.width / 2.0, fr.height / 2.0});
  cam.center = {c.x(), c.y(), 0};
  RenderOptions flat;
  flat.ambient = 1, flat.diffuse = 0;
  RenderResult rr;
  ASSERT_TRUE(pipeline_->renderer()->Render(m, cam, flat, &rr).ok());
  // Face region: skin faces inside the outer eye corners' width and between brows and chin.
  Image mask(rr.width, rr.height, 1, 0.f);
  const auto& lm = r.photos.front_m.landmarks;
  for (int y = static_cast<int>(lm[19].y()); y < static_cast<int>(lm[8].y()); ++y)
    for (int x = static_cast<int>(lm[36].x()); x < static_cast<int>(lm[45].x()); ++x)
      if (x >= 0 && y >= 0 && x < rr.width && y < rr.height && rr.Covered(x, y))
        mask.at(x, y, 0) = 1;
  const ImageFidelity fid = CompareImages(rr.color, r.photos.front, mask);
  { Mesh mm = r.mesh; RenderResult r2; Camera sc = photos.side_camera; pipeline_->renderer()->Render(mm, FrameBox(ComputeBoundingBox(mm.V), View::kSide, 1024,1024,1.12), flat, &r2); WriteImage("/tmp/dbg_side_rr.png", r2.color); WriteImage("/tmp/dbg_side_ph.png", photos.side);}
  WriteImage("/tmp/dbg_rr.png", rr.color); WriteImage("/tmp/dbg_ph.png", r.photos.front); WriteImage("/tmp/dbg_mask.png", mask); WriteImage("/tmp/dbg_tex.png", r.texture.image);
  ASSERT_GT(fid.pixels, 10000);
  EXPECT_GT(fid.psnr_db, 30.0);
  EXPECT_GT(fid.ssim, 0.85);
  RecordProperty("front_psnr_db", std::to_string(fid.psnr_db));
}

}  // namespace
}  // namespace headclone
