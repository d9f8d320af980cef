// The photo path on synthetic subjects with known shapes (and on the LPS renders when
// ../shared/data is present).
#include "pipeline/photo_pipeline.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <Eigen/Geometry>

#include "eval/shape_error.h"
#include "render/studio_photos.h"
#include "support/fixtures.h"
#include "synth/random_subject.h"
#include "synth/room_backdrop.h"
#include "synth/turned_mesh.h"

namespace headclone {
namespace {

class PhotoPath : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    head_ = new GenericHead;
    ASSERT_TRUE(LoadGenericHead(DefaultGenericModelsFolder(), head_).ok());
    ASSERT_TRUE(PhotoPipeline::Create(*head_, PhotoPipelineOptions(), &pipeline_).ok());
    ASSERT_TRUE(SubjectGenerator::Create(*head_, &generator_).ok());
    ASSERT_TRUE(OffscreenRenderer::Create(&renderer_).ok());
  }
  static void TearDownTestSuite() {
    pipeline_.reset();
    renderer_.reset();
    delete head_;
  }
  // Subject `seed`, its studio photos at 1024 pixels and the clone of that pair.
  static void CloneUpright(unsigned seed, RandomSubject* subject, SubjectPhotos* photos,
                           PhotoHead* upright) {
    ASSERT_TRUE(generator_.Make(seed, {}, subject).ok());
    ASSERT_TRUE(RenderSubjectPhotos(renderer_.get(), subject->mesh, 1024, photos).ok());
    ASSERT_TRUE(pipeline_->Run(photos->front, photos->side, upright).ok());
  }
  static double MedianError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    return MeasureShapeError(*head_, a, b).median;
  }
  static GenericHead* head_;
  static std::unique_ptr<PhotoPipeline> pipeline_;
  static SubjectGenerator generator_;
  static std::unique_ptr<OffscreenRenderer> renderer_;
};
GenericHead* PhotoPath::head_ = nullptr;
std::unique_ptr<PhotoPipeline> PhotoPath::pipeline_;
SubjectGenerator PhotoPath::generator_;
std::unique_ptr<OffscreenRenderer> PhotoPath::renderer_;

TEST_F(PhotoPath, OptionDefaultsPassTheirCheck) {
  EXPECT_TRUE(PhotoPipelineOptions().Check().ok());
}

TEST_F(PhotoPath, PhotosOfTheGenericHeadGiveTheGenericHeadBack) {
  SubjectPhotos photos;
  ASSERT_TRUE(RenderSubjectPhotos(renderer_.get(), head_->mesh, 1024, &photos).ok());
  PhotoHead r;
  ASSERT_TRUE(pipeline_->Run(photos.front, photos.side, &r).ok());
  EXPECT_LT(MedianError(r.mesh.V, head_->mesh.V), 0.3);  // mm
}

TEST_F(PhotoPath, ClonesComeCloserToKnownSubjectsThanTheGenericHead) {
  double fitted = 0, generic = 0;
  for (unsigned seed : {1u, 2u, 4u, 5u}) {
    RandomSubject subject;
    ASSERT_TRUE(generator_.Make(seed, {}, &subject).ok());
    SubjectPhotos photos;
    ASSERT_TRUE(RenderSubjectPhotos(renderer_.get(), subject.mesh, 1024, &photos).ok());
    PhotoHead r;
    Status s = pipeline_->Run(photos.front, photos.side, &r);
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_TRUE(r.points3d.side_used);
    fitted += MedianError(r.mesh.V, subject.mesh.V);
    generic += MedianError(head_->mesh.V, subject.mesh.V);
  }
  EXPECT_LT(fitted, 0.85 * generic)
      << "fitted " << fitted / 4 << " mm, generic " << generic / 4 << " mm";
}

