// The headclone binary as a user runs it: exit codes, --json summaries, outputs.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "core/generic_head.h"
#include "core/mesh_io.h"
#include "support/fixtures.h"

namespace headclone {
namespace {
namespace fs = std::filesystem;

using RunResult = testing::CommandResult;
RunResult Headclone(const std::string& args) { return testing::RunHeadclone(args); }

TEST(Cli, VersionAndHelpSucceed) {
  RunResult r = Headclone("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("headclone"), std::string::npos);
  r = Headclone("render --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("Example"), std::string::npos);
}

TEST(Cli, BadArgumentsExitWithTwo) {
  EXPECT_EQ(Headclone("").code, 2);
  EXPECT_EQ(Headclone("frobnicate").code, 2);
  EXPECT_EQ(Headclone("info").code, 2);
  EXPECT_EQ(Headclone("render x.obj -o y.png --size 3").code, 2);
  EXPECT_EQ(Headclone("render x.obj -o y.png --view top").code, 2);
  // --json gives a summary for usage errors too, and an unknown subcommand is named.
  RunResult r = Headclone("--json frobnicate");
  EXPECT_EQ(r.code, 2);
  nlohmann::json j = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_TRUE(j.is_object()) << r.out;
  EXPECT_EQ(j["ok"], false);
  EXPECT_EQ(j["exit_code"], 2);
  EXPECT_NE(j["error"].get<std::string>().find("unknown subcommand 'frobnicate'"),
            std::string::npos)
      << j["error"];
  r = Headclone("--json render x.obj -o y.png --size 3");
  j = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_TRUE(j.is_object()) << r.out;
  EXPECT_NE(j["error"].get<std::string>().find("--size"), std::string::npos) << j["error"];
}

TEST(Cli, EverySubcommandsHelpListsTheGlobalFlagsAndAViewsChoices) {
  for (const char* sub : {"info", "convert", "render", "photos", "demo", "animate", "view", "edit",
                          "scan", "batch", "web", "completion"}) {
    const RunResult r = Headclone(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    for (const char* flag : {"--json", "--quiet", "--verbose"})
      EXPECT_NE(r.out.find(flag), std::string::npos) << sub << " " << flag;
  }
  for (const char* sub : {"animate", "render"})
    EXPECT_NE(Headclone(std::string(sub) + " --help")
                  .out.find("--view TEXT:{front,side,left,right,three-quarter,back}"),
              std::string::npos)
        << sub;
  // --json after the subcommand also gives a usage error as JSON.
  const nlohmann::json j = nlohmann::json::parse(Headclone("photos --json").out, nullptr, false);
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["exit_code"], 2);
  EXPECT_NE(j["error"].get<std::string>().find("--front"), std::string::npos) << j["error"];
}

// What a command shows on a terminal (util-linux's script gives it one), stdout and stderr.
RunResult OnATerminal(const std::string& args) {
  return testing::RunCommand("script -qfec \"'" HEADCLONE_BINARY "' " + args + "\" /dev/null");
}

TEST(Cli, AnimateAndBatchShowWhatTheyDoOnATerminalFromTheStart) {
  if (std::system("command -v script > /dev/null 2>&1") != 0) GTEST_SKIP() << "no script";
  testing::TempDir dir;
  std::ofstream(dir.path("s.txt")) << "0 0.2 joy 1\n";
  const std::string head = DefaultGenericModelsFolder() + "/generic_head.wrl";
  RunResult r = OnATerminal("animate " + head + " --script " + dir.path("s.txt") + " -o " +
                            dir.path("anim") + " --size 64 --fps 10");
  EXPECT_EQ(r.code, 0) << r.out;
  const size_t reading = r.out.find("building its MPA rig");
  EXPECT_LT(reading, r.out.find("rendering frame 1 of 3")) << r.out;
  // The batch says so while its fitter is prepared, then draws its bar before the first scan.
  testing::WriteText(dir.path("bad.wrl"), "#VRML V2.0 utf8\nShape { geometry IndexedFace");
  r = OnATerminal("batch " + dir.path("bad.wrl") + " --out " + dir.path("heads"));
  EXPECT_EQ(r.code, 3) << r.out;
  const size_t preparing = r.out.find("reading the generic head and preparing the scan fitter");
  EXPECT_EQ(preparing, 0u) << r.out;  // the first thing shown
  EXPECT_LT(preparing, r.out.find("] 0/1")) << r.out;
  EXPECT_LT(r.out.find("] 0/1"), r.out.find("bad: failed")) << r.out;
}

TEST(Cli, InfoReportsCountsAsJson) {
  testing::TempDir dir;
  ASSERT_TRUE(WriteMesh(dir.path("m.obj"), testing::MakeTwoPartTexturedMesh()).ok());
  RunResult r = Headclone("--json info " + dir.path("m.obj"));
  ASSERT_EQ(r.code, 0);
  auto j = nlohmann::json::parse(r.out);
  const Mesh m = testing::MakeTwoPartTexturedMesh();
  EXPECT_EQ(j["vertices"], m.num_vertices());
  EXPECT_EQ(j["triangles"], m.num_faces());
  EXPECT_EQ(j["parts"].size(), 2u);
  EXPECT_TRUE(j["uvs"].get<bool>());
  EXPECT_EQ(j["textures"][0]["width"], 64);
}

TEST(Cli, UnreadableOrMalformedInputExitsWithThree) {
  testing::TempDir dir;
  RunResult r = Headclone("--json info " + dir.path("missing.wrl"));
  EXPECT_EQ(r.code, 3);
  auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["ok"].get<bool>());
  EXPECT_NE(j["error"].get<std::string>().find("missing.wrl"), std::string::npos);
  testing::WriteText(dir.path("bad.wrl"), "#VRML V2.0 utf8\nShape { geometry IndexedFaceSet {");
  EXPECT_EQ(Headclone("convert " + dir.path("bad.wrl") + " " + dir.path("o.glb")).code, 3);
  EXPECT_FALSE(fs::exists(dir.path("o.glb")));
}

TEST(Cli, ConvertCarriesTheTextureAlong) {
  testing::TempDir dir;
  ASSERT_TRUE(WriteMesh(dir.path("m.wrl"), testing::MakeTwoPartTexturedMesh()).ok());
  ASSERT_EQ(Headclone("convert " + dir.path("m.wrl") + " " + dir.path("m.glb")).code, 0);
  ASSERT_EQ(Headclone("convert " + dir.path("m.glb") + " " + dir.path("n.obj")).code, 0);
  EXPECT_TRUE(fs::exists(dir.path("n.mtl")));
  Mesh back;
  ASSERT_TRUE(ReadMesh(dir.path("n.obj"), &back).ok());
  EXPECT_TRUE(back.has_texture());
  EXPECT_EQ(Headclone("convert " + dir.path("m.wrl") + " " + dir.path("m.stl")).code, 2);
  EXPECT_EQ(Headclone("convert " + dir.path("m.wrl") + " " + dir.path("no/dir/m.obj")).code, 5);
}

TEST(Cli, ConvertWritesAPartNameThatIsNotUtf8AsUtf8) {
  testing::TempDir dir;
  // An OBJ group named in Latin-1 (0xE4 is a-umlaut): glTF's JSON must be UTF-8.
  testing::WriteText(dir.path("latin1.obj"),
                     "v 0 0 0\nv 10 0 0\nv 0 10 0\ng Gesicht\xE4\nf 1 2 3\n");
  const RunResult r = Headclone("convert " + dir.path("latin1.obj") + " " + dir.path("l.glb"));
  ASSERT_EQ(r.code, 0);
  Mesh back;
  ASSERT_TRUE(ReadMesh(dir.path("l.glb"), &back).ok());
  EXPECT_EQ(back.parts[0].name, "Gesicht\xC3\xA4");
}

TEST(Cli, ConvertWithArkitBlendshapesWritesTheArkitAndVisemeTargets) {
  testing::TempDir dir;
  const std::string generic = DefaultGenericModelsFolder() + "/generic_head.wrl";
  RunResult r =
      Headclone("--json convert " + generic + " " + dir.path("a.glb") + " --blendshapes arkit");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["morph_targets"], 25 + 38 + 15);
  Mesh back;
  ASSERT_TRUE(ReadMesh(dir.path("a.glb"), &back).ok());
  std::map<std::string, int> names;
  for (const MorphTarget& t : back.morph_targets) ++names[t.name];
  for (const char* n : {"open_jaw", "jawOpen", "eyeBlinkLeft", "mouthSmileRight", "viseme_aa"})
    EXPECT_EQ(names[n], 1) << n;
  EXPECT_EQ(Headclone("convert " + generic + " " + dir.path("b.glb") + " --blendshapes apple").code,
            2);
  // A mesh of another topology cannot carry them: bad input.
  ASSERT_TRUE(WriteMesh(dir.path("box.obj"), testing::MakeBox({0, 0, 0}, {1, 1, 1})).ok());
  EXPECT_EQ(
      Headclone("convert " + dir.path("box.obj") + " " + dir.path("c.glb") + " --blendshapes arkit")
          .code,
      3);
}

TEST(Cli, RenderWritesAnImageOfTheMesh) {
  testing::TempDir dir;
  ASSERT_TRUE(WriteMesh(dir.path("m.glb"), testing::MakeTwoPartTexturedMesh()).ok());
  RunResult r = Headclone("--json render " + dir.path("m.glb") + " -o " + dir.path("m.png") +
                          " --size 64 --view three-quarter");
  ASSERT_EQ(r.code, 0);
  auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["covered_pixels"].get<int>(), 64 * 64 / 4);
  Image img;
  ASSERT_TRUE(ReadImage(dir.path("m.png"), &img).ok());
  EXPECT_EQ(img.width, 64);
}

TEST(Cli, PhotosWritesEveryOutputAndRefusesFacelessPhotos) {
  testing::TempDir dir;
  ASSERT_EQ(Headclone("demo --out " + dir.path("demo") + " --size 512").code, 0);
  for (const char* f :
       {"head.glb", "head.wrl", "features.json", "report.json", "preview.png", "subject_front.png"})
    EXPECT_TRUE(fs::exists(dir.path("demo/") + f)) << f;
  RunResult r = Headclone("--json photos --front " + dir.path("demo/subject_front.png") +
                          " --side " + dir.path("demo/subject_side.png") + " --out " +
                          dir.path("clone") + " --texture-size 512 --texture-quality 80");
  ASSERT_EQ(r.code, 0);
  const nlohmann::json report = nlohmann::json::parse(r.out);
  EXPECT_TRUE(report["side_used"].get<bool>());
  EXPECT_EQ(report["texture"]["size"].get<int>(), 512);
  for (const auto& f : report["outputs"])
    EXPECT_TRUE(fs::exists(dir.path("clone/") + f.get<std::string>())) << f;
  Image texture;
  ASSERT_TRUE(ReadImage(dir.path("clone/texture.jpg"), &texture).ok());
  EXPECT_EQ(texture.width, 512);
  // Every model format comes back textured, the text formats through texture.jpg beside them.
  for (const char* f : {"head.glb", "head.wrl", "head.iv", "head.obj"}) {
    Mesh head;
    ASSERT_TRUE(ReadMesh(dir.path("clone/") + f, &head).ok()) << f;
    EXPECT_EQ(head.num_faces(), 9556) << f;
    ASSERT_TRUE(head.has_uvs()) << f;
    const int skin = head.FindPart("skin");
    ASSERT_GE(skin, 0) << f;
    const Material& m = head.materials[head.parts[skin].material];
    EXPECT_EQ(m.texture.width, 512) << f;
    if (std::string(f) != "head.glb") {
      EXPECT_EQ(m.texture_name, "texture.jpg") << f;
    }
  }
  EXPECT_EQ(Headclone("photos --front " + dir.path("demo/subject_front.png") + " --out " +
                      dir.path("bad") + " --texture-size 100")
                .code,
            2);
  ASSERT_TRUE(WriteImage(dir.path("blank.png"), Image(256, 256, 3, 0.8f)).ok());
  r = Headclone("--json photos --front " + dir.path("blank.png") + " --out " + dir.path("none"));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(nlohmann::json::parse(r.out)["error"].get<std::string>().find("blank.png"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir.path("none/head.glb")));
  EXPECT_EQ(Headclone("photos --front " + dir.path("missing.jpg") + " --out " + dir.path("x")).code,
            3);
}

TEST(Cli, AnimatePlaysAScriptOnTheGenericHead) {
  testing::TempDir dir;
  std::ofstream(dir.path("s.txt")) << "# smile, then surprise\n0 0.4 joy 1\n0.3 0.3 surprise 0.8\n";
  const std::string head = DefaultGenericModelsFolder() + "/generic_head.wrl";
  RunResult r = Headclone("--json animate " + head + " --script " + dir.path("s.txt") + " -o " +
                          dir.path("out") + " --size 96 --fps 10 --video " + dir.path("out/s.avi"));
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"].get<int>(), 7);  // 0.6 s at 10 fps, both ends
  for (const char* f : {"frame_0000.png", "frame_0006.png", "animation.glb", "s.avi"})
    EXPECT_TRUE(fs::exists(dir.path("out/") + f)) << f;
  Image first, middle;
  ASSERT_TRUE(ReadImage(dir.path("out/frame_0000.png"), &first).ok());
  ASSERT_TRUE(ReadImage(dir.path("out/frame_0003.png"), &middle).ok());
  EXPECT_GT(testing::MaxAbsDifference(first, middle), 0.1);
  Mesh clip;
  ASSERT_TRUE(ReadMesh(dir.path("out/animation.glb"), &clip).ok());
  EXPECT_EQ(clip.morph_targets.size(), 25u);
  ASSERT_EQ(clip.animations.size(), 1u);
  // The glb plays again: morph targets instead of the rig.
  r = Headclone("animate " + dir.path("out/animation.glb") + " --script " + dir.path("s.txt") +
                " -o " + dir.path("again") + " --size 64");
  EXPECT_EQ(r.code, 0) << r.out;
  // Bad inputs: a script error names the line (exit 3); no source at all is a usage error.
  std::ofstream(dir.path("bad.txt")) << "0 1 joy 1\n0 1 grin 1\n";
  r = Headclone("--json animate " + head + " --script " + dir.path("bad.txt") + " -o " +
                dir.path("b"));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(nlohmann::json::parse(r.out)["error"].get<std::string>().find("bad.txt:2"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(Headclone("animate " + head + " -o " + dir.path("c")).code, 2);
  // The generic head as glb with its 25 MPA targets; a mesh of another topology is refused.
  r = Headclone("--json convert " + head + " " + dir.path("g.glb") + " --mpa-targets");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["morph_targets"].get<int>(), 25);
  EXPECT_EQ(Headclone("convert " + dir.path("out/frame_0000.png") + " " + dir.path("x.glb") +
                      " --mpa-targets")
                .code,
            3);
}

// An MP4's boxes, depth first: `f(type, payload, size)` for each; the containers on the way to the
// video sample description are entered.
template <class F>
void WalkMp4Boxes(const std::string& b, size_t from, size_t to, F&& f) {
  for (size_t at = from; at + 8 <= to;) {
    const size_t size = (uint32_t{static_cast<uint8_t>(b[at])} << 24) |
                        (uint32_t{static_cast<uint8_t>(b[at + 1])} << 16) |
                        (uint32_t{static_cast<uint8_t>(b[at + 2])} << 8) |
                        uint32_t{static_cast<uint8_t>(b[at + 3])};
    if (size < 8 || size > to - at) return;
    const std::string type = b.substr(at + 4, 4);
    f(type, at + 8, size - 8);
    for (const char* c : {"moov", "trak", "mdia", "minf", "stbl"})
      if (type == c) WalkMp4Boxes(b, at + 8, at + size, f);
    at += size;
  }
}

// The codec of an MP4's video track (its sample entry: "avc1" for H.264), the H.264 profile
// (avcC's profile_idc) and the number of samples (frames).
struct Mp4Video {
  std::string codec;
  int profile = -1, frames = -1;
};
Mp4Video ReadMp4Video(const std::string& b) {
  Mp4Video v;
  auto u8 = [&](size_t at) { return static_cast<int>(static_cast<uint8_t>(b[at])); };
  WalkMp4Boxes(b, 0, b.size(), [&](const std::string& type, size_t at, size_t size) {
    if (type == "stsd" && size >= 16) {
      v.codec = b.substr(at + 12, 4);  // version/flags, entry count, the entry's size
      const size_t avcc = b.find("avcC", at);
      if (avcc != std::string::npos && avcc + 6 < at + size) v.profile = u8(avcc + 5);
    }
    if (type == "stsz" && size >= 12)
      v.frames = (u8(at + 8) << 24) | (u8(at + 9) << 16) | (u8(at + 10) << 8) | u8(at + 11);
  });
  return v;
}

TEST(Cli, AnimateVideosAreWhatBrowsersPlay) {
  testing::TempDir dir;
  std::ofstream(dir.path("s.txt")) << "0 0.4 joy 1\n";
  const std::string head = DefaultGenericModelsFolder() + "/generic_head.wrl";
  RunResult r = Headclone("animate " + head + " --script " + dir.path("s.txt") + " -o " +
                          dir.path("out") + " --size 96 --fps 10 --video " + dir.path("s.mp4"));
  ASSERT_EQ(r.code, 0) << r.out;
  // H.264 (not MPEG-4 Part 2, "mp4v") in Baseline, Main or High profile: 8-bit 4:2:0.
  const Mp4Video mp4 = ReadMp4Video(testing::ReadText(dir.path("s.mp4")));
  EXPECT_EQ(mp4.codec, "avc1");
  EXPECT_TRUE(mp4.profile == 66 || mp4.profile == 77 || mp4.profile == 100) << mp4.profile;
  EXPECT_EQ(mp4.frames, 5);
  // WebM: the track's CodecID element (0x86, 5 bytes) says VP9.
  r = Headclone("animate " + head + " --script " + dir.path("s.txt") + " -o " + dir.path("out") +
                " --size 96 --fps 10 --video " + dir.path("s.webm"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(testing::ReadText(dir.path("s.webm")).find("\x86\x85V_VP9"), std::string::npos);
  // H.264 frames have even sizes; the message says so before anything is rendered.
  r = Headclone("--json animate " + head + " --script " + dir.path("s.txt") + " -o " +
                dir.path("odd") + " --size 95 --video " + dir.path("odd.mp4"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("even"), std::string::npos) << r.out;
}

TEST(Cli, ViewRunsTheRealWindowUnderXvfbAndSavesAScreenshot) {
  if (std::system("command -v xvfb-run > /dev/null 2>&1") != 0) GTEST_SKIP() << "no xvfb-run";
  testing::TempDir dir;
  std::ofstream(dir.path("s.txt")) << "0 1 surprise 1\n";
  const std::string head = DefaultGenericModelsFolder() + "/generic_head.wrl";
  const RunResult run = testing::RunHeadclone(
      "--json view " + head + " --script " + dir.path("s.txt") +
          " --frames 20 --no-vsync --width 640 --height 480 --screenshot " + dir.path("shot.png"),
      true);
  ASSERT_EQ(run.code, 0) << run.out;
  const std::string& out = run.out;
  EXPECT_EQ(nlohmann::json::parse(out)["frames"].get<int>(), 20);
  Image shot;
  ASSERT_TRUE(ReadImage(dir.path("shot.png"), &shot).ok());
  ASSERT_EQ(shot.width, 640);
  // The head fills the middle of the window (skin-coloured, not the backdrop); the panel is
  // drawn at the left (dark).
  const float r = shot.at(400, 240, 0), g = shot.at(400, 240, 1), b = shot.at(400, 240, 2);
  EXPECT_GT(r, g);
  EXPECT_GT(g, b);
  EXPECT_LT(shot.at(100, 100, 0), 0.4f);
  // No display: a clear error, not a crash.
  RunResult bare = Headclone("view " + head + " --frames 1");
  if (std::getenv("DISPLAY") == nullptr) {
    EXPECT_EQ(bare.code, 4);
  }
}

// A "scan" for the scan and batch commands: the generic head in centimetres (not its own mm),
// as OBJ with its textures beside it.
std::string WriteGenericScan(const testing::TempDir& dir, const std::string& name) {
  Mesh m;
  EXPECT_TRUE(ReadMesh(DefaultGenericModelsFolder() + "/generic_head.wrl", &m).ok());
  m.V *= 0.1;
  fs::create_directories(fs::path(dir.path(name)).parent_path());
  EXPECT_TRUE(WriteMesh(dir.path(name), m).ok());
  return dir.path(name);
}

TEST(Cli, ScanMakesAnAnimatableHeadWithThePhotoOutputs) {
  testing::TempDir dir;
  const std::string scan = WriteGenericScan(dir, "g.obj");
  RunResult r =
      Headclone("--json scan " + scan + " --out " + dir.path("out") + " --texture-size 512");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* f : {"head.glb", "head.wrl", "head.iv", "head.obj", "head.mtl", "texture.jpg",
                        "features.json", "report.json", "preview.png"})
    EXPECT_TRUE(fs::exists(dir.path("out/") + f)) << f;
  // The scan was in centimetres of the generic head: about 10 mm per unit came back.
  EXPECT_NEAR(j["scan"]["scale_mm_per_scan_unit"].get<double>(), 10.0, 1.0);
  EXPECT_FALSE(j["scan"]["orientation_searched"].get<bool>());
  EXPECT_GT(j["fine_fit"]["vertices_projected"].get<int>(), 100);
  EXPECT_LT(j["refine"]["rms_distance_mm"].get<double>(), 1.0);
  EXPECT_EQ(j["texture"]["size"].get<int>(), 512);
  Mesh head;
  ASSERT_TRUE(ReadMesh(dir.path("out/head.glb"), &head).ok());
  EXPECT_EQ(head.morph_targets.size(), 25u);
  // It animates like a photo clone.
  std::ofstream(dir.path("s.txt")) << "0 0.3 joy 1\n";
  r = Headclone("animate " + dir.path("out") + " --script " + dir.path("s.txt") + " -o " +
                dir.path("anim") + " --size 64 --fps 10");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(dir.path("anim/frame_0003.png")));
}

TEST(Cli, ScanRefusesMalformedScansAndWritesNothing) {
  testing::TempDir dir;
  const std::string header = "#VRML V2.0 utf8\n";
  const std::map<std::string, std::string> bad = {
      {"empty.wrl", ""},
      {"nofaces.wrl", header + "Shape { geometry IndexedFaceSet { coord Coordinate { point [0 0 0, "
                               "1 0 0, 0 1 0] } coordIndex [] } }\n"},
      {"nan.wrl", header + "Shape { geometry IndexedFaceSet { coord Coordinate { point [0 0 0, "
                           "1 nan 0, 0 1 0] } coordIndex [0 1 2 -1] } }\n"},
      {"range.wrl", header + "Shape { geometry IndexedFaceSet { coord Coordinate { point [0 0 0, "
                             "1 0 0, 0 1 0] } coordIndex [0 1 7 -1] } }\n"},
      {"notexture.wrl",
       header + "Shape { appearance Appearance { texture ImageTexture { url \"missing.jpg\" } } "
                "geometry IndexedFaceSet { coord Coordinate { point [0 0 0, 1 0 0, 0 1 0] } "
                "coordIndex [0 1 2 -1] } }\n"},
      {"outside.wrl",
       header + "Shape { appearance Appearance { texture ImageTexture { url \"../x.jpg\" } } "
                "geometry IndexedFaceSet { coord Coordinate { point [0 0 0, 1 0 0, 0 1 0] } "
                "coordIndex [0 1 2 -1] } }\n"},
  };
  for (const auto& [name, text] : bad) {
    testing::WriteText(dir.path(name), text);
    const RunResult r = Headclone("--json scan " + dir.path(name) + " --out " + dir.path("o"));
    EXPECT_EQ(r.code, 3) << name << ": " << r.out;
    const auto j = nlohmann::json::parse(r.out, nullptr, false);
    ASSERT_TRUE(j.is_object()) << name << ": " << r.out;
    EXPECT_NE(j["error"].get<std::string>().find(name), std::string::npos) << j["error"];
    EXPECT_FALSE(fs::exists(dir.path("o"))) << name;
  }
  // Read, but not a head.
  ASSERT_TRUE(WriteMesh(dir.path("box.obj"), testing::MakeTwoPartTexturedMesh()).ok());
  const RunResult r = Headclone("--json scan " + dir.path("box.obj") + " --out " + dir.path("o"));
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_FALSE(fs::exists(dir.path("o")));
}

// The files of an output folder that do not record timings, byte for byte.
std::map<std::string, std::string> Deterministic(const std::string& folder) {
  std::map<std::string, std::string> out;
  for (const char* f : {"head.glb", "head.obj", "head.wrl", "head.iv", "texture.jpg",
                        "features.json", "preview.png"})
    out[f] = testing::ReadText(folder + "/" + f);
  return out;
}

TEST(Cli, BatchConvertsGoodScansReportsBadOnesResumesAndShards) {
  testing::TempDir dir;
  WriteGenericScan(dir, "in/a.obj");
  WriteGenericScan(dir, "in/b.obj");
  testing::WriteText(dir.path("in/bad.wrl"), "#VRML V2.0 utf8\nShape { geometry IndexedFace");
  RunResult r = Headclone("--json batch " + dir.path("in") + " --out " + dir.path("all") +
                          " -j 2 --texture-size 256");
  EXPECT_EQ(r.code, 3) << r.out;  // one input was malformed; the others went on
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["converted"], 2);
  EXPECT_EQ(j["failed"], 1);
  const nlohmann::json file = nlohmann::json::parse(testing::ReadText(dir.path("all/batch.json")));
  ASSERT_EQ(file["items"].size(), 3u);
  for (const auto& it : file["items"]) {
    const bool bad = it["input"].get<std::string>().find("bad.wrl") != std::string::npos;
    EXPECT_EQ(it["status"], bad ? "failed" : "ok") << it;
    EXPECT_EQ(it["exit_code"], bad ? 3 : 0);
    EXPECT_EQ(fs::exists(it["output"].get<std::string>() + "/report.json"), !bad);
    if (bad) {
      EXPECT_NE(it["error"].get<std::string>().find("bad.wrl"), std::string::npos);
    } else {
      EXPECT_GT(it["stage_seconds"]["refine"].get<double>(), 0);
    }
  }
  for (const auto& e : fs::directory_iterator(dir.path("all")))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();

  // Interrupted after a: b left half-written. --resume skips a, redoes b, and b comes out as in
  // the uninterrupted batch.
  r = Headclone("batch " + dir.path("in/a.obj") + " --out " + dir.path("resumed") +
                " --texture-size 256");
  ASSERT_EQ(r.code, 0);
  fs::create_directories(dir.path("resumed/.b.partial"));
  testing::WriteText(dir.path("resumed/.b.partial/head.glb"), "half");
  const std::string a_before = testing::ReadText(dir.path("resumed/a/report.json"));
  r = Headclone("--json batch " + dir.path("in/a.obj") + " " + dir.path("in/b.obj") + " --out " +
                dir.path("resumed") + " --resume --texture-size 256");
  ASSERT_EQ(r.code, 0) << r.out;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["skipped"], 1);
  EXPECT_EQ(j["converted"], 1);
  EXPECT_EQ(testing::ReadText(dir.path("resumed/a/report.json")), a_before);  // not redone
  EXPECT_FALSE(fs::exists(dir.path("resumed/.b.partial")));
  {
    // File by file, byte for byte (gtest's diff of two large files would take all the memory
    // there is): a conversion does not depend on what else the process did before.
    const auto resumed = Deterministic(dir.path("resumed/b")),
               all = Deterministic(dir.path("all/b"));
    for (const auto& [name, bytes] : all)
      EXPECT_TRUE(resumed.at(name) == bytes) << name << " differs after --resume";
  }

  // Shards: a deterministic share each, together everything once.
  std::vector<std::string> seen;
  for (int i = 0; i < 2; ++i) {
    r = Headclone("--json batch " + dir.path("in") + " --out " + dir.path("all") +
                  " --resume --shard " + std::to_string(i) + "/2");
    const auto js = nlohmann::json::parse(r.out);
    for (const auto& it : js["items"]) seen.push_back(it["input"]);
    EXPECT_TRUE(fs::exists(dir.path("all/batch-shard-" + std::to_string(i) + "-of-2.json")));
  }
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(seen, (std::vector<std::string>{dir.path("in/a.obj"), dir.path("in/b.obj"),
                                            dir.path("in/bad.wrl")}));
  EXPECT_EQ(Headclone("batch " + dir.path("in") + " --out " + dir.path("x") + " --shard 2/2").code,
            2);
}

TEST(Cli, BatchKilledAtAnyMomentResumesToTheSameOutputs) {
  testing::TempDir dir;
  for (const char* n : {"in/a.obj", "in/b.obj", "in/c.obj"}) WriteGenericScan(dir, n);
  const std::string batch = std::string(HEADCLONE_BINARY) + " --quiet batch " + dir.path("in") +
                            " -j 2 --texture-size 256 --out ";
  ASSERT_EQ(testing::RunCommand(batch + dir.path("ref") + " > /dev/null 2>&1").code, 0);
  // SIGKILL at several moments (start-up, during the first scans, during the writes, near the
  // end), then --resume: every output as in the uninterrupted batch, no leftovers.
  for (const char* delay : {"0.2", "1.5", "3", "4.5", "6"}) {
    SCOPED_TRACE(std::string("killed after ") + delay + " s");
    const std::string out = dir.path(std::string("k") + delay);
    const RunResult killed =
        testing::RunCommand("(" + batch + out + " > /dev/null 2>&1 & pid=$!; sleep " + delay +
                            "; kill -9 $pid 2>/dev/null; wait $pid) > /dev/null 2>&1");
    (void)killed;  // it may have finished before the kill
    const RunResult r = testing::RunCommand(batch + out + " --resume > /dev/null 2>&1");
    ASSERT_EQ(r.code, 0);
    for (const char* n : {"a", "b", "c"}) {
      const auto got = Deterministic(out + "/" + n), want = Deterministic(dir.path("ref/") + n);
      for (const auto& [name, bytes] : want)
        EXPECT_TRUE(got.at(name) == bytes) << n << "/" << name << " differs";
    }
    const nlohmann::json j = nlohmann::json::parse(testing::ReadText(out + "/batch.json"));
    EXPECT_EQ(j["failed"], 0);
    EXPECT_EQ(j["converted"].get<int>() + j["skipped"].get<int>(), 3);
    for (const auto& e : fs::directory_iterator(out)) {
      const std::string name = e.path().filename().string();
      EXPECT_TRUE(name == "a" || name == "b" || name == "c" || name == "batch.json" ||
                  name == ".headclone.lock")
          << "left behind: " << name;
    }
  }
}

TEST(Cli, BatchStoppedBySigtermFinishesItsScanLeavesTheRestPendingAndResumes) {
  testing::TempDir dir;
  for (const char* n : {"in/a.obj", "in/b.obj", "in/c.obj", "in/d.obj"}) WriteGenericScan(dir, n);
  const std::string batch = std::string(HEADCLONE_BINARY) + " --quiet batch " + dir.path("in") +
                            " -j 1 --texture-size 256 --out " + dir.path("out");
  // SIGTERM (what scancel and a time limit send) as soon as the first output is complete.
  const RunResult r = testing::RunCommand(
      "(" + batch + " > /dev/null 2>&1 & pid=$!; n=0; until ls " + dir.path("out") +
      "/*/report.json > /dev/null 2>&1 || [ $n -gt 3000 ]; do sleep 0.02; n=$((n+1)); done; "
      "kill -TERM $pid; wait $pid; echo $?)");
  EXPECT_EQ(r.out.substr(0, 3), "143") << r.out;  // 128 + SIGTERM
  const nlohmann::json j = nlohmann::json::parse(testing::ReadText(dir.path("out/batch.json")));
  EXPECT_TRUE(j["cancelled"].get<bool>());
  EXPECT_FALSE(j["ok"].get<bool>());
  EXPECT_EQ(j["failed"], 0);
  EXPECT_GE(j["converted"].get<int>(), 1);
  EXPECT_GE(j["pending"].get<int>(), 1);
  EXPECT_EQ(j["converted"].get<int>() + j["pending"].get<int>(), 4);
  for (const auto& it : j["items"]) {
    const bool done = it["status"] == "ok";
    EXPECT_TRUE(done || it["status"] == "pending") << it;
    EXPECT_EQ(fs::exists(it["output"].get<std::string>()), done) << it;
  }
  for (const auto& e : fs::directory_iterator(dir.path("out")))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
  ASSERT_EQ(testing::RunCommand(batch + " --resume > /dev/null 2>&1").code, 0);
  const nlohmann::json resumed =
      nlohmann::json::parse(testing::ReadText(dir.path("out/batch.json")));
  EXPECT_EQ(resumed["converted"].get<int>() + resumed["skipped"].get<int>(), 4);
  EXPECT_EQ(resumed["skipped"], j["converted"]);
  EXPECT_EQ(resumed["pending"], 0);
}

// What a Slurm array does, without Slurm (tools/slurm_check.sh runs a real one): two tasks with
// the scheduler's variables, side by side on one folder, then the merge.
TEST(Cli, BatchShardsFromTheSchedulerRunSideBySideAndMerge) {
  testing::TempDir dir;
  WriteGenericScan(dir, "in/a.obj");
  WriteGenericScan(dir, "in/b.obj");
  testing::WriteText(dir.path("in/c.wrl"), "#VRML V2.0 utf8\nShape { geometry IndexedFace");
  auto task = [&](int id, const std::string& extra) {
    return "env -u JOB_COMPLETION_INDEX -u SLURM_ARRAY_TASK_MIN -u SLURM_ARRAY_TASK_MAX "
           "SLURM_ARRAY_TASK_ID=" +
           std::to_string(id) + " SLURM_ARRAY_TASK_COUNT=2 " + HEADCLONE_BINARY +
           " --quiet batch " + dir.path("in") + " --out " + dir.path("out") +
           " -j 1 --texture-size 256 --shard auto" + extra;
  };
  // Shard 0 has a and c (which fails: exit 3), shard 1 has b.
  RunResult r = testing::RunCommand("(" + task(0, "") + " & p=$!; " + task(1, "") +
                                    "; one=$?; wait $p; echo $? $one)");
  EXPECT_EQ(r.out.substr(0, 3), "3 0") << r.out;
  r = Headclone("--json batch --merge " + dir.path("out"));
  EXPECT_EQ(r.code, 3) << r.out;
  nlohmann::json j = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_TRUE(j.is_object()) << r.out;
  EXPECT_EQ(j["converted"], 2);
  EXPECT_EQ(j["failed"], 1);
  EXPECT_EQ(j["rerun"], (nlohmann::json{dir.path("in/c.wrl")}));
  EXPECT_EQ(j["rerun_shards"], (nlohmann::json{0}));
  std::vector<std::string> order;
  for (const auto& it : j["items"]) order.push_back(it["input"].get<std::string>());
  EXPECT_EQ(order, (std::vector<std::string>{dir.path("in/a.obj"), dir.path("in/b.obj"),
                                             dir.path("in/c.wrl")}));
  EXPECT_EQ(nlohmann::json::parse(testing::ReadText(dir.path("out/batch.json"))), j);
  EXPECT_EQ(testing::ReadText(dir.path("out/batch-rerun.txt")), dir.path("in/c.wrl") + "\n");
  EXPECT_TRUE(fs::is_regular_file(dir.path("out/a/report.json")));
  EXPECT_TRUE(fs::is_regular_file(dir.path("out/b/report.json")));

  // Shard 0 resubmitted alone (an array of one task, id 0) with the count; c fails again.
  r = testing::RunCommand(
      "env -u JOB_COMPLETION_INDEX SLURM_ARRAY_TASK_ID=0 SLURM_ARRAY_TASK_COUNT=1 "
      "SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_MAX=0 " +
      std::string(HEADCLONE_BINARY) + " --json batch " + dir.path("in") + " --out " +
      dir.path("out") + " --resume --shard auto --shard-count 2 2>/dev/null");
  EXPECT_EQ(r.code, 3) << r.out;
  j = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_TRUE(j.is_object()) << r.out;
  EXPECT_EQ(j["shard"], "0/2");
  EXPECT_EQ(j["skipped"], 1);

  // Refused with exit 2: no scheduler, a count without auto, --merge with a batch's arguments,
  // a batch without inputs or --out.
  r = testing::RunCommand("env -u SLURM_ARRAY_TASK_ID -u JOB_COMPLETION_INDEX -u SLURM_JOB_ID " +
                          std::string(HEADCLONE_BINARY) + " --json batch " + dir.path("in") +
                          " --out " + dir.path("x") + " --shard auto 2>/dev/null");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("neither SLURM_ARRAY_TASK_ID"), std::string::npos) << r.out;
  EXPECT_EQ(Headclone("batch " + dir.path("in") + " --out " + dir.path("x") +
                      " --shard 0/2 "
                      "--shard-count 2")
                .code,
            2);
  EXPECT_EQ(Headclone("batch " + dir.path("in") + " --merge " + dir.path("out")).code, 2);
  EXPECT_EQ(Headclone("batch --merge " + dir.path("out") + " --resume").code, 2);
  r = Headclone("--json batch --out " + dir.path("x"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("INPUTS is required"), std::string::npos) << r.out;
  EXPECT_EQ(Headclone("batch " + dir.path("in")).code, 2);
  EXPECT_FALSE(fs::exists(dir.path("x")));
  // A merge of a folder without shard reports: exit 3, naming the folder.
  r = Headclone("--json batch --merge " + dir.path("in"));
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("no shard reports"), std::string::npos) << r.out;
}

