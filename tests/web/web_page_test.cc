// `headclone web`: the page's files, its failures, and the page itself in headless Chromium
// (tests/web/page_check.py drives it over the DevTools protocol; skipped with a message when
// Chromium, python3 or three.js is not installed: tools/setup.sh and tools/build.sh install them).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/image.h"
#include "core/mesh_io.h"
#include "support/fixtures.h"

namespace headclone {
namespace {
namespace fs = std::filesystem;

const std::string kWeb = std::string(HEADCLONE_SOURCE_DIR) + "/web";
// page_check.py's window is 800 pixels wide; the panel on the right takes 280 of them.
constexpr int kViewWidth = 800 - 280;

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// The generic head with its MPA morph targets (convert --mpa-targets) and a one-second clip that
// opens the jaw and closes it again: keys at 0, 0.5 and 1 s with open_jaw (else the first
// target) at 0, 1, 0. Returns the target the clip moves.
std::string WriteTestHead(const std::string& glb) {
  const std::string generic =
      std::string(HEADCLONE_SOURCE_DIR) + "/generic_models/generic_head.wrl";
  EXPECT_EQ(testing::RunHeadclone("convert " + generic + " " + glb + " --mpa-targets").code, 0);
  Mesh head;
  EXPECT_TRUE(ReadMesh(glb, &head).ok());
  if (head.morph_targets.empty()) return "";
  int target = 0;
  for (size_t t = 0; t < head.morph_targets.size(); ++t)
    if (head.morph_targets[t].name == "open_jaw") target = static_cast<int>(t);
  MorphAnimation clip;
  clip.name = "open_and_close";
  clip.times = Eigen::Vector3d(0, 0.5, 1);
  clip.weights = Eigen::MatrixXd::Zero(3, head.morph_targets.size());
  clip.weights(1, target) = 1;
  head.animations = {clip};
  EXPECT_TRUE(WriteMesh(glb, head).ok());
  return head.morph_targets[target].name;
}

// headclone with the web viewer folder `viewer` ($HEADCLONE_WEB_VIEWER), stderr dropped.
testing::CommandResult HeadcloneWithViewer(const std::string& viewer, const std::string& args) {
  return testing::RunCommand("HEADCLONE_WEB_VIEWER='" + viewer + "' " + HEADCLONE_BINARY + " " +
                             args + " 2>/dev/null");
}

std::string ThreeMissing() {
  if (!fs::exists(kWeb + "/node_modules/three/build/three.module.js"))
    return "three.js is not installed (cd web && npm ci; tools/build.sh does it)";
  return "";
}

TEST(WebPage, WritesThePageWithTheGlbAndThreeJs) {
  if (const std::string why = ThreeMissing(); !why.empty()) GTEST_SKIP() << why;
  testing::TempDir dir;
  WriteTestHead(dir.path("in.glb"));
  const testing::CommandResult r =
      testing::RunHeadclone("--json web " + dir.path("in.glb") + " --out " + dir.path("page"));
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["clips"], nlohmann::json::array({"open_and_close"}));
  EXPECT_GT(j["morph_targets"].size(), 0u);
  for (const auto& file : j["files"])
    EXPECT_TRUE(fs::is_regular_file(dir.path("page/" + file.get<std::string>()))) << file;
  EXPECT_EQ(Bytes(dir.path("page/head.glb")), Bytes(dir.path("in.glb")));
  EXPECT_EQ(Bytes(dir.path("page/three/three.module.js")),
            Bytes(kWeb + "/node_modules/three/build/three.module.js"));
  // No staging folder is left behind.
  for (const auto& e : fs::directory_iterator(dir.path("page")))
    EXPECT_NE(e.path().filename().string().rfind(".headclone", 0), 0u) << e.path();

  // A head folder: its animation.glb (animate's output, with the clip) before its head.glb.
  fs::create_directory(dir.path("head"));
  testing::WriteText(dir.path("head/head.glb"), Bytes(dir.path("page/head.glb")));
  nlohmann::json k = nlohmann::json::parse(
      testing::RunHeadclone("--json web " + dir.path("head") + " --out " + dir.path("p2")).out);
  EXPECT_EQ(k["glb"], dir.path("head/head.glb"));
  fs::copy_file(dir.path("head/head.glb"), dir.path("head/animation.glb"));
  k = nlohmann::json::parse(
      testing::RunHeadclone("--json web " + dir.path("head") + " --out " + dir.path("p2")).out);
  EXPECT_EQ(k["glb"], dir.path("head/animation.glb"));
}

TEST(WebPage, FailuresLeaveNoPage) {
  testing::TempDir dir;
  const std::string glb = dir.path("in.glb");
  WriteTestHead(glb);
  // Without three.js (the page's sources alone): an input error that names what to run, and no
  // output folder.
  fs::create_directories(dir.path("viewer"));
  fs::copy(kWeb + "/page", dir.path("viewer/page"), fs::copy_options::recursive);
  testing::CommandResult r =
      HeadcloneWithViewer(dir.path("viewer"), "--json web " + glb + " --out " + dir.path("page"));
  EXPECT_EQ(r.code, 3);
  nlohmann::json j = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_TRUE(j.is_object()) << r.out;
  EXPECT_NE(j["error"].get<std::string>().find("npm ci"), std::string::npos) << j["error"];
  EXPECT_FALSE(fs::exists(dir.path("page")));
  // A folder without a glb, a file that is not a glb, a malformed glb.
  fs::create_directory(dir.path("empty"));
  testing::WriteText(dir.path("bad.glb"), "glTF but not really");
  for (const std::string& head : {dir.path("empty"), dir.path("missing.glb"), dir.path("bad.glb"),
                                  std::string(HEADCLONE_SOURCE_DIR) + "/README.md"}) {
    EXPECT_EQ(testing::RunHeadclone("web " + head + " --out " + dir.path("page")).code, 3) << head;
    EXPECT_FALSE(fs::exists(dir.path("page"))) << head;
  }
  // The page into the head's own folder: refused (its head.glb would replace the head's).
  EXPECT_EQ(testing::RunHeadclone("web " + glb + " --out " + dir.path("")).code, 2);
  EXPECT_FALSE(fs::exists(dir.path("index.html")));
  if (!ThreeMissing().empty()) return;
  // A folder where the page's index.html goes: an output error, and nothing else moved in.
  fs::create_directories(dir.path("taken/index.html"));
  EXPECT_EQ(testing::RunHeadclone("web " + glb + " --out " + dir.path("taken")).code, 5);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path("taken")), fs::directory_iterator()), 1);
}

