// Image reading and writing through OpenImageIO: the only file of the project that includes it.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

#include "core/atomic_file.h"
#include "core/image.h"

namespace headclone {
namespace {
namespace oiio = OIIO;

bool IsCmyk(const oiio::ImageSpec& spec) {
  if (spec.nchannels != 4) return false;
  std::string names;
  for (const auto& n : spec.channelnames) names += n;
  if (names == "CMYK") return true;
  const std::string cs = spec.get_string_attribute("tiff:ColorSpace");
  const std::string js = spec.get_string_attribute("jpeg:ColorSpace");
  return cs == "CMYK" || js == "CMYK" ||
         spec.get_int_attribute("tiff:PhotometricInterpretation") == 5;
}

// Converts what OpenImageIO decoded (any channel count, any type) into our float layout.
Status FromImageBuf(const oiio::ImageBuf& buf_in, const std::string& what,
                    const ImageReadOptions& options, Image* image) {
  // A copy only when the EXIF orientation turns the image; the pixels are converted to floats
  // in bands of rows (no float copy of the whole image beside the result).
  oiio::ImageBuf turned;
  if (options.apply_orientation && buf_in.orientation() != 1) {
    turned = oiio::ImageBufAlgo::reorient(buf_in);
    if (turned.has_error()) return Status::InputError(what + ": cannot apply EXIF orientation");
  }
  const oiio::ImageBuf& buf = turned.initialized() ? turned : buf_in;
  const oiio::ImageSpec& spec = buf.spec();
  const int w = spec.width, h = spec.height, nc = spec.nchannels;
  const bool cmyk = IsCmyk(spec);
  const bool has_alpha = !cmyk && (nc == 2 || nc >= 4);
  const int out_c = (options.keep_alpha && has_alpha) ? 4 : 3;
  *image = Image(w, h, out_c);
  constexpr int kBandRows = 64;
  std::vector<float> raw;
  for (int y0 = 0; y0 < h; y0 += kBandRows) {
    const int y1 = std::min(h, y0 + kBandRows);
    raw.resize(static_cast<size_t>(w) * (y1 - y0) * nc);
    if (!buf.get_pixels(oiio::ROI(spec.x, spec.x + w, spec.y + y0, spec.y + y1, 0, 1, 0, nc),
                        oiio::TypeDesc::FLOAT, raw.data())) {
      return Status::InputError(what + ": cannot decode pixels: " + buf.geterror());
    }
    for (size_t i = static_cast<size_t>(w) * y0, n = static_cast<size_t>(w) * y1; i < n; ++i) {
      const float* p = &raw[(i - static_cast<size_t>(w) * y0) * nc];
      float* q = &image->pixels[i * out_c];
      if (cmyk) {
        // Adobe-style CMYK JPEGs store inverted values; OpenImageIO hands back plain 0..1 ink.
        const float k = p[3];
        q[0] = (1.f - p[0]) * (1.f - k);
        q[1] = (1.f - p[1]) * (1.f - k);
        q[2] = (1.f - p[2]) * (1.f - k);
      } else if (nc <= 2) {
        q[0] = q[1] = q[2] = p[0];
      } else {
        q[0] = p[0];
        q[1] = p[1];
        q[2] = p[2];
      }
      if (out_c == 4) q[3] = p[nc == 2 ? 1 : 3];
      for (int c = 0; c < out_c; ++c) {
        if (!std::isfinite(q[c])) q[c] = 0.f;
        q[c] = std::clamp(q[c], 0.f, 1.f);
      }
    }
  }
  return Status::Ok();
}

Status CheckSpec(const oiio::ImageSpec& spec, const std::string& what,
                 const ImageReadOptions& options) {
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) {
    return Status::InputError(what + ": image has no pixels");
  }
  const int64_t pixels = static_cast<int64_t>(spec.width) * spec.height;
  if (pixels > options.max_pixels) {
    return Status::InputError(what + ": image is " + std::to_string(spec.width) + "x" +
                              std::to_string(spec.height) + ", more than the limit of " +
                              std::to_string(options.max_pixels) + " pixels");
  }
  return Status::Ok();
}

Status ReadFromInput(oiio::ImageInput* in, const std::string& what, const ImageReadOptions& options,
                     Image* image) {
  const oiio::ImageSpec spec = in->spec();
  Status s = CheckSpec(spec, what, options);
  if (!s.ok()) return s;
  oiio::ImageBuf buf(spec);
  if (!in->read_image(0, 0, 0, spec.nchannels, spec.format, buf.localpixels())) {
    return Status::InputError(what + ": cannot decode image: " + in->geterror());
  }
  // libjpeg decodes a cut file to its end with grey rows and only warns ("Premature end of JPEG
  // file"): such an image is refused; other decoder warnings are passed on.
  if (in->has_error()) {
    const std::string warning = in->geterror();
    std::string lower = warning;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (lower.find("premature end") != std::string::npos)
      return Status::InputError(what + ": truncated image (" + warning + ")");
    spdlog::warn("{}: {}", what, warning);
  }
  return FromImageBuf(buf, what, options, image);
}

// libpng's PNG_FILTER_UP for every row: libpng's adaptive choice among the five filters takes
// half as long again for a head's preview, and makes the file 0.5 % smaller.
constexpr int kPngFilterUp = 0x20;

// Integer samples of a float image, rounded to nearest and clamped (NaN as 0), as OpenImageIO's
// own conversion does, with the alpha channel dropped when `rgb_only`.
template <typename T>
std::vector<T> Quantize(const Image& image, bool rgb_only) {
  const int in_c = image.channels, out_c = rgb_only && in_c == 4 ? 3 : in_c;
  const size_t n = static_cast<size_t>(image.width) * image.height;
  std::vector<T> out(n * out_c);
  constexpr float kMax = static_cast<float>(std::numeric_limits<T>::max());
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < out_c; ++c) {
      const float v = image.pixels[i * in_c + c];
      out[i * out_c + c] = static_cast<T>(v == v ? std::clamp(v * kMax + 0.5f, 0.f, kMax) : 0.f);
    }
  return out;
}