TEST(Cli, BatchSurvivesTheInputsThatOnceCrashedIt) {
  testing::TempDir dir;
  WriteGenericScan(dir, "in/good.obj");
  // A glb whose node is its own child (SIGSEGV in a recursive walk) and a VRML file of 6,000
  // nested Transforms (Coin's parser overflowed the stack): each fails alone, the rest converts.
  nlohmann::json doc = {{"asset", {{"version", "2.0"}}},
                        {"nodes", {{{"children", {0}}}}},
                        {"scenes", {{{"nodes", {0}}}}}};
  testing::WriteText(dir.path("in/cycle.glb"), testing::MakeGlb(doc));
  std::string deep = "#VRML V2.0 utf8\n";
  for (int i = 0; i < 6000; ++i) deep += "Transform { children [\n";
  testing::WriteText(dir.path("in/deep.wrl"), deep);
  const RunResult r = Headclone("--json batch " + dir.path("in") + " --out " + dir.path("out") +
                                " -j 2 --texture-size 256");
  EXPECT_EQ(r.code, 3) << r.out;
  const nlohmann::json j = nlohmann::json::parse(testing::ReadText(dir.path("out/batch.json")));
  EXPECT_EQ(j["converted"], 1);
  EXPECT_EQ(j["failed"], 2);
  for (const auto& it : j["items"]) {
    const std::string in = it["input"];
    if (in.find("good") != std::string::npos) {
      EXPECT_EQ(it["status"], "ok");
    } else {
      EXPECT_EQ(it["status"], "failed");
      EXPECT_NE(it["error"].get<std::string>().find(fs::path(in).filename().string()),
                std::string::npos)
          << it["error"];
    }
  }
}

