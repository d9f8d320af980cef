// make_face_detector OUT: dlib's frontal face detector (the HOG detector that dlib ships as a
// compressed string inside the library) decoded once and written in dlib's plain serialization.
// The build runs it; PhotoNormalizer then loads OUT in milliseconds instead of decoding the
// compressed copy (0.4-0.5 s of CPU) in every process.

#include <dlib/image_processing/frontal_face_detector.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <system_error>

#include "core/atomic_file.h"

int main(int argc, char** argv) {
  using headclone::Status;
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_face_detector OUT\n");
    return 2;
  }
  const std::filesystem::path out = argv[1];
  std::error_code ec;
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path(), ec);
  const Status s = headclone::WriteFileAtomically(out.string(), [&](const std::string& tmp) {
    try {
      dlib::frontal_face_detector detector = dlib::get_frontal_face_detector();
      dlib::serialize(tmp) << detector;
    } catch (const std::exception& e) {
      return Status::OutputError(tmp + ": " + e.what());
    }
    return Status::Ok();
  });
  if (!s.ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    return 1;
  }
  return 0;
}