TEST_F(PhotoPath, MirroredSideAndFrontOnlyPhotosWork) {
  RandomSubject subject;
  ASSERT_TRUE(generator_.Make(2, {}, &subject).ok());
  SubjectPhotos photos;
  ASSERT_TRUE(RenderSubjectPhotos(renderer_.get(), subject.mesh, 768, &photos).ok());
  Image mirrored = photos.side;
  for (int y = 0; y < mirrored.height; ++y)
    for (int x = 0; x < mirrored.width; ++x)
      for (int c = 0; c < 3; ++c)
        mirrored.at(x, y, c) = photos.side.at(photos.side.width - 1 - x, y, c);
  PhotoHead r, as_is;
  ASSERT_TRUE(pipeline_->Run(photos.front, mirrored, &r).ok());
  ASSERT_TRUE(pipeline_->Run(photos.front, photos.side, &as_is).ok());
  EXPECT_TRUE(r.photos.side_frame.mirrored);
  EXPECT_FALSE(as_is.photos.side_frame.mirrored);
  // The profile cascade found the face both ways round, in the normalized photo's pixels: the
  // nose tip lies in its box's rows, at its front edge (profile boxes often clip the nose).
  for (const PhotoHead* h : {&r, &as_is}) {
    const Eigen::Vector4i& b = h->photos.side_m.face_box;
    const Eigen::Vector2d& nose = h->photos.side_m.nose_tip;
    ASSERT_GT(b[3], 0);
    EXPECT_GE(nose.x(), b[0] - 0.2 * b[2]);
    EXPECT_LE(nose.x(), b[0] + b[2]);
    EXPECT_GE(nose.y(), b[1]);
    EXPECT_LE(nose.y(), b[1] + b[3]);
  }
  PhotoHead front_only;
  ASSERT_TRUE(pipeline_->Run(photos.front, Image(), &front_only).ok());
  EXPECT_FALSE(front_only.points3d.side_used);
  EXPECT_FALSE(front_only.warnings.empty());
}