// Pixels of the view (left of the panel) where `a` and `b` differ by more than 8 of 255.
int ChangedPixels(const Image& a, const Image& b) {
  int changed = 0;
  for (int y = 0; y < std::min(a.height, b.height); ++y)
    for (int x = 0; x < std::min({a.width, b.width, kViewWidth}); ++x)
      for (int c = 0; c < 3; ++c)
        if (std::abs(a.at(x, y, c) - b.at(x, y, c)) > 8.f / 255) {
          ++changed;
          break;
        }
  return changed;
}

// Pixels of the view's middle third that are not the page's background (#262a30).
int HeadPixels(const Image& shot) {
  const float background[3] = {0x26 / 255.f, 0x2a / 255.f, 0x30 / 255.f};
  int head = 0;
  for (int y = shot.height / 3; y < 2 * shot.height / 3; ++y)
    for (int x = kViewWidth / 3; x < 2 * kViewWidth / 3; ++x)
      for (int c = 0; c < 3; ++c)
        if (std::abs(shot.at(x, y, c) - background[c]) > 8.f / 255) {
          ++head;
          break;
        }
  return head;
}

TEST(WebPage, ShowsTheHeadAndItsControlsInChromium) {
  if (std::system("command -v chromium > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no chromium (Debian's chromium: tools/setup.sh installs it)";
  if (std::system("command -v python3 > /dev/null 2>&1") != 0) GTEST_SKIP() << "no python3";
  if (const std::string why = ThreeMissing(); !why.empty()) GTEST_SKIP() << why;
  testing::TempDir dir;
  const std::string target = WriteTestHead(dir.path("in.glb"));
  ASSERT_FALSE(target.empty());
  ASSERT_EQ(testing::RunHeadclone("web " + dir.path("in.glb") + " --out " + dir.path("page")).code,
            0);
  const testing::CommandResult r =
      testing::RunCommand("python3 " HEADCLONE_PAGE_CHECK " " + dir.path("page") + " " +
                          dir.path("shots") + " " + target);
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_TRUE(j.is_object()) << r.out;
  ASSERT_EQ(j["status"], "ready") << j.dump(1);
  EXPECT_EQ(j["console_errors"], nlohmann::json::array()) << j.dump(1);
  EXPECT_EQ(j["report"]["errors"], nlohmann::json::array()) << j.dump(1);
  if (!j["console_warnings"].empty()) std::cout << "console warnings: " << j["console_warnings"];
  EXPECT_EQ(j["report"]["clips"][0]["name"], "open_and_close");
  EXPECT_EQ(j["report"]["scrub_time"], "0.50");
  EXPECT_EQ(j["report"]["button"], "play");  // paused by the scrub
  Mesh head;
  ASSERT_TRUE(ReadMesh(dir.path("in.glb"), &head).ok());
  EXPECT_EQ(j["report"]["targets"].size(), head.morph_targets.size());

  // An address that names a target the head has not: the page says so.
  EXPECT_EQ(j["report"]["bad_link_status"], "error");
  EXPECT_NE(j["report"]["bad_link_message"].get<std::string>().find("no_such_target"),
            std::string::npos)
      << j["report"]["bad_link_message"];

  std::map<std::string, Image> shots;
  for (const char* step : {"loaded", "target", "played", "scrubbed", "linked"}) {
    ASSERT_TRUE(ReadImage(j["screenshots"][step].get<std::string>(), &shots[step]).ok()) << step;
    ASSERT_GE(shots[step].width, kViewWidth) << step;
  }
  // The head is in the middle of the view, lit and textured (not one flat colour).
  EXPECT_GT(HeadPixels(shots["loaded"]), kViewWidth * shots["loaded"].height / 9 / 4);
  // The slider at 1, the clip played a moment and the clip scrubbed to its middle move the face;
  // the clip's middle is the slider's weight, so those two look alike.
  const int target_changed = ChangedPixels(shots["loaded"], shots["target"]);
  EXPECT_GT(target_changed, 200);
  EXPECT_GT(ChangedPixels(shots["loaded"], shots["played"]), 200);
  EXPECT_GT(ChangedPixels(shots["loaded"], shots["scrubbed"]), 200);
  EXPECT_LT(ChangedPixels(shots["target"], shots["scrubbed"]), target_changed / 10);
  // The address ?clip=0&t=0.5 shows what scrubbing there does.
  EXPECT_LT(ChangedPixels(shots["scrubbed"], shots["linked"]), target_changed / 10);
}

}  // namespace
}  // namespace headclone