// The spec of an image written with `bits` per sample (alpha dropped when `rgb_only`).
oiio::ImageSpec WriteSpec(const Image& image, int bits, bool rgb_only) {
  const int channels = rgb_only && image.channels == 4 ? 3 : image.channels;
  oiio::ImageSpec spec(image.width, image.height, channels,
                       bits == 16 ? oiio::TypeDesc::UINT16 : oiio::TypeDesc::UINT8);
  if (channels == 4) spec.alpha_channel = 3;
  return spec;
}

Status CheckWritable(const Image& image, const std::string& what, const ImageWriteOptions& o) {
  if (image.empty() || (image.channels != 1 && image.channels != 3 && image.channels != 4) ||
      image.pixels.size() != static_cast<size_t>(image.width) * image.height * image.channels) {
    return Status::InvalidArgument(what + ": image to write is empty or malformed");
  }
  if (o.bits != 8 && o.bits != 16) return Status::InvalidArgument(what + ": bits must be 8 or 16");
  if (o.png_compression < 0 || o.png_compression > 9)
    return Status::InvalidArgument(what + ": PNG compression must be in 0..9");
  if (o.jpeg_quality < 1 || o.jpeg_quality > 100) {
    return Status::InvalidArgument(what + ": JPEG quality must be in 1..100");
  }
  return Status::Ok();
}

}  // namespace

float Image::Sample(double x, double y, int c) const {
  const double fx = std::clamp(x - 0.5, 0.0, static_cast<double>(width - 1));
  const double fy = std::clamp(y - 0.5, 0.0, static_cast<double>(height - 1));
  const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
  const int x1 = std::min(x0 + 1, width - 1), y1 = std::min(y0 + 1, height - 1);
  const float ax = static_cast<float>(fx - x0), ay = static_cast<float>(fy - y0);
  const float top = at(x0, y0, c) * (1 - ax) + at(x1, y0, c) * ax;
  const float bot = at(x0, y1, c) * (1 - ax) + at(x1, y1, c) * ax;
  return top * (1 - ay) + bot * ay;
}