TEST(Cli, AnInventorTextureIsNeverLookedForInTheWorkingFolder) {
  testing::TempDir dir;
  // Coin tries a Texture2 file name in the working folder first: a FIFO there blocked forever.
  fs::create_directories(dir.path("cwd"));
  fs::create_directories(dir.path("model"));
  ASSERT_EQ(mkfifo(dir.path("cwd/tex.png").c_str(), 0600), 0);
  testing::WriteText(dir.path("model/m.iv"),
                     "#Inventor V2.1 ascii\nSeparator {\n Texture2 { filename \"tex.png\" }\n "
                     "Coordinate3 { point [ 0 0 0, 1 0 0, 0 1 0 ] }\n IndexedFaceSet { "
                     "coordIndex [ 0, 1, 2, -1 ] }\n}\n");
  const RunResult r =
      testing::RunCommand("cd " + dir.path("cwd") + " && timeout 30 " + HEADCLONE_BINARY +
                          " info " + dir.path("model/m.iv") + " 2>&1");
  EXPECT_EQ(r.code, 3) << r.out;  // 124: timeout's code when it blocked
  EXPECT_NE(r.out.find(dir.path("model/tex.png")), std::string::npos) << r.out;
}

TEST(Cli, BatchNeverDeletesOutsideItsOwnFoldersWhateverTheInputsAreCalled) {
  testing::TempDir dir;
  // Stems "..", "." and dot-leading names once named --out's parent, --out itself and hidden
  // folders; "batch.json" would take the report's name.
  WriteGenericScan(dir, "in/...obj");
  WriteGenericScan(dir, "in/..obj");
  WriteGenericScan(dir, "in/.hidden.obj");
  WriteGenericScan(dir, "in/batch.json.obj");
  fs::create_directories(dir.path("out"));
  testing::WriteText(dir.path("out/keep.txt"), "already in --out");
  testing::WriteText(dir.path("beside.txt"), "beside --out");
  const std::string files = dir.path("in/...obj") + " " + dir.path("in/..obj") + " " +
                            dir.path("in/.hidden.obj") + " " + dir.path("in/batch.json.obj");
  RunResult r =
      Headclone("--json batch " + files + " --out " + dir.path("out") + " -j 2 --texture-size 256");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(testing::ReadText(dir.path("beside.txt")), "beside --out");
  EXPECT_EQ(testing::ReadText(dir.path("out/keep.txt")), "already in --out");
  const nlohmann::json j = nlohmann::json::parse(r.out);
  std::vector<std::string> outputs;
  for (const auto& it : j["items"]) {
    const fs::path out = it["output"].get<std::string>();
    EXPECT_EQ(out.parent_path(), fs::path(dir.path("out"))) << out;
    EXPECT_NE(out.filename().string()[0], '.') << out;
    EXPECT_TRUE(fs::exists(out / "report.json")) << out;
    outputs.push_back(out.filename().string());
  }
  std::sort(outputs.begin(), outputs.end());
  EXPECT_EQ(outputs, (std::vector<std::string>{"_", "__", "_hidden", "batch.json-2"}));
  EXPECT_TRUE(fs::is_regular_file(dir.path("out/batch.json")));

  // Run again: the earlier outputs are replaced, a folder of somebody else's under a scan's name
  // is not (that input fails, the folder is kept), and the rest convert.
  fs::create_directories(dir.path("again/_"));
  testing::WriteText(dir.path("again/_/notes.txt"), "not headclone's");
  r = Headclone("--json batch " + dir.path("in/..obj") + " " + dir.path("in/...obj") + " --out " +
                dir.path("again") + " --texture-size 256");
  EXPECT_EQ(r.code, 5) << r.out;
  EXPECT_EQ(testing::ReadText(dir.path("again/_/notes.txt")), "not headclone's");
  EXPECT_FALSE(fs::exists(dir.path("again/_/report.json")));
  EXPECT_TRUE(fs::exists(dir.path("again/__/report.json")));
  const nlohmann::json again = nlohmann::json::parse(r.out);
  EXPECT_EQ(again["failed"], 1);
  EXPECT_EQ(again["converted"], 1);
}

