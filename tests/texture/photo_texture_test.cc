// The photo texture on synthetic subjects with a known appearance: a subject coloured by a 3D
// pattern is photographed, cloned, and every surface point of the clone must show, through its
// texture coordinates, the colour the photos recorded at the same point of the subject.
#include "texture/photo_texture.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "eval/image_fidelity.h"
#include "pipeline/photo_pipeline.h"
#include "render/studio_photos.h"
#include "support/generic_head_suite.h"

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

  // A subject whose skin carries a smooth 3D colour pattern (periods 70-90 mm), so that a texture
  // registered to the wrong place shows.
  // seed 0: the generic head itself.
  static RandomSubject PatternedSubject(unsigned seed) {
    RandomSubject s;
    if (seed == 0)
      s.mesh = head_->mesh;
    else
      EXPECT_TRUE(generator_->Make(seed, {}, &s).ok());
    s.mesh.C.resize(s.mesh.num_vertices(), 3);
    for (int v = 0; v < s.mesh.num_vertices(); ++v) {
      const Eigen::Vector3d p = s.mesh.V.row(v).transpose();
      const double a = 0.5 + 0.5 * std::cos(p.x() / 12.0) * std::cos(p.y() / 11.0);
      const double b = 0.5 + 0.5 * std::sin((p.z() + p.y()) / 14.0);
      s.mesh.C.row(v) << 0.55 + 0.35 * a, 0.4 + 0.3 * b, 0.35 + 0.2 * a * b;
    }
    for (Material& m : s.mesh.materials) m.base_color = {1, 1, 1};
    return s;
  }

  static inline std::unique_ptr<PhotoPipeline> pipeline_;
};

// Photos of `subject` under one light fixed in the world in the midplane (the studio light
// follows each camera): for a left-right symmetric pattern both photos then record the same
// colour for each surface point and the mirrored side photo is right for the other side, so one
// texture can agree with both photos everywhere.
SubjectPhotos WorldLitPhotos(OffscreenRenderer* renderer, const Mesh& subject) {
  SubjectPhotos photos;
  EXPECT_TRUE(RenderSubjectPhotos(renderer, subject, 1024, &photos).ok());
  RenderOptions light = StudioLighting();
  const Eigen::Vector3d l = Eigen::Vector3d(0, 0.45, 0.8).normalized();
  RenderResult rendered;
  for (View v : {View::kFront, View::kSide}) {
    light.light_direction = (ViewRotation(v) * l).cast<float>();
    const Camera& cam = v == View::kFront ? photos.front_camera : photos.side_camera;
    EXPECT_TRUE(renderer->Render(subject, cam, light, &rendered).ok());
    (v == View::kFront ? photos.front : photos.side) = rendered.color;
  }
  return photos;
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

// `mask` without the pixels within 2 of where `photo` shows the studio backdrop: where the
// clone's outline overhangs the subject's, the re-render shows the clone's shape error, not its
// texture.
Image OverTheSubject(const Image& photo, const Image& mask) {
  Image out = mask;
  const Eigen::Vector3f bg = StudioLighting().background;
  for (int y = 0; y < photo.height; ++y)
    for (int x = 0; x < photo.width; ++x) {
      const Eigen::Vector3f c(photo.at(x, y, 0), photo.at(x, y, 1), photo.at(x, y, 2));
      if ((c - bg).norm() >= 0.1f) continue;
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const int u = x + dx, v = y + dy;
          if (u >= 0 && v >= 0 && u < out.width && v < out.height) out.at(u, v, 0) = 0;
        }
    }
  return out;
}