Image ToRgb(const Image& image) {
  if (image.channels == 3) return image;
  Image out(image.width, image.height, 3);
  for (size_t i = 0, n = static_cast<size_t>(image.width) * image.height; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      out.pixels[i * 3 + c] = image.pixels[i * image.channels + (image.channels == 1 ? 0 : c)];
    }
  }
  return out;
}

Status ReadImage(const std::string& path, Image* image, const ImageReadOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return Status::InputError(path + ": no such file");
  }
  auto in = oiio::ImageInput::open(path);
  if (!in) {
    return Status::InputError(path + ": not a readable image (" + oiio::geterror() + ")");
  }
  return ReadFromInput(in.get(), path, options, image);
}

Status ReadPhotoCameraInfo(const std::string& path, PhotoCameraInfo* info) {
  *info = PhotoCameraInfo();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    return Status::InputError(path + ": no such file");
  auto in = oiio::ImageInput::open(path);
  if (!in) return Status::InputError(path + ": not a readable image (" + oiio::geterror() + ")");
  const oiio::ImageSpec& spec = in->spec();
  for (const auto& a : spec.extra_attribs) {
    const std::string name = a.name().string();
    if (name.rfind("Exif:", 0) == 0 || name == "Orientation" || name == "Make" || name == "Model")
      info->exif = true;
  }
  auto number = [&](const char* name) {
    const oiio::ParamValue* p = spec.find_attribute(name);
    if (!p) return 0.0;
    const double v = p->get_float();
    return std::isfinite(v) && v > 0 ? v : 0.0;
  };
  if (const double f35 = number("Exif:FocalLengthIn35mmFilm"); f35 >= 5 && f35 <= 2000) {
    info->focal_35mm = f35;
    info->focal_source = "FocalLengthIn35mmFilm";
    return Status::Ok();
  }
  // The sensor's size from the focal plane's resolution (pixels per unit: 2 inch, 3 cm, 4 mm) and
  // the picture's size as the camera took it (PixelX/YDimension: a resized copy keeps them).
  const double f = number("Exif:FocalLength"), xres = number("Exif:FocalPlaneXResolution"),
               yres = number("Exif:FocalPlaneYResolution");
  const int unit = static_cast<int>(number("Exif:FocalPlaneResolutionUnit"));
  const double unit_mm = unit == 3 ? 10.0 : unit == 4 ? 1.0 : 25.4;
  const double px_w =
                   number("Exif:PixelXDimension") > 0 ? number("Exif:PixelXDimension") : spec.width,
               px_h = number("Exif:PixelYDimension") > 0 ? number("Exif:PixelYDimension")
                                                         : spec.height;
  if (f > 0 && xres > 0 && yres > 0) {
    const double w_mm = px_w / xres * unit_mm, h_mm = px_h / yres * unit_mm;
    const double f35 = f * 43.2666 / std::hypot(w_mm, h_mm);
    if (f35 >= 5 && f35 <= 2000) {
      info->focal_35mm = f35;
      info->focal_source = "FocalLength and FocalPlaneResolution";
    }
  }
  return Status::Ok();
}

