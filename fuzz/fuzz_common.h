#pragma once
// Shared by the harnesses: a private temporary folder per process (mkdtemp, removed at exit)
// holding a 1x1 texture "tex.png" that the mesh seeds reference, and writing an input into a file
// there, for the readers that take a path.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/generic_head.h"

namespace headclone::fuzz {

inline const std::string& TempFolder() {
  // On the heap, never destroyed: the atexit handler below runs after static destructors.
  static const std::string* folder = [] {
    std::string t = (std::filesystem::temp_directory_path() / "headclone_fuzz_XXXXXX").string();
    if (!mkdtemp(t.data())) {
      std::perror("mkdtemp");
      std::abort();
    }
    static constexpr unsigned char kPng[] = {
        0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48,
        0x44, 0x52, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x02, 0x00, 0x00,
        0x00, 0x90, 0x77, 0x53, 0xde, 0x00, 0x00, 0x00, 0x0c, 0x49, 0x44, 0x41, 0x54, 0x78,
        0x9c, 0x63, 0x38, 0x31, 0xad, 0x09, 0x00, 0x04, 0x0a, 0x01, 0xe1, 0x10, 0x39, 0xee,
        0x84, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
    std::ofstream(t + "/tex.png", std::ios::binary)
        .write(reinterpret_cast<const char*>(kPng), sizeof kPng);
    auto* f = new std::string(t);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(TempFolder(), ec);
    });
    return f;
  }();
  return *folder;
}

/// Writes `size` bytes to TempFolder()/name and returns the path (aborts if it cannot).
inline std::string WriteInput(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = TempFolder() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::perror(path.c_str());
    std::abort();
  }
  return path;
}

/// The generic head, loaded once per process (aborts if it does not load).
inline const GenericHead& Generic() {
  static const GenericHead* head = [] {
    auto* h = new GenericHead;
    if (Status s = LoadGenericHead(DefaultGenericModelsFolder(), h); !s.ok()) {
      std::fprintf(stderr, "fuzz: the generic head does not load: %s\n", s.message().c_str());
      std::abort();
    }
    return h;
  }();
  return *head;
}

}  // namespace headclone::fuzz
