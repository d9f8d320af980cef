#include "support/fixtures.h"

#include <sys/wait.h>

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace headclone::testing {
namespace fs = std::filesystem;

Mesh MakeUvSphere(double radius, int rings, int segments, const Eigen::Vector3d& center) {
  Mesh m;
  const int nv = (rings - 1) * segments + 2;
  m.V.resize(nv, 3);
  m.V.row(0) = (center + Eigen::Vector3d(0, radius, 0)).transpose();
  for (int r = 1; r < rings; ++r) {
    const double theta = M_PI * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * M_PI * s / segments;
      m.V.row(1 + (r - 1) * segments + s) =
          (center + radius * Eigen::Vector3d(std::sin(theta) * std::sin(phi), std::cos(theta),
                                             std::sin(theta) * std::cos(phi)))
              .transpose();
    }
  }
  m.V.row(nv - 1) = (center + Eigen::Vector3d(0, -radius, 0)).transpose();
  // UV grid with a duplicated column at u = 1 (the seam).
  m.UV.resize((rings + 1) * (segments + 1), 2);
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s <= segments; ++s)
      m.UV.row(r * (segments + 1) + s) << double(s) / segments, 1.0 - double(r) / rings;
  auto vid = [&](int r, int s) {
    if (r == 0) return 0;
    if (r == rings) return nv - 1;
    return 1 + (r - 1) * segments + (s % segments);
  };
  auto tid = [&](int r, int s) { return r * (segments + 1) + s; };
  std::vector<Eigen::RowVector3i> F, T;
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      // Counter-clockwise seen from outside.
      if (r > 0) {
        F.emplace_back(vid(r, s), vid(r + 1, s), vid(r, s + 1));
        T.emplace_back(tid(r, s), tid(r + 1, s), tid(r, s + 1));
      }
      if (r < rings - 1) {
        F.emplace_back(vid(r, s + 1), vid(r + 1, s), vid(r + 1, s + 1));
        T.emplace_back(tid(r, s + 1), tid(r + 1, s), tid(r + 1, s + 1));
      }
    }
  }
  m.F.resize(F.size(), 3);
  m.FUV.resize(T.size(), 3);
  for (size_t i = 0; i < F.size(); ++i) {
    m.F.row(i) = F[i];
    m.FUV.row(i) = T[i];
  }
  // Drop the UV rows no face uses (the pole rows have one corner per segment).
  EnsureParts(&m);
  return m;
}

Mesh MakeFlatGrid(int h) {
  Mesh m;
  const int n = 2 * h + 1;
  m.V.resize(n * n, 3);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) m.V.row(y * n + x) << x - h, y - h, 0;
  m.F.resize(2 * (n - 1) * (n - 1), 3);
  int f = 0;
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      const int a = y * n + x;
      m.F.row(f++) << a, a + 1, a + n + 1;
      m.F.row(f++) << a, a + n + 1, a + n;
    }
  return m;
}

Mesh MakeBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  Mesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i)
    m.V.row(i) << ((i & 1) ? b.x() : a.x()), ((i & 2) ? b.y() : a.y()), ((i & 4) ? b.z() : a.z());
  m.F.resize(12, 3);
  m.F << 0, 2, 1, 1, 2, 3,  // z = min (facing -z)
      4, 5, 6, 5, 7, 6,     // z = max
      0, 1, 4, 1, 5, 4,     // y = min
      2, 6, 3, 3, 6, 7,     // y = max
      0, 4, 2, 2, 4, 6,     // x = min
      1, 3, 5, 3, 7, 5;     // x = max
  EnsureParts(&m);
  return m;
}

Mesh MakeQuad(double h, double z) {
  Mesh m;
  m.V.resize(4, 3);
  m.V << -h, -h, z, h, -h, z, h, h, z, -h, h, z;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 0, 2, 3;
  m.UV.resize(4, 2);
  m.UV << 0, 0, 1, 0, 1, 1, 0, 1;
  m.FUV = m.F;
  EnsureParts(&m);
  return m;
}

