#pragma once
// Images: a plain float pixel buffer plus reading/writing through OpenImageIO (image_io.cc is the
// only file that includes OpenImageIO).

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"

namespace headclone {

/// Interleaved float pixels in [0,1], row 0 at the top. channels is 1 (grey), 3 (RGB) or 4 (RGBA).
struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<float> pixels;  ///< width * height * channels values

  Image() = default;
  Image(int w, int h, int c, float fill = 0.f)
      : width(w), height(h), channels(c), pixels(static_cast<size_t>(w) * h * c, fill) {}

  bool empty() const { return width <= 0 || height <= 0; }
  float& at(int x, int y, int c) {
    return pixels[(static_cast<size_t>(y) * width + x) * channels + c];
  }
  float at(int x, int y, int c) const {
    return pixels[(static_cast<size_t>(y) * width + x) * channels + c];
  }
  /// Bilinear sample at continuous pixel coordinates (pixel centres at integer + 0.5), clamped.
  float Sample(double x, double y, int c) const;
};

/// A sample as a byte: 255 v rounded to nearest, halves up (std::lround's result for 0 <= v <= 1:
/// the float product plus one half is exact in double), clamped to 0..255, NaN as 0. Inline, for
/// per-pixel loops (no libm call per sample).
inline uint8_t ToByte(float v) {
  const double x = static_cast<double>(255.f * v) + 0.5;
  return x > 0 ? static_cast<uint8_t>(x < 255.0 ? x : 255.0) : 0;
}

/// Returns an RGB copy (grey replicated, alpha dropped).
Image ToRgb(const Image& image);

struct ImageReadOptions {
  /// Images with more pixels than this are refused before decoding (decompression bombs). The
  /// default admits a 100-megapixel photo.
  int64_t max_pixels = 100'000'000;
  /// Apply the EXIF Orientation tag so that the pixels are upright (phone photos).
  bool apply_orientation = true;
  /// Keep an alpha channel as a 4th channel; otherwise the result is RGB.
  bool keep_alpha = false;
};

/// Reads JPEG, PNG, TIFF (8/16-bit, float; grey, grey+alpha, RGB, RGBA, CMYK) into an RGB (or RGBA)
/// float image. Errors name the file.
Status ReadImage(const std::string& path, Image* image, const ImageReadOptions& options = {});

/// What a photo's EXIF says about its camera.
struct PhotoCameraInfo {
  bool exif = false;      ///< the file carries EXIF (a camera or a phone wrote it)
  double focal_35mm = 0;  ///< 35 mm-equivalent focal length (mm); 0: the file does not say
  /// Where focal_35mm came from: "FocalLengthIn35mmFilm", "FocalLength and FocalPlaneResolution"
  /// (the sensor's size from its pixel pitch), or empty.
  std::string focal_source;
};

/// Reads the camera information of an image file's header (no pixels are decoded). Errors name
/// the file.
Status ReadPhotoCameraInfo(const std::string& path, PhotoCameraInfo* info);

struct ImageWriteOptions {
  int jpeg_quality = 95;  ///< 1..100, for .jpg/.jpeg
  int bits = 8;           ///< 8 or 16 (16 only for PNG and TIFF)
  /// zlib level of PNG files, 0..9. The default 1 is zlib's fastest; its default 6 makes a
  /// head's preview a sixth smaller.
  int png_compression = 1;
};

/// Writes by extension (.png, .jpg/.jpeg, .tif/.tiff) to a temporary file renamed into place.
Status WriteImage(const std::string& path, const Image& image,
                  const ImageWriteOptions& options = {});

/// Encodes to PNG or JPEG bytes in memory (`format` "png" or "jpeg"), for embedding in glTF.
Status EncodeImage(const Image& image, const std::string& format, std::vector<uint8_t>* bytes,
                   const ImageWriteOptions& options = {});

/// Decodes PNG or JPEG bytes (an embedded glTF image). `what` names the source in errors.
Status DecodeImage(const std::vector<uint8_t>& bytes, const std::string& what, Image* image,
                   const ImageReadOptions& options = {});

}  // namespace headclone
