#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/image.h"
#include "support/fixtures.h"

namespace headclone {
namespace {
namespace fs = std::filesystem;

TEST(ImageIo, ToByteRoundsAsLroundDoesAndClamps) {
  for (int i = 0; i <= 100000; ++i) {
    const float v = i / 100000.f;
    ASSERT_EQ(ToByte(v), std::lround(255.f * v)) << v;
  }
  for (int k = 0; k < 255; ++k) {  // the halfway points round up, as lround's do
    const float v = (k + 0.5f) / 255.f;
    EXPECT_EQ(ToByte(v), std::lround(255.f * v)) << k;
  }
  EXPECT_EQ(ToByte(-0.3f), 0);
  EXPECT_EQ(ToByte(1.7f), 255);
  EXPECT_EQ(ToByte(std::nanf("")), 0);
}

TEST(ImageIo, PngRoundTripIsExactAt8Bits) {
  testing::TempDir dir;
  Image img = testing::MakeChecker(37, 23, 5);  // odd sizes
  ASSERT_TRUE(WriteImage(dir.path("a.png"), img).ok());
  Image back;
  ASSERT_TRUE(ReadImage(dir.path("a.png"), &back).ok());
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 23);
  EXPECT_EQ(back.channels, 3);
  EXPECT_LE(testing::MaxAbsDifference(img, back), 0.51f / 255);
}

TEST(ImageIo, SixteenBitPngAndTiffKeepFinePrecision) {
  testing::TempDir dir;
  Image ramp(300, 2, 3);
  for (int x = 0; x < 300; ++x)
    for (int c = 0; c < 3; ++c) ramp.at(x, 0, c) = ramp.at(x, 1, c) = x / 299.f;
  ImageWriteOptions o;
  o.bits = 16;
  for (const char* name : {"r.png", "r.tif"}) {
    ASSERT_TRUE(WriteImage(dir.path(name), ramp, o).ok()) << name;
    Image back;
    ASSERT_TRUE(ReadImage(dir.path(name), &back).ok()) << name;
    EXPECT_LE(testing::MaxAbsDifference(ramp, back), 1.0f / 65535 + 1e-6f) << name;
  }
}

TEST(ImageIo, JpegRoundTripIsClose) {
  testing::TempDir dir;
  Image img(64, 64, 3, 0.5f);
  ASSERT_TRUE(WriteImage(dir.path("a.jpg"), img).ok());
  Image back;
  ASSERT_TRUE(ReadImage(dir.path("a.jpg"), &back).ok());
  EXPECT_LE(testing::MaxAbsDifference(img, back), 3.f / 255);
}

TEST(ImageIo, GreyIsReplicatedAndAlphaKeptOnRequest) {
  testing::TempDir dir;
  Image grey(4, 4, 1, 0.25f);
  ASSERT_TRUE(WriteImage(dir.path("g.png"), grey).ok());
  Image back;
  ASSERT_TRUE(ReadImage(dir.path("g.png"), &back).ok());
  ASSERT_EQ(back.channels, 3);
  EXPECT_NEAR(back.at(2, 2, 1), 0.25f, 1.f / 255);

  Image rgba(4, 4, 4, 1.0f);
  rgba.at(1, 1, 3) = 0.0f;
  ASSERT_TRUE(WriteImage(dir.path("a.png"), rgba).ok());
  ImageReadOptions keep;
  keep.keep_alpha = true;
  ASSERT_TRUE(ReadImage(dir.path("a.png"), &back, keep).ok());
  ASSERT_EQ(back.channels, 4);
  EXPECT_EQ(back.at(1, 1, 3), 0.0f);
  ASSERT_TRUE(ReadImage(dir.path("a.png"), &back).ok());
  EXPECT_EQ(back.channels, 3);
}

TEST(ImageIo, ExifOrientationIsAppliedOnRead) {
  // A 4x2 landscape image whose EXIF orientation 6 says "rotate 90 degrees clockwise to view".
  testing::TempDir dir;
  const std::string path = dir.path("phone.jpg");
  OIIO::ImageSpec spec(4, 2, 3, OIIO::TypeDesc::UINT8);
  spec.attribute("Orientation", 6);
  std::vector<unsigned char> px(4 * 2 * 3, 0);
  for (int c = 0; c < 3; ++c) px[c] = 255;  // top-left pixel white
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out && out->open(path, spec) && out->write_image(OIIO::TypeDesc::UINT8, px.data()));
  out->close();
  Image upright;
  ASSERT_TRUE(ReadImage(path, &upright).ok());
  EXPECT_EQ(upright.width, 2);
  EXPECT_EQ(upright.height, 4);
  // The stored top-left corner ends at the top-right after a clockwise quarter turn.
  EXPECT_GT(upright.at(1, 0, 0), 0.5f);
  EXPECT_LT(upright.at(0, 0, 0), 0.5f);
  ImageReadOptions raw;
  raw.apply_orientation = false;
  ASSERT_TRUE(ReadImage(path, &upright, raw).ok());
  EXPECT_EQ(upright.width, 4);
}

