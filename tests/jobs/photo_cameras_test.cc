// The photo pair's cameras (jobs/photo_cameras.h): the EXIF focal length by default, --focal-mm
// over it, orthographic without either; the sensor-size route on a resized copy.
#include "jobs/photo_cameras.h"

#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <functional>

#include "support/fixtures.h"

namespace headclone {
namespace {

// A small JPEG (or PNG) whose header carries the attributes `tag` sets.
void WritePhoto(const std::string& path, const std::function<void(OIIO::ImageSpec*)>& tag) {
  OIIO::ImageSpec spec(40, 30, 3, OIIO::TypeDesc::UINT8);
  if (tag) tag(&spec);
  std::vector<unsigned char> px(40 * 30 * 3, 128);
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out && out->open(path, spec) && out->write_image(OIIO::TypeDesc::UINT8, px.data()));
  out->close();
}

TEST(PhotoCameras, TheExifFocalLengthIsUsedUnlessFocalMmIsGiven) {
  testing::TempDir dir;
  const std::string front = dir.path("front.jpg"), side = dir.path("side.png");
  WritePhoto(front, [](OIIO::ImageSpec* s) {
    s->attribute("Make", "Phone");
    s->attribute("Exif:FocalLengthIn35mmFilm", 52);
  });
  WritePhoto(side, nullptr);  // no EXIF: orthographic
  PhotoCameraChoice c;
  ASSERT_TRUE(ChoosePhotoCameras(front, side, std::nullopt, &c).ok());
  EXPECT_DOUBLE_EQ(c.cameras.front_focal_35mm, 52);
  EXPECT_EQ(c.cameras.side_focal_35mm, 0);
  EXPECT_EQ(c.report["front"]["source"], "EXIF FocalLengthIn35mmFilm");
  EXPECT_EQ(c.report["side"]["source"].get<std::string>().rfind("orthographic", 0), 0u);
  // --focal-mm sets both photos, 0 included (orthographic); the EXIF figure stays reported.
  for (double f : {0.0, 35.0}) {
    ASSERT_TRUE(ChoosePhotoCameras(front, side, f, &c).ok());
    EXPECT_EQ(c.cameras.front_focal_35mm, f);
    EXPECT_EQ(c.cameras.side_focal_35mm, f);
    EXPECT_EQ(c.report["front"]["source"], "--focal-mm");
    EXPECT_EQ(c.report["front"]["exif_focal_35mm"], 52);
  }
  // Without a side photo only the front's camera is chosen.
  ASSERT_TRUE(ChoosePhotoCameras(front, "", std::nullopt, &c).ok());
  EXPECT_FALSE(c.report.contains("side"));
  EXPECT_EQ(c.cameras.side_focal_35mm, 0);
}

TEST(PhotoCameras, TheSensorSizeRouteHoldsOnAResizedCopy) {
  // A phone's 4000x3000 picture stored at 40x30: a 6.17 x 4.63 mm sensor (its focal plane
  // resolution counts the camera's pixels) and a 4.25 mm lens are 23.8 mm equivalent.
  testing::TempDir dir;
  const std::string path = dir.path("small.jpg");
  WritePhoto(path, [](OIIO::ImageSpec* s) {
    s->attribute("Exif:FocalLength", 4.25f);
    s->attribute("Exif:FocalPlaneXResolution", 4000 / 6.17f);
    s->attribute("Exif:FocalPlaneYResolution", 3000 / 4.63f);
    s->attribute("Exif:FocalPlaneResolutionUnit", 4);  // mm
    s->attribute("Exif:PixelXDimension", 4000);
    s->attribute("Exif:PixelYDimension", 3000);
  });
  PhotoCameraInfo info;
  ASSERT_TRUE(ReadPhotoCameraInfo(path, &info).ok());
  EXPECT_NEAR(info.focal_35mm, 4.25 * 43.2666 / std::hypot(6.17, 4.63), 0.1);
  EXPECT_EQ(info.focal_source, "FocalLength and FocalPlaneResolution");
}

TEST(PhotoCameras, AMissingPhotoIsNamed) {
  testing::TempDir dir;
  PhotoCameraChoice c;
  const Status s = ChoosePhotoCameras(dir.path("nope.jpg"), "", std::nullopt, &c);
  EXPECT_EQ(s.code(), StatusCode::kInputError);
  EXPECT_NE(s.message().find("nope.jpg"), std::string::npos);
}

}  // namespace
}  // namespace headclone