Status WriteImage(const std::string& path, const Image& image, const ImageWriteOptions& options) {
  Status s = CheckWritable(image, path, options);
  if (!s.ok()) return s;
  const std::string ext = LowerExtension(path);
  if (ext != ".png" && ext != ".jpg" && ext != ".jpeg" && ext != ".tif" && ext != ".tiff") {
    return Status::InvalidArgument(path + ": unsupported image extension '" + ext +
                                   "' (use .png, .jpg or .tif)");
  }
  const bool jpeg = ext == ".jpg" || ext == ".jpeg";  // (JPEG has no alpha)
  const int bits = jpeg ? 8 : options.bits;
  oiio::ImageSpec spec = WriteSpec(image, bits, jpeg);
  std::vector<uint8_t> bytes;
  std::vector<uint16_t> words;
  if (bits == 16)
    words = Quantize<uint16_t>(image, jpeg);
  else
    bytes = Quantize<uint8_t>(image, jpeg);
  if (jpeg) spec.attribute("Compression", "jpeg:" + std::to_string(options.jpeg_quality));
  if (ext == ".png") {
    spec.attribute("png:compressionLevel", options.png_compression);
    spec.attribute("png:filter", kPngFilterUp);
  }
  // The buffer wraps the samples (no copy).
  oiio::ImageBuf buf(spec, bits == 16 ? static_cast<void*>(words.data()) : bytes.data());
  return WriteFileAtomically(path, [&](const std::string& tmp) {
    if (!buf.write(tmp))
      return Status::OutputError(path + ": cannot write image: " + buf.geterror());
    return Status::Ok();
  });
}

Status EncodeImage(const Image& image, const std::string& format, std::vector<uint8_t>* bytes,
                   const ImageWriteOptions& options) {
  Status s = CheckWritable(image, "embedded " + format, options);
  if (!s.ok()) return s;
  const bool jpeg = format == "jpeg";
  if (!jpeg && format != "png") return Status::InvalidArgument("cannot encode image as " + format);
  Image rgb;  // embedded JPEGs are RGB: grey replicated, alpha dropped
  if (jpeg && image.channels != 3) rgb = ToRgb(image);
  const Image& src = rgb.empty() ? image : rgb;
  const std::vector<uint8_t> samples = Quantize<uint8_t>(src, false);
  oiio::Filesystem::IOVecOutput vec(*bytes);
  bytes->clear();
  auto out = oiio::ImageOutput::create(jpeg ? "a.jpg" : "a.png");
  if (!out) return Status::ProcessingError("no " + format + " encoder: " + oiio::geterror());
  oiio::ImageSpec spec = WriteSpec(src, 8, false);
  if (jpeg) spec.attribute("Compression", "jpeg:" + std::to_string(options.jpeg_quality));
  if (!jpeg) {
    spec.attribute("png:compressionLevel", options.png_compression);
    spec.attribute("png:filter", kPngFilterUp);
  }
  void* ioproxy = &vec;
  spec.attribute("oiio:ioproxy", oiio::TypeDesc::PTR, &ioproxy);
  if (!out->open("a", spec) || !out->write_image(oiio::TypeDesc::UINT8, samples.data()) ||
      !out->close()) {
    return Status::ProcessingError("cannot encode " + format + ": " + out->geterror());
  }
  return Status::Ok();
}

Status DecodeImage(const std::vector<uint8_t>& bytes, const std::string& what, Image* image,
                   const ImageReadOptions& options) {
  if (bytes.empty()) return Status::InputError(what + ": empty image data");
  oiio::Filesystem::IOMemReader mem(bytes.data(), bytes.size());
  void* ioproxy = &mem;
  oiio::ImageSpec config;
  config.attribute("oiio:ioproxy", oiio::TypeDesc::PTR, &ioproxy);
  const bool png = bytes.size() > 4 && bytes[0] == 0x89 && bytes[1] == 'P';
  const bool jpg = bytes.size() > 2 && bytes[0] == 0xFF && bytes[1] == 0xD8;
  if (!png && !jpg) return Status::InputError(what + ": embedded image is neither PNG nor JPEG");
  auto in = oiio::ImageInput::open(png ? "a.png" : "a.jpg", &config);
  if (!in) return Status::InputError(what + ": cannot decode embedded image: " + oiio::geterror());
  return ReadFromInput(in.get(), what, options, image);
}

}  // namespace headclone
