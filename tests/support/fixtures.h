#pragma once
// Synthetic meshes and images with known answers for the tests.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/mesh.h"

namespace headclone::testing {

/// A UV sphere of `radius` centred at `center` with a texture seam at u = 0/1 (so FUV != F),
/// #V = (rings - 1) * segments + 2.
Mesh MakeUvSphere(double radius, int rings, int segments,
                  const Eigen::Vector3d& center = Eigen::Vector3d::Zero());

/// An axis-aligned box [min, max], 8 vertices, 12 outward-facing triangles, no UVs.
Mesh MakeBox(const Eigen::Vector3d& min, const Eigen::Vector3d& max);

/// A square in the z = `z` plane from (-h,-h) to (h,h) facing +z, UVs 0..1 across it.
Mesh MakeQuad(double h, double z = 0.0);

/// A flat grid in z = 0 facing +z, `h` mm either way, one vertex a millimetre (two triangles a
/// cell).
Mesh MakeFlatGrid(int h);

/// A checkerboard RGB image with `cells` cells across, alternating `a` and `b`, and a red
/// top-left cell so that flips show.
Image MakeChecker(int width, int height, int cells, const Eigen::Vector3f& a = {0.9f, 0.9f, 0.9f},
                  const Eigen::Vector3f& b = {0.1f, 0.2f, 0.6f});

/// A two-part textured mesh: "skin" (sphere with checker texture) and "eye" (small sphere, plain
/// blue material).
Mesh MakeTwoPartTexturedMesh();

/// Gives `mesh` two named morph targets, "raise" (every vertex 2 units up) and "inflate" (0.1 of
/// each position), and a 3-key weight clip "clip" at 0, 0.5 and 1 s.
void AddTestMorphAnimation(Mesh* mesh);

/// A fresh empty folder below the system temp folder, removed by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

/// The bytes of a .glb made of a JSON document and a binary chunk (each padded to 4 bytes as glTF
/// asks; no binary chunk when `bin` is empty): for files no writer would make.
std::string MakeGlb(const nlohmann::json& doc, const std::string& bin = "");

/// Writes a text file (test inputs).
void WriteText(const std::string& path, const std::string& text);
std::string ReadText(const std::string& path);

/// ../shared/data from the source tree, or "" when it is absent (tests then skip).
std::string SharedDataDir();

/// What a command printed on stdout and its exit code (-1 when it did not exit normally).
struct CommandResult {
  int code = -1;
  std::string out;
};
/// Runs a shell command (stderr as the command line says), capturing stdout.
CommandResult RunCommand(const std::string& command);
/// Runs the headclone binary with `args`, stderr dropped; under Xvfb (`xvfb-run -a`, a 1920 x
/// 1080 screen) when `display` is set.
CommandResult RunHeadclone(const std::string& args, bool display = false);

/// "" when the Khronos glTF validator (tools/gltf_validator) can run, else why not.
std::string GltfValidatorMissing();
/// Runs the validator on a .glb: {"errors", "warnings", "messages"}, or a discarded JSON value
/// when its output is not JSON.
nlohmann::json ValidateGlb(const std::string& glb);

/// Largest absolute difference between two images of equal size (or +inf).
float MaxAbsDifference(const Image& a, const Image& b);

}  // namespace headclone::testing