TEST_F(PhotoPath, AHeadRolledInTheFrontPhotoIsMeasuredAndTurnedUpright) {
  RandomSubject subject;
  ASSERT_TRUE(generator_.Make(4, {}, &subject).ok());
  SubjectPhotos photos;
  ASSERT_TRUE(RenderSubjectPhotos(renderer_.get(), subject.mesh, 1024, &photos).ok());
  PhotoHead upright;
  ASSERT_TRUE(pipeline_->Run(photos.front, photos.side, &upright).ok());
  // The same head turned 6 degrees about the viewing axis (toward the subject's left shoulder).
  Mesh rolled = subject.mesh;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(6.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  rolled.V = (subject.mesh.V * R.transpose()).eval();
  SubjectPhotos tilted;
  ASSERT_TRUE(RenderSubjectPhotos(renderer_.get(), rolled, 1024, &tilted).ok());
  PhotoHead r;
  ASSERT_TRUE(pipeline_->Run(tilted.front, photos.side, &r).ok());
  EXPECT_NEAR(r.photos.front_m.roll_degrees - upright.photos.front_m.roll_degrees, -6.0, 1.0);
  bool warned = false;
  for (const auto& w : r.warnings) warned |= w.find("rolled") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_TRUE(r.photos.front_m.roll_corrected);
  EXPECT_FALSE(upright.photos.front_m.roll_corrected);
  // Turned upright, the rolled photo clones as well as the upright one (measured: 1.59 mm rolled
  // and corrected, 1.95 mm upright; 2.8 mm when the roll was left in).
  EXPECT_LT(MedianError(r.mesh.V, subject.mesh.V),
            MedianError(upright.mesh.V, subject.mesh.V) + 0.3);
}

TEST_F(PhotoPath, ASidePhotoWithTheHeadPitchedIsMeasuredAndTurnedToAgree) {
  RandomSubject subject;
  SubjectPhotos photos, pitched;
  PhotoHead upright;
  ASSERT_NO_FATAL_FAILURE(CloneUpright(4, &subject, &photos, &upright));
  EXPECT_FALSE(upright.photos.side_m.pitch_corrected);
  EXPECT_LT(std::abs(upright.photos.side_m.pitch_degrees), 1.5);
  // The side photo taken with the head tipped forward (chin down) by 7 degrees.
  ASSERT_TRUE(RenderSubjectPhotos(renderer_.get(),
                                  Turned(subject.mesh, Eigen::Vector3d::UnitX(), 7), 1024, &pitched)
                  .ok());
  PhotoHead r;
  ASSERT_TRUE(pipeline_->Run(photos.front, pitched.side, &r).ok());
  EXPECT_NEAR(r.photos.side_m.pitch_degrees, 7.0, 1.0);
  EXPECT_TRUE(r.photos.side_m.pitch_corrected);
  // Once turned, the pair clones about as well as the upright one (measured: 1.94 mm upright,
  // 1.87 mm pitched and corrected, 7.3 mm left pitched).
  EXPECT_LT(MedianError(r.mesh.V, subject.mesh.V),
            MedianError(upright.mesh.V, subject.mesh.V) + 0.3);
  // Tipped back (chin up) by 5 degrees.
  ASSERT_TRUE(RenderSubjectPhotos(renderer_.get(),
                                  Turned(subject.mesh, Eigen::Vector3d::UnitX(), -5), 1024,
                                  &pitched)
                  .ok());
  ASSERT_TRUE(pipeline_->Run(photos.front, pitched.side, &r).ok());
  EXPECT_NEAR(r.photos.side_m.pitch_degrees, -5.0, 1.0);
  EXPECT_LT(MedianError(r.mesh.V, subject.mesh.V),
            MedianError(upright.mesh.V, subject.mesh.V) + 0.3);
}

TEST_F(PhotoPath, AProfilePitchedFurtherThanItsMarksAllowIsFoundTurnedAndTurnedBack) {
  // Pitched by 12 degrees or more, the profile's marks are not near the heights the top of the
  // head and the nose tip predict; the side photo is tried turned about the nose tip. Tipped
  // back, the long neck below a round skull also made the silhouette's recess test take the
  // back of the head for the face; the nose's bump tells them apart. Chin down, two marks fell on
  // one pixel and made the side frame 55 % too coarse (a 15 mm clone error); marks out of order
  // or on top of each other are now left out. Measured: 1.73 mm upright, 2.34 mm tipped back.
  RandomSubject subject;
  SubjectPhotos photos, pitched;
  PhotoHead upright;
  ASSERT_NO_FATAL_FAILURE(CloneUpright(4, &subject, &photos, &upright));
  for (double degrees : {-12.0, 12.0}) {
    ASSERT_TRUE(RenderSubjectPhotos(renderer_.get(),
                                    Turned(subject.mesh, Eigen::Vector3d::UnitX(), degrees), 1024,
                                    &pitched)
                    .ok());
    PhotoHead r;
    const Status s = pipeline_->Run(photos.front, pitched.side, &r);
    ASSERT_TRUE(s.ok()) << degrees << ": " << s.message();
    EXPECT_FALSE(r.photos.side_m.was_facing_right) << degrees;

    // The turn applied (measured: -13.9 degrees for -12; the estimate scatters by about 1.5).
    EXPECT_NEAR(r.photos.side_m.pitch_degrees, degrees, 2.0);
    EXPECT_LT(MedianError(r.mesh.V, subject.mesh.V),
              MedianError(upright.mesh.V, subject.mesh.V) + 0.75)
        << degrees << " pitch " << r.photos.side_m.pitch_degrees << ", upright "
        << MedianError(upright.mesh.V, subject.mesh.V);
  }
}

TEST_F(PhotoPath, PhotosFromOneMetreCloneWellWhenTheFocalLengthIsKnown) {
  // Pinhole cameras 1 m from the face, framing the head as the studio does (a 93 mm-equivalent
  // lens): with the focal length (from the EXIF or --focal-mm) the perspective is undone and the
  // clone is far better than the orthographic assumption's and than the generic head. Measured
  // on subjects 1 and 2: 2.8 mm against 5.1 mm assumed orthographic and 4.5 mm generic (studio
  // renders: 2.4 mm).
  PhotoPipelineOptions o;
  std::unique_ptr<PhotoPipeline> pinhole;
  double with_focal = 0, orthographic = 0, generic = 0;
  for (unsigned seed : {1u, 2u}) {
    RandomSubject subject;
    ASSERT_TRUE(generator_.Make(seed, {}, &subject).ok());
    const BoundingBox box = ComputeBoundingBox(subject.mesh.V);
    const Camera fc = PhotoSetupCamera(box, 0, 1000, 1024),
                 sc = PhotoSetupCamera(box, 90, 1000, 1024);
    if (!pinhole) {
      o.cameras.front_focal_35mm = o.cameras.side_focal_35mm = Focal35mm(fc);
      ASSERT_TRUE(PhotoPipeline::Create(*head_, o, &pinhole).ok());
    }
    RenderResult front, side;
    ASSERT_TRUE(renderer_->Render(subject.mesh, fc, StudioLighting(), &front).ok());
    ASSERT_TRUE(renderer_->Render(subject.mesh, sc, StudioLighting(), &side).ok());
    PhotoHead a, b;
    ASSERT_TRUE(pinhole->Run(front.color, side.color, &a).ok());
    ASSERT_TRUE(pipeline_->Run(front.color, side.color, &b).ok());
    with_focal += MedianError(a.mesh.V, subject.mesh.V);
    orthographic += MedianError(b.mesh.V, subject.mesh.V);
    generic += MedianError(head_->mesh.V, subject.mesh.V);
  }
  EXPECT_NEAR(o.cameras.front_focal_35mm, 93, 5);
  EXPECT_LT(with_focal, 0.7 * orthographic)
      << "focal known " << with_focal / 2 << " mm, orthographic " << orthographic / 2 << " mm";
  EXPECT_LT(with_focal, 0.75 * generic)
      << "focal known " << with_focal / 2 << " mm, generic " << generic / 2 << " mm";
}

TEST_F(PhotoPath, SnakesMovePointsTowardTheSubjectsOwn) {
  // Where the snakes trust a point, it is nearer the subject's own than where the generic
  // wireframe put it (the snakes' start), on average over the points they moved.
  double after = 0, before = 0;
  int moved = 0;
  for (unsigned seed : {2u, 4u, 5u}) {
    RandomSubject subject;
    ASSERT_TRUE(generator_.Make(seed, {}, &subject).ok());
    SubjectPhotos photos;
    ASSERT_TRUE(RenderSubjectPhotos(renderer_.get(), subject.mesh, 1024, &photos).ok());
    PhotoHead r;
    ASSERT_TRUE(pipeline_->Detect(photos.front, photos.side, &r).ok());
    const std::vector<FeatureObservation> obs = pipeline_->Observations(r);
    DetectedFeatures start;
    FeatureDetectionOptions no_snakes;
    no_snakes.snakes = false;
    ASSERT_TRUE(DetectPhotoFeatures(*head_, r.photos, &start, no_snakes).ok());
    const Eigen::Vector3d nose =
        subject.mesh.V.row(head_->points[head_->FindPoint("nose_tip")].vertex).transpose();
    const Eigen::Vector2d side_nose = r.photos.side_frame.ToModel(photos.side_camera.Project(nose));
    for (size_t i = 0; i < head_->points.size(); ++i) {
      const DetectedPoint& d = r.features.points[i];
      const Eigen::Vector3d v = subject.mesh.V.row(head_->points[i].vertex).transpose();
      if (d.front.source == PointSource::kSnake) {
        const Eigen::Vector2d t = r.photos.front_frame.ToModel(photos.front_camera.Project(v));
        after += (obs[i].front - t).norm();
        before += (r.photos.front_frame.ToModel(start.points[i].front.px) - t).norm();
        ++moved;
      }
      if (d.side.source == PointSource::kSnake) {
        // The side frame's depth is relative to the nose tip.
        Eigen::Vector2d t = r.photos.side_frame.ToModel(photos.side_camera.Project(v));
        t.x() -= side_nose.x();
        after += (obs[i].side - t).norm();
        before += (r.photos.side_frame.ToModel(start.points[i].side.px) - t).norm();
        ++moved;
      }
    }
  }
  ASSERT_GE(moved, 6) << "the snakes trusted too few points";
  EXPECT_LT(after, before) << moved << " points: " << after / moved << " mm after, "
                           << before / moved << " mm before";
}

TEST_F(PhotoPath, AMissingDetectorModelIsNamed) {
  PhotoPipelineOptions o;
  o.normalize.profile_cascade = "/nonexistent/profile.xml";
  std::unique_ptr<PhotoPipeline> p;
  const Status s = PhotoPipeline::Create(*head_, o, &p);
  EXPECT_EQ(s.code(), StatusCode::kInputError);
  EXPECT_NE(s.message().find("/nonexistent/profile.xml"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("opencv-data"), std::string::npos) << s.message();
}

// The build's serialized face detector is dlib's own: on the generic head's photo and on a
// subject's it finds the same faces, with the same confidences, as the copy decoded from dlib.
TEST_F(PhotoPath, TheSerializedFaceDetectorFindsWhatDlibsOwnCopyFinds) {
  NormalizeOptions from_file, decoded;
  decoded.face_detector.clear();
  ASSERT_FALSE(from_file.face_detector.empty());
  std::unique_ptr<PhotoNormalizer> a, b;
  ASSERT_TRUE(PhotoNormalizer::Create(from_file, &a).ok());
  ASSERT_TRUE(PhotoNormalizer::Create(decoded, &b).ok());
  SubjectPhotos generic, subject_photos;
  ASSERT_TRUE(RenderSubjectPhotos(renderer_.get(), head_->mesh, 1024, &generic).ok());
  RandomSubject subject;
  ASSERT_TRUE(generator_.Make(11, {}, &subject).ok());
  ASSERT_TRUE(RenderSubjectPhotos(renderer_.get(), subject.mesh, 768, &subject_photos).ok());
  for (const Image* photo : {&generic.front, &subject_photos.front}) {
    const auto fa = a->FindFaces(*photo), fb = b->FindFaces(*photo);
    ASSERT_EQ(fa.size(), 1u);
    ASSERT_EQ(fb.size(), 1u);
    EXPECT_EQ(fa[0].box, fb[0].box);
    EXPECT_EQ(fa[0].confidence, fb[0].confidence);
  }
}

TEST_F(PhotoPath, AMissingOrBrokenFaceDetectorFileIsNamed) {
  testing::TempDir dir;
  const std::string broken = dir.path("broken.dat");
  testing::WriteText(broken, "not a dlib object detector");
  for (const std::string& file : {dir.path("missing.dat"), broken}) {
    NormalizeOptions o;
    o.face_detector = file;
    std::unique_ptr<PhotoNormalizer> n;
    const Status s = PhotoNormalizer::Create(o, &n);
    EXPECT_EQ(s.code(), StatusCode::kInputError) << file;
    EXPECT_NE(s.message().find(file), std::string::npos) << s.message();
  }
}

TEST_F(PhotoPath, AHeadTurnedAboutTheVerticalIsMeasuredAndTurnedBack) {
  RandomSubject subject;
  SubjectPhotos photos, turned;
  PhotoHead upright;
  ASSERT_NO_FATAL_FAILURE(CloneUpright(4, &subject, &photos, &upright));
  EXPECT_FALSE(upright.yaw_corrected);
  EXPECT_LT(std::abs(upright.yaw_degrees), 2.0);
  // Both photos of the head turned toward its left (the side camera is then off the profile by
  // as much).
  for (double degrees : {6.0, -5.0}) {
    ASSERT_TRUE(RenderSubjectPhotos(renderer_.get(),
                                    Turned(subject.mesh, Eigen::Vector3d::UnitY(), degrees), 1024,
                                    &turned)
                    .ok());
    PhotoHead r;
    ASSERT_TRUE(pipeline_->Run(turned.front, turned.side, &r).ok());
    EXPECT_NEAR(r.yaw_degrees, degrees, 1.5);
    EXPECT_TRUE(r.yaw_corrected);
    EXPECT_LT(MedianError(r.mesh.V, subject.mesh.V),
              MedianError(upright.mesh.V, subject.mesh.V) + 0.3);
  }
}

TEST_F(PhotoPath, ASideCameraAFewDegreesOffNinetyStillClones) {
  // The head square to the front camera, the side camera a few degrees off the profile: the side
  // photo shows the head turned about the vertical while the front photo does not. Depths then
  // mix in a little width (sin 5 degrees = 0.09) and the profile silhouette stays near the
  // midline, so the clone is as good: nothing is corrected (and neither photo shows the angle).
  RandomSubject subject;
  SubjectPhotos photos, off;
  PhotoHead upright;
  ASSERT_NO_FATAL_FAILURE(CloneUpright(4, &subject, &photos, &upright));
  const double upright_error = MedianError(upright.mesh.V, subject.mesh.V);
  for (double degrees : {5.0, -5.0, 8.0}) {
    ASSERT_TRUE(RenderSubjectPhotos(renderer_.get(),
                                    Turned(subject.mesh, Eigen::Vector3d::UnitY(), degrees), 1024,
                                    &off)
                    .ok());
    PhotoHead r;
    ASSERT_TRUE(pipeline_->Run(photos.front, off.side, &r).ok());
    EXPECT_FALSE(r.yaw_corrected) << degrees;
    // Measured: 1.69, 1.67 and 1.78 mm against 1.73 mm with the camera at 90 degrees.
    EXPECT_LT(MedianError(r.mesh.V, subject.mesh.V), upright_error + 0.3) << degrees;
  }
}

double MaskIoU(const Image& mask, const std::vector<char>& truth, int last_row) {
  int both = 0, either = 0;
  for (int y = 0; y <= last_row; ++y)
    for (int x = 0; x < mask.width; ++x) {
      const bool a = mask.at(x, y, 0) >= 0.5f, b = truth[static_cast<size_t>(y) * mask.width + x];
      both += a && b;
      either += a || b;
    }
  return either ? static_cast<double>(both) / either : 0;
}

TEST_F(PhotoPath, AFrontPhotoInARoomIsSeparatedFromItAndClonesAsAgainstTheBackdrop) {
  RandomSubject subject;
  ASSERT_TRUE(generator_.Make(4, {}, &subject).ok());
  SubjectPhotos photos;
  ASSERT_TRUE(RenderSubjectPhotos(renderer_.get(), subject.mesh, 1024, &photos).ok());
  PhotoHead plain;
  ASSERT_TRUE(pipeline_->Run(photos.front, photos.side, &plain).ok());
  EXPECT_FALSE(plain.photos.front_m.person_segmented);
  std::vector<char> truth;
  const Image front = InARoom(photos.front, 1, &truth);
  PhotoHead room;
  Status s = pipeline_->Run(front, photos.side, &room);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_TRUE(room.photos.front_m.person_segmented);
  EXPECT_FALSE(room.photos.side_m.person_segmented);
  // The person's mask down to the chin (below it the mask stops at a neck's length) against the
  // render's own silhouette.
  const int chin = static_cast<int>(room.photos.front_m.landmarks[8].y());
  EXPECT_GT(MaskIoU(room.photos.front_coverage, truth, chin), 0.95);
  const double e_plain = MedianError(plain.mesh.V, subject.mesh.V),
               e_room = MedianError(room.mesh.V, subject.mesh.V),
               e_generic = MedianError(head_->mesh.V, subject.mesh.V);
  EXPECT_LT(e_room, e_plain + 0.3) << "room " << e_room << " mm, backdrop " << e_plain << " mm";
  EXPECT_LT(e_room, 0.85 * e_generic);
}

// The synthetic subjects' profiles are not found by OpenCV's profile cascade (real profiles
// are: the LPS photo pair's); in a room the side photo then cannot be read. It is left out with
// a warning that says why and what the user can do, and the head is cloned as from the front
// alone; with NormalizeOptions::require_side the pair is refused, naming the side photo.
TEST_F(PhotoPath, ASideInARoomWhoseProfileIsNotFoundIsLeftOutWithWhatToDo) {
  RandomSubject subject;
  ASSERT_TRUE(generator_.Make(4, {}, &subject).ok());
  SubjectPhotos photos;
  ASSERT_TRUE(RenderSubjectPhotos(renderer_.get(), subject.mesh, 1024, &photos).ok());
  std::vector<char> truth;
  const Image room = InARoom(photos.side, 2, &truth);
  PhotoHead r, front_only;
  PhotoInput failed = PhotoInput::kFront;
  Status s = pipeline_->Run(photos.front, room, &r, &failed);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_FALSE(r.photos.has_side);
  EXPECT_FALSE(r.points3d.side_used);
  const auto left_out = std::find_if(r.warnings.begin(), r.warnings.end(), [](const auto& w) {
    return w.rfind("side photo: ", 0) == 0 && w.find("; use ") != std::string::npos &&
           w.find("left out") != std::string::npos;
  });
  EXPECT_NE(left_out, r.warnings.end());
  // As from the front photo alone, down to the vertex.
  ASSERT_TRUE(pipeline_->Run(photos.front, Image(), &front_only).ok());
  EXPECT_EQ(r.mesh.V, front_only.mesh.V);

  PhotoPipelineOptions strict;
  strict.normalize.require_side = true;
  std::unique_ptr<PhotoPipeline> p;
  ASSERT_TRUE(PhotoPipeline::Create(*head_, strict, &p).ok());
  s = p->Run(photos.front, room, &r, &failed);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kInputError);
  EXPECT_EQ(failed, PhotoInput::kSide);
  EXPECT_EQ(s.message().rfind("side photo: ", 0), 0u) << s.message();
  EXPECT_NE(s.message().find("; use "), std::string::npos) << s.message();  // what to do
}

// A front photo whose frame cuts the top of the head off: the top is not measured there, it
// is predicted from the generic head, and the report and the warnings say so.
TEST_F(PhotoPath, AHeadTopCutOffByTheFrameIsPredictedAndSaysSo) {
  RandomSubject subject;
  ASSERT_TRUE(generator_.Make(2, {}, &subject).ok());
  SubjectPhotos photos;
  ASSERT_TRUE(RenderSubjectPhotos(renderer_.get(), subject.mesh, 1024, &photos).ok());
  PhotoHead whole;
  ASSERT_TRUE(pipeline_->Run(photos.front, photos.side, &whole).ok());
  EXPECT_TRUE(whole.proportions.predicted.empty());
  // Rows down to 30 below the top of the head removed.
  const int cut = whole.photos.front_m.top_row + 30;
  Image front(photos.front.width, photos.front.height - cut, 3);
  for (int y = 0; y < front.height; ++y)
    for (int x = 0; x < front.width; ++x)
      for (int c = 0; c < 3; ++c) front.at(x, y, c) = photos.front.at(x, y + cut, c);
  PhotoHead r;
  Status s = pipeline_->Run(front, photos.side, &r);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(r.proportions.predicted, std::vector<std::string>{"top of the head"});
  bool warned = false;
  for (const auto& w : r.warnings) warned |= w.find("top of the head") != std::string::npos;
  EXPECT_TRUE(warned);
  const int top = head_->FindPoint("head_top");
  EXPECT_EQ(r.points3d.source[top].rfind("relation x,y", 0), 0u) << r.points3d.source[top];
}

TEST_F(PhotoPath, AFrontWithoutAFaceIsRefusedAndAFrontGivenAsTheProfileIsLeftOut) {
  PhotoHead r;
  Status s = pipeline_->Run(Image(512, 512, 3, 0.9f), Image(), &r);
  EXPECT_EQ(s.code(), StatusCode::kInputError);
  EXPECT_NE(s.message().find("no face"), std::string::npos);
  SubjectPhotos photos;
  ASSERT_TRUE(RenderSubjectPhotos(renderer_.get(), head_->mesh, 768, &photos).ok());
  s = pipeline_->Run(photos.front, photos.front, &r);  // a front photo given as the profile
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_FALSE(r.photos.has_side);
  const bool said = std::any_of(r.warnings.begin(), r.warnings.end(), [](const std::string& w) {
    return w.find("does not look like a profile") != std::string::npos;
  });
  EXPECT_TRUE(said);
}

TEST_F(PhotoPath, RunsOnTheLpsRenders) {
  const std::string data = testing::SharedDataDir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent: LPS renders not tried";
  Image front, side;
  ASSERT_TRUE(ReadImage(data + "/bench/lps/front.png", &front).ok());
  ASSERT_TRUE(ReadImage(data + "/bench/lps/side.png", &side).ok());
  PhotoHead r;
  Status s = pipeline_->Run(front, side, &r);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_TRUE(r.points3d.side_used);
  EXPECT_FALSE(r.photos.side_frame.mirrored);  // the LPS side render faces left
  EXPECT_LT(std::abs(r.photos.front_m.roll_degrees), 2.0);
}

}  // namespace
}  // namespace headclone