// Re-rendered with the cameras the normalization recovered (unlit: texture only), the clone must
// show the photos again over its skin where the photos show the subject: the texture
// coordinates, the side warp and the mosaic are all in play, the shape error mostly is not (the
// texture was projected from these cameras).
TEST_F(PhotoTextureTest, RerenderedWithThePhotoCamerasTheCloneShowsThePhotos) {
  for (unsigned seed : {0u, 4u}) {
    const RandomSubject subject = PatternedSubject(seed);
    const SubjectPhotos photos = WorldLitPhotos(pipeline_->renderer(), subject.mesh);
    PhotoHead r;
    ASSERT_TRUE(pipeline_->Run(photos.front, photos.side, &r).ok());
    for (View v : {View::kFront, View::kSide}) {
      const bool front = v == View::kFront;
      Image render, mask;
      ASSERT_TRUE(RerenderInPhotoView(pipeline_->renderer(), r, v, &render, &mask).ok());
      const Image& photo = front ? r.photos.front : r.photos.side;
      const ImageFidelity fid = CompareImages(render, photo, OverTheSubject(photo, mask));
      ASSERT_GT(fid.pixels, 50000) << "seed " << seed;
      // Measured: front 36.3 / 35.5 dB, side 27.8 / 27.3 dB for seeds 0 / 4. What remains is
      // resampling (photo -> mosaic -> render) and, in the side view, the surface that takes the
      // front photo's colour: most of the side's error lies in the band under the jaw, whose
      // texels the front piece shares with the throat below it (the front photo shows the
      // throat there; issue #22 item 4). Before the frames were corrected (pipeline/pixel_frame.h)
      // the texture was read about 3 mm off its surface and the side gave 30.0 / 29.3 dB: the
      // under-jaw band then happened to read the chin's shadow.
      EXPECT_GT(fid.psnr_db, front ? 30.0 : 26.5) << "seed " << seed << " " << ViewName(v);
      EXPECT_GT(fid.ssim, front ? 0.97 : 0.95) << "seed " << seed << " " << ViewName(v);
    }
    EXPECT_GT(r.texture.photo_coverage, 0.85);
    EXPECT_LT(r.texture.seam_gradient_ratio, 1.5);
  }
}

TEST_F(PhotoTextureTest, FrontOnlyClonesFillTheSidesInsteadOfReprojectingTheFront) {
  const RandomSubject subject = PatternedSubject(0);
  const SubjectPhotos photos = WorldLitPhotos(pipeline_->renderer(), subject.mesh);
  PhotoHead r;
  ASSERT_TRUE(pipeline_->Run(photos.front, Image(), &r).ok());
  // The sides show no photo pixels (the front photo sees them at other surface points).
  // Measured: 0.32 of the sampled texels show the photo, all of them in the front piece.
  EXPECT_GT(r.texture.photo_coverage, 0.2);
  EXPECT_LT(r.texture.photo_coverage, 0.6);
  // Beyond the left seam the mosaic must not repeat the front photo's pixels at x = s (there
  // the front photo shows other surface points: the ear on the cheek): those texels are filled.
  const Image& t = r.texture.image;
  const PhotoTextureResult& pt = r.texture;
  double diff = 0;
  int n = 0;
  for (const Eigen::Vector2d& q : pt.seams[0]) {
    const int y = static_cast<int>(q.y());
    const double ts = pt.t_max - (y + 0.5) / t.height * (pt.t_max - pt.t_min);
    for (int dx = 8; dx < 400; dx += 4) {
      const int x = static_cast<int>(q.x()) + dx;
      if (x >= t.width) break;
      const double s = pt.s_min + (x + 0.5) / t.width * (pt.s_max - pt.s_min);
      const Eigen::Vector2d px = r.front_pixels.ToPixel({s, ts});
      if (px.x() < 0 || px.y() < 0 || px.x() >= r.photos.front.width ||
          px.y() >= r.photos.front.height)
        continue;
      // Only where the front photo shows the subject (the ears stick out past the seam), not
      // the backdrop.
      const Eigen::Vector3f photo(r.photos.front.Sample(px.x(), px.y(), 0),
                                  r.photos.front.Sample(px.x(), px.y(), 1),
                                  r.photos.front.Sample(px.x(), px.y(), 2));
      if ((photo - StudioLighting().background).norm() < 0.1f) continue;
      for (int c = 0; c < 3; ++c) diff += std::abs(t.at(x, y, c) - photo[c]);
      ++n;
    }
  }
  ASSERT_GT(n, 100);
  // Measured: 0.014 when the front photo was reprojected there (the old behaviour), 0.128
  // filled.
  EXPECT_GT(diff / (3 * n), 0.03);
  Image render, mask;
  ASSERT_TRUE(RerenderInPhotoView(pipeline_->renderer(), r, View::kFront, &render, &mask).ok());
  // Measured: 29.8 dB, most of the error at the temples beside the seams, where the sides are
  // filled rather than read from the front photo at a slant.
  EXPECT_GT(CompareImages(render, r.photos.front, OverTheSubject(r.photos.front, mask)).psnr_db,
            29.0);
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

}  // namespace
}  // namespace headclone