Image MakeChecker(int width, int height, int cells, const Eigen::Vector3f& a,
                  const Eigen::Vector3f& b) {
  Image img(width, height, 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const int cx = x * cells / width, cy = y * cells / height;
      Eigen::Vector3f c = ((cx + cy) % 2 == 0) ? a : b;
      if (cx == 0 && cy == 0) c = {0.9f, 0.1f, 0.1f};
      for (int k = 0; k < 3; ++k) img.at(x, y, k) = c[k];
    }
  }
  return img;
}

Mesh MakeTwoPartTexturedMesh() {
  Mesh skin = MakeUvSphere(50.0, 12, 16);
  Material skin_mat;
  skin_mat.name = "skin";
  skin_mat.base_color = {1, 1, 1};
  skin_mat.texture = MakeChecker(64, 32, 8);
  skin.materials = {skin_mat};
  skin.parts = {{"skin", 0}};
  Mesh eye = MakeUvSphere(8.0, 6, 8, Eigen::Vector3d(20, 10, 45));
  eye.UV.setConstant(0.5);
  Material eye_mat;
  eye_mat.name = "eye";
  eye_mat.base_color = {0.1f, 0.2f, 0.9f};
  eye.materials = {eye_mat};
  eye.parts = {{"eye", 0}};
  AppendMesh(eye, &skin);
  return skin;
}

void AddTestMorphAnimation(Mesh* mesh) {
  MorphTarget up{"raise", Eigen::MatrixXd::Zero(mesh->V.rows(), 3)};
  up.dV.col(1).setConstant(2.0);
  MorphTarget out{"inflate", 0.1 * mesh->V};
  mesh->morph_targets = {up, out};
  MorphAnimation anim;
  anim.name = "clip";
  anim.times = Eigen::Vector3d(0, 0.5, 1.0);
  anim.weights.resize(3, 2);
  anim.weights << 0, 0, 1, 0.25, 0, 1;
  mesh->animations = {anim};
}

TempDir::TempDir() {
  static int counter = 0;
  std::random_device rd;
  dir_ =
      fs::temp_directory_path() / ("headclone_test_" + std::to_string(::getpid()) + "_" +
                                   std::to_string(counter++) + "_" + std::to_string(rd() % 100000));
  fs::create_directories(dir_);
}
TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}
std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string SharedDataDir() {
  const fs::path p = fs::path(HEADCLONE_SOURCE_DIR) / ".." / "shared" / "data";
  std::error_code ec;
  return fs::is_directory(p, ec) ? p.lexically_normal().string() : std::string();
}

float MaxAbsDifference(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.channels != b.channels) return INFINITY;
  float m = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) m = std::max(m, std::abs(a.pixels[i] - b.pixels[i]));
  return m;
}

std::string GltfValidatorMissing() {
  if (std::system("node --version > /dev/null 2>&1") != 0) return "node is not installed";
  if (!std::filesystem::exists(std::string(HEADCLONE_SOURCE_DIR) +
                               "/tools/gltf_validator/node_modules/gltf-validator"))
    return "gltf-validator is not installed (cd tools/gltf_validator && npm ci)";
  return "";
}

CommandResult RunCommand(const std::string& command) {
  CommandResult r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

CommandResult RunHeadclone(const std::string& args, bool display) {
  return RunCommand(std::string(display ? "xvfb-run -a -s '-screen 0 1920x1080x24' " : "") +
                    HEADCLONE_BINARY + " " + args + " 2>/dev/null");
}

nlohmann::json ValidateGlb(const std::string& glb) {
  const std::string dir = std::string(HEADCLONE_SOURCE_DIR) + "/tools/gltf_validator";
  return nlohmann::json::parse(RunCommand("node " + dir + "/validate.mjs " + glb + " 2>&1").out,
                               nullptr, false);
}

std::string MakeGlb(const nlohmann::json& doc, const std::string& bin) {
  std::string json = doc.dump();
  while (json.size() % 4) json += ' ';
  std::string data = bin;
  while (data.size() % 4) data += '\0';
  auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const size_t total = 12 + 8 + json.size() + (data.empty() ? 0 : 8 + data.size());
  std::string out = "glTF" + u32(2) + u32(static_cast<uint32_t>(total)) +
                    u32(static_cast<uint32_t>(json.size())) + u32(0x4E4F534Au) + json;  // "JSON"
  if (!data.empty()) out += u32(static_cast<uint32_t>(data.size())) + u32(0x004E4942u) + data;
  return out;
}

}  // namespace headclone::testing