namespace headclone {
namespace {

// The outline distances are measured on every clone; the fit (on by default) lays the outlines
// on the photos closer still.
TEST_F(PhotoPath, SilhouetteDistancesAreMeasuredAndTheFitLaysOutlinesOnThePhotos) {
  RandomSubject subject;
  SubjectPhotos photos;
  PhotoHead fitted;
  CloneUpright(5, &subject, &photos, &fitted);
  PhotoPipelineOptions off;
  off.fit_silhouettes = false;
  std::unique_ptr<PhotoPipeline> measuring;
  ASSERT_TRUE(PhotoPipeline::Create(*head_, off, &measuring).ok());
  PhotoHead measured;
  ASSERT_TRUE(measuring->Run(photos.front, photos.side, &measured).ok());
  ASSERT_EQ(measured.silhouettes.views.size(), 2u);
  for (const auto& v : measured.silhouettes.views) {
    EXPECT_GT(v.before.pixels, 1000) << v.name;
    EXPECT_EQ(v.before.mean_px, v.after.mean_px) << v.name;  // measured only
    EXPECT_EQ(v.rim_vertices, 0);
  }
  ASSERT_EQ(fitted.silhouettes.views.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    const auto& v = fitted.silhouettes.views[k];
    EXPECT_NEAR(v.before.mean_px, measured.silhouettes.views[k].before.mean_px, 1e-9);
    // Through the frames as the pixels see the head, the DFFD's outline is within a few pixels
    // (it was 7 px off through the measurement frames) and the fit brings it closer still.
    EXPECT_LT(v.before.mean_px, 3.0) << v.name;
    EXPECT_LT(v.offset_px.norm(), 3.0) << v.name;
    EXPECT_LT(v.after.mean_px, 0.8 * v.before.mean_px) << v.name;
    EXPECT_LE(v.after.p90_px, v.before.p90_px) << v.name;
    EXPECT_GT(v.rim_vertices, 100) << v.name;
  }
  // Still a clone: within 0.3 mm of the unfitted one's error.
  EXPECT_LT(MedianError(fitted.mesh.V, subject.mesh.V),
            MedianError(measured.mesh.V, subject.mesh.V) + 0.3);
}

}  // namespace
}  // namespace headclone