TEST(ImageIo, CmykTiffIsConvertedToRgb) {
  testing::TempDir dir;
  const std::string path = dir.path("cmyk.tif");
  OIIO::ImageSpec spec(2, 1, 4, OIIO::TypeDesc::UINT8);
  spec.channelnames = {"C", "M", "Y", "K"};
  spec.attribute("tiff:ColorSpace", "CMYK");
  spec.attribute("oiio:ColorSpace", "CMYK");
  // Pixel 0: pure cyan ink (-> RGB 0,1,1); pixel 1: full black.
  const unsigned char px[8] = {255, 0, 0, 0, 0, 0, 0, 255};
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out && out->open(path, spec) && out->write_image(OIIO::TypeDesc::UINT8, px));
  out->close();
  Image rgb;
  ASSERT_TRUE(ReadImage(path, &rgb).ok());
  ASSERT_EQ(rgb.channels, 3);
  EXPECT_NEAR(rgb.at(0, 0, 0), 0.f, 0.02f);
  EXPECT_NEAR(rgb.at(0, 0, 1), 1.f, 0.02f);
  EXPECT_NEAR(rgb.at(0, 0, 2), 1.f, 0.02f);
  EXPECT_NEAR(rgb.at(1, 0, 0), 0.f, 0.02f);
}

TEST(ImageIo, ImagesAboveThePixelLimitAreRefusedBeforeDecoding) {
  testing::TempDir dir;
  ASSERT_TRUE(WriteImage(dir.path("big.png"), Image(200, 100, 3, 0.5f)).ok());
  ImageReadOptions o;
  o.max_pixels = 19'999;
  Image img;
  Status s = ReadImage(dir.path("big.png"), &img, o);
  EXPECT_EQ(s.code(), StatusCode::kInputError);
  EXPECT_NE(s.message().find("200x100"), std::string::npos);
  EXPECT_NE(s.message().find("big.png"), std::string::npos);
  EXPECT_TRUE(img.empty());
}

TEST(ImageIo, UnreadableFilesGiveErrorsNamingThem) {
  testing::TempDir dir;
  Image img;
  Status s = ReadImage(dir.path("missing.png"), &img);
  EXPECT_EQ(s.code(), StatusCode::kInputError);
  EXPECT_NE(s.message().find("missing.png"), std::string::npos);
  testing::WriteText(dir.path("junk.png"), "this is not a png");
  s = ReadImage(dir.path("junk.png"), &img);
  EXPECT_EQ(s.code(), StatusCode::kInputError);
  EXPECT_NE(s.message().find("junk.png"), std::string::npos);
  // A truncated PNG.
  ASSERT_TRUE(WriteImage(dir.path("ok.png"), testing::MakeChecker(64, 64, 4)).ok());
  std::string bytes = testing::ReadText(dir.path("ok.png"));
  testing::WriteText(dir.path("cut.png"), bytes.substr(0, bytes.size() / 2));
  s = ReadImage(dir.path("cut.png"), &img);
  EXPECT_EQ(s.code(), StatusCode::kInputError) << s.message();
}

TEST(ImageIo, FailedWritesLeaveNothingBehind) {
  testing::TempDir dir;
  Status s = WriteImage(dir.path("no/such/folder/a.png"), Image(4, 4, 3));
  EXPECT_EQ(s.code(), StatusCode::kOutputError);
  s = WriteImage(dir.path("a.bmpx"), Image(4, 4, 3));
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(fs::is_empty(dir.dir()));
}

TEST(ImageIo, PngCompressionLevelChangesTheSizeNotThePixels) {
  testing::TempDir dir;
  Image img(256, 256, 3);
  for (int y = 0; y < 256; ++y)  // a smooth gradient with some texture: compressible
    for (int x = 0; x < 256; ++x)
      for (int c = 0; c < 3; ++c)
        img.at(x, y, c) = ((x + 2 * y + c * 37 + (x * y) % 7) % 256) / 255.f;
  ImageWriteOptions fast, small;
  fast.png_compression = 0;
  small.png_compression = 9;
  ASSERT_TRUE(WriteImage(dir.path("fast.png"), img, fast).ok());
  ASSERT_TRUE(WriteImage(dir.path("small.png"), img, small).ok());
  EXPECT_LT(fs::file_size(dir.path("small.png")), fs::file_size(dir.path("fast.png")) / 2);
  Image a, b;
  ASSERT_TRUE(ReadImage(dir.path("fast.png"), &a).ok());
  ASSERT_TRUE(ReadImage(dir.path("small.png"), &b).ok());
  EXPECT_EQ(a.pixels, b.pixels);
  ImageWriteOptions bad;
  bad.png_compression = 10;
  EXPECT_EQ(WriteImage(dir.path("bad.png"), img, bad).code(), StatusCode::kInvalidArgument);
  EXPECT_FALSE(fs::exists(dir.path("bad.png")));
}

TEST(ImageIo, EncodedImagesDecodeBack) {
  Image img = testing::MakeChecker(16, 8, 4);
  std::vector<uint8_t> bytes;
  ASSERT_TRUE(EncodeImage(img, "png", &bytes).ok());
  Image back;
  ASSERT_TRUE(DecodeImage(bytes, "memory", &back).ok());
  EXPECT_LE(testing::MaxAbsDifference(img, back), 0.51f / 255);
  EXPECT_EQ(DecodeImage({1, 2, 3}, "memory", &back).code(), StatusCode::kInputError);
}

}  // namespace
}  // namespace headclone