TEST(Cli, ASecondBatchOrScanOnAFolderInUseIsRefusedAtOnce) {
  if (std::system("command -v flock > /dev/null 2>&1") != 0) GTEST_SKIP() << "no flock(1)";
  testing::TempDir dir;
  const std::string scan = WriteGenericScan(dir, "in/a.obj");
  fs::create_directories(dir.path("out"));
  // flock(1) holds the folder's lock, as a running batch does, while headclone starts.
  for (const std::string& cmd : std::vector<std::string>{"batch " + scan, "scan " + scan}) {
    const RunResult r = testing::RunCommand("flock " + dir.path("out/.headclone.lock") + " " +
                                            HEADCLONE_BINARY + " --json " + cmd + " --out " +
                                            dir.path("out") + " --texture-size 256 2>/dev/null");
    EXPECT_EQ(r.code, 5) << cmd << ": " << r.out;
    const auto j = nlohmann::json::parse(r.out, nullptr, false);
    ASSERT_TRUE(j.is_object()) << r.out;
    EXPECT_NE(j["error"].get<std::string>().find("in use"), std::string::npos) << j["error"];
    EXPECT_FALSE(fs::exists(dir.path("out/a")));
    EXPECT_FALSE(fs::exists(dir.path("out/report.json")));
  }
}

}  // namespace
}  // namespace headclone