namespace headclone {
namespace {
// The texture reads each vertex where the photo shows it: through the frames as the photos'
// pixels see the head (PixelFrame, the calibration's common offset taken back), a feature
// point's vertex maps to within 2 pixels of where the studio camera saw it, on the generic head's
// own photos and on known subjects. The frames the detections are measured in are 5-9 pixels off.
TEST_F(PhotoPath, TheTextureReadsTheHeadWhereThePhotosShowIt) {
  for (unsigned seed : {0u, 1u, 5u}) {
    Mesh truth = head_->mesh;
    if (seed > 0) {
      RandomSubject subject;
      ASSERT_TRUE(generator_.Make(seed, {}, &subject).ok());
      truth = subject.mesh;
    }
    SubjectPhotos photos;
    ASSERT_TRUE(RenderSubjectPhotos(renderer_.get(), truth, 1024, &photos).ok());
    PhotoHead r;
    ASSERT_TRUE(pipeline_->Run(photos.front, photos.side, &r).ok());
    ASSERT_FALSE(r.photos.side_frame.mirrored);
    // Median over the feature points' vertices: look-up pixel minus true pixel, per coordinate.
    std::array<std::vector<double>, 4> pixels, measured;
    for (const FeaturePoint& f : head_->points) {
      const Eigen::Vector3d P = r.to_generic.Invert(r.mesh.V.row(f.vertex)).row(0).transpose();
      const Eigen::Vector2d tf = photos.front_camera.Project(truth.V.row(f.vertex).transpose());
      const Eigen::Vector2d ts = photos.side_camera.Project(truth.V.row(f.vertex).transpose());
      const Eigen::Vector2d lf = r.front_pixels.ToPixel({P.x(), P.y()}) - tf;
      const Eigen::Vector2d ls = r.side_pixels.ToPixel({P.z(), P.y()}) - ts;
      const Eigen::Vector2d mf = r.photos.front_frame.ToPixel({P.x(), P.y()}) - tf;
      for (int c = 0; c < 2; ++c) {
        pixels[c].push_back(lf[c]), pixels[2 + c].push_back(ls[c]);
        measured[c].push_back(mf[c]);
      }
    }
    auto median = [](std::vector<double> a) {
      std::nth_element(a.begin(), a.begin() + a.size() / 2, a.end());
      return a[a.size() / 2];
    };
    for (int k = 0; k < 4; ++k) EXPECT_LT(std::abs(median(pixels[k])), 2.0) << seed << " " << k;
    EXPECT_GT(std::hypot(median(measured[0]), median(measured[1])), 5.0) << seed;
  }
}
}  // namespace
}  // namespace headclone
