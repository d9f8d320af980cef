// `cmake --install` as a user runs it: the prefix, moved elsewhere, runs real jobs on its own data,
// and with an installed item removed it says so instead of falling back to the source tree
// (core/data_folder.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "jobs/web_page.h"
#include "support/fixtures.h"

namespace headclone {
namespace {
namespace fs = std::filesystem;

const std::string kSource = HEADCLONE_SOURCE_DIR;
const std::string kBuild = HEADCLONE_BUILD_DIR;

std::string Bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Installs the build into `prefix` (cmake --install), then moves the prefix to `moved`.
void InstallAndMove(const fs::path& prefix, const fs::path& moved) {
  const testing::CommandResult r = testing::RunCommand("'" CMAKE_COMMAND "' --install '" + kBuild +
                                                       "' --prefix '" + prefix.string() + "'");
  ASSERT_EQ(r.code, 0) << r.out;
  fs::rename(prefix, moved);
}

// Runs a binary with the data environment variables unset (plus `env`), stderr into stdout.
testing::CommandResult RunClean(const fs::path& exe, const std::string& args,
                                const std::string& env = "") {
  return testing::RunCommand("env -u HEADCLONE_GENERIC_MODELS -u HEADCLONE_WEB_VIEWER " + env +
                             " '" + exe.string() + "' " + args + " 2>&1");
}

bool ThreeInstalled() {
  return fs::exists(kSource + "/web/node_modules/three/build/three.module.js");
}

TEST(Install, PutsTheBinaryItsDataTheCompletionAndTheDocsUnderThePrefix) {
  testing::TempDir dir;
  InstallAndMove(dir.dir() / "prefix", dir.dir() / "moved");
  const fs::path p = dir.dir() / "moved";
  EXPECT_TRUE(fs::is_regular_file(p / "bin/headclone"));
  const fs::path data = p / "share/headclone";
  for (const fs::directory_entry& e : fs::directory_iterator(kSource + "/generic_models"))
    EXPECT_TRUE(Bytes(data / "generic_models" / e.path().filename()) == Bytes(e.path()))
        << e.path();
  EXPECT_TRUE(Bytes(data / "models/frontal_face_detector.dat") ==
              Bytes(kBuild + "/models/frontal_face_detector.dat"));
  EXPECT_TRUE(Bytes(data / "models/detection_calibration.json") ==
              Bytes(kBuild + "/models/detection_calibration.json"));
  EXPECT_TRUE(fs::is_regular_file(data / "examples/expressions.txt"));
  for (const auto& [source, dest] : kWebPageFiles) {
    if (source.starts_with("node_modules/") && !ThreeInstalled()) continue;
    EXPECT_TRUE(Bytes(data / "web" / source) == Bytes(kSource + "/web/" + source)) << source;
  }
  EXPECT_EQ(Bytes(p / "share/bash-completion/completions/headclone"),
            testing::RunHeadclone("completion bash").out);
  EXPECT_TRUE(fs::is_regular_file(p / "share/doc/headclone/README.md"));
  EXPECT_TRUE(fs::is_regular_file(p / "share/doc/headclone/docs/cli.md"));
}

TEST(Install, MovedPrefixRunsTheDemoOnItsOwnDataAsTheBuildTreeDoes) {
  testing::TempDir dir;
  InstallAndMove(dir.dir() / "prefix", dir.dir() / "moved");
  const fs::path exe = dir.dir() / "moved/bin/headclone";

  testing::CommandResult r =
      RunClean(exe, "-q demo --size 256 --out '" + dir.path("installed") + "'");
  ASSERT_EQ(r.code, 0) << r.out;
  r = RunClean(HEADCLONE_BINARY, "-q demo --size 256 --out '" + dir.path("built") + "'");
  ASSERT_EQ(r.code, 0) << r.out;
  int compared = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir.path("built"))) {
    if (e.path().extension() == ".json") continue;  // timings and the output paths
    EXPECT_TRUE(Bytes(dir.dir() / "installed" / e.path().filename()) == Bytes(e.path()))
        << e.path().filename();
    ++compared;
  }
  EXPECT_GT(compared, 3);

  // Without its installed calibration file the binary says so and measures the calibration
  // itself: the same head.
  const fs::path data = dir.dir() / "moved/share/headclone";
  fs::remove(data / "models/detection_calibration.json");
  r = RunClean(exe, "demo --size 256 --out '" + dir.path("measured") + "'");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("/models/detection_calibration.json: cannot open; calibrating on the "
                       "generic head's own photos instead"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find(kBuild), std::string::npos) << r.out;
  EXPECT_TRUE(Bytes(dir.dir() / "measured/head.glb") == Bytes(dir.dir() / "built/head.glb"));

  // Without its installed generic head, then its face detector, the binary finds none: the
  // source and build trees are out of its reach (the compiler may have split a path into pieces,
  // so that a message may show a mix of the two).
  fs::remove_all(data / "generic_models");
  r = RunClean(exe, "demo --size 256 --out '" + dir.path("none") + "'");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("/generic_models/generic_head.wrl: no such file"), std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find(kSource), std::string::npos) << r.out;
  // The environment variable still comes first.
  r = RunClean(exe, "-q demo --size 256 --out '" + dir.path("env") + "'",
               "HEADCLONE_GENERIC_MODELS='" + kSource + "/generic_models'");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Bytes(dir.dir() / "env/head.glb") == Bytes(dir.dir() / "built/head.glb"));
  fs::remove(data / "models/frontal_face_detector.dat");
  r = RunClean(exe, "demo --size 256 --out '" + dir.path("none") + "'",
               "HEADCLONE_GENERIC_MODELS='" + kSource + "/generic_models'");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("/models/frontal_face_detector.dat: face detector not found"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find(kBuild), std::string::npos) << r.out;
}

TEST(Install, MovedPrefixWritesAWebPageFromItsOwnViewer) {
  if (!ThreeInstalled()) GTEST_SKIP() << "three.js is not in web/node_modules (npm ci in web/)";
  testing::TempDir dir;
  InstallAndMove(dir.dir() / "prefix", dir.dir() / "moved");
  const fs::path exe = dir.dir() / "moved/bin/headclone";
  const fs::path data = dir.dir() / "moved/share/headclone";
  testing::CommandResult r =
      RunClean(exe, "-q convert '" + (data / "generic_models/generic_head.wrl").string() + "' '" +
                        dir.path("head.glb") + "' --mpa-targets");
  ASSERT_EQ(r.code, 0) << r.out;
  r = RunClean(exe, "--json web '" + dir.path("head.glb") + "' --out '" + dir.path("page") + "'");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const auto& [source, dest] : kWebPageFiles)
    EXPECT_TRUE(Bytes(dir.dir() / "page" / dest) == Bytes(kSource + "/web/" + source)) << dest;
  // Without the installed viewer there is none: the message names the installed path.
  fs::remove_all(data / "web");
  r = RunClean(exe, "web '" + dir.path("head.glb") + "' --out '" + dir.path("none") + "'");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("/web/page/viewer.css is missing"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find(kSource), std::string::npos) << r.out;
  // $HEADCLONE_WEB_VIEWER comes first.
  r = RunClean(exe, "-q web '" + dir.path("head.glb") + "' --out '" + dir.path("env") + "'",
               "HEADCLONE_WEB_VIEWER='" + kSource + "/web'");
  EXPECT_EQ(r.code, 0) << r.out;
}

}  // namespace
}  // namespace headclone
