// The bad-input catalogue: every case is a file or an argument a careless or hostile user gives
// the binary. Each asserts the documented exit code, that stderr names the file (or option) and
// the problem, and that nothing is left behind: no output, no temporary file, nothing new in the
// case's folder.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>

#include "core/generic_head.h"
#include "core/image.h"
#include "core/mesh_io.h"
#include "support/fixtures.h"

namespace headclone {
namespace {
namespace fs = std::filesystem;

struct Case {
  std::string name;
  std::function<void(const testing::TempDir&)> make;  // writes the inputs
  std::string args;                                   // "{}" stands for the case's folder
  int exit_code;
  std::vector<std::string> stderr_has;  // e.g. the file name and the problem
};

std::string Fill(std::string args, const std::string& dir) {
  for (size_t at; (at = args.find("{}")) != std::string::npos;) args.replace(at, 2, dir);
  return args;
}

std::set<std::string> Listing(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) out.insert(e.path().string());
  return out;
}

const std::string kVrml = "#VRML V2.0 utf8\n";
std::string Triangle(const std::string& points = "0 0 0, 1 0 0, 0 1 0",
                     const std::string& index = "0 1 2 -1", const std::string& appearance = "") {
  return kVrml + "Shape { " + appearance + " geometry IndexedFaceSet { coord Coordinate { point [" +
         points + "] } coordIndex [" + index + "] } }\n";
}
std::string Texture(const std::string& url) {
  return "appearance Appearance { texture ImageTexture { url \"" + url + "\" } }";
}

// A 36-byte triangle as a .glb's binary chunk.
std::string TriangleBin() {
  const float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  return std::string(reinterpret_cast<const char*>(p), sizeof(p));
}
nlohmann::json TriangleDoc() {
  return {
      {"asset", {{"version", "2.0"}}},
      {"buffers", {{{"byteLength", 36}}}},
      {"bufferViews", {{{"buffer", 0}, {"byteLength", 36}}}},
      {"accessors", {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}}}},
      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"scenes", {{{"nodes", {0}}}}},
      {"scene", 0}};
}
template <typename Edit>
std::function<void(const testing::TempDir&)> GlbCase(const std::string& name, Edit edit) {
  return [name, edit](const testing::TempDir& d) {
    nlohmann::json doc = TriangleDoc();
    edit(doc);
    testing::WriteText(d.path(name), testing::MakeGlb(doc, TriangleBin()));
  };
}
std::function<void(const testing::TempDir&)> Text(const std::string& name,
                                                  const std::string& text) {
  return [name, text](const testing::TempDir& d) {
    fs::create_directories(fs::path(d.path(name)).parent_path());
    testing::WriteText(d.path(name), text);
  };
}
std::function<void(const testing::TempDir&)> Photos() {  // two readable photos without a face
  return [](const testing::TempDir& d) {
    ASSERT_TRUE(WriteImage(d.path("front.png"), testing::MakeChecker(320, 400, 8)).ok());
    ASSERT_TRUE(WriteImage(d.path("side.png"), testing::MakeChecker(320, 400, 8)).ok());
  };
}
std::function<void(const testing::TempDir&)> Both(std::function<void(const testing::TempDir&)> a,
                                                  std::function<void(const testing::TempDir&)> b) {
  return [a, b](const testing::TempDir& d) {
    a(d);
    b(d);
  };
}
std::function<void(const testing::TempDir&)> Nothing() {
  return [](const testing::TempDir&) {};
}
std::function<void(const testing::TempDir&)> GoodObj() {
  return [](const testing::TempDir& d) {
    ASSERT_TRUE(WriteMesh(d.path("good.obj"), testing::MakeBox({0, 0, 0}, {1, 1, 1})).ok());
  };
}
std::string FapHeader(const std::string& fps, const std::string& frames) {
  return "2.1 test " + fps + " " + frames + "\n";
}
std::string FapFrames(int n) {
  std::string out;
  for (int f = 0; f < n; ++f) {
    for (int b = 0; b < 68; ++b) out += "0 ";
    (out += '\n') += std::to_string(f) + "\n";  // not "\n" + ...: GCC 12 -Wrestrict bug 105329
  }
  return out;
}
// A features.json with every point of the generic head at (100, 100) except one, at `odd_px`
// and with `odd_fields` added to its front view.
std::function<void(const testing::TempDir&)> Features(const std::string& odd_px,
                                                      const std::string& odd_fields = "") {
  return [odd_px, odd_fields](const testing::TempDir& d) {
    GenericHead head;
    ASSERT_TRUE(LoadGenericHead(DefaultGenericModelsFolder(), &head).ok());
    std::string text = "{\"points\": [";
    for (size_t i = 0; i < head.points.size(); ++i) {
      // Appended piece by piece: "literal" + std::string&& trips GCC 12's -Wrestrict false
      // positive (GCC bug 105329).
      text += i ? "," : "";
      text += "{\"name\": \"" + head.points[i].name + "\", \"front\": {\"px\": ";
      text += i == 0 ? odd_px + odd_fields : "[100, 100]";
      text += "}}";
    }
    testing::WriteText(d.path("features.json"), text + "]}");
  };
}

std::vector<Case> Catalogue() {
  const std::string tri = Triangle();
  std::vector<Case> c = {
      // ---------------------------------------------------------------- meshes: info
      {"missing file", Nothing(), "info {}/none.wrl", 3, {"none.wrl", "no such file"}},
      {"empty vrml", Text("e.wrl", ""), "info {}/e.wrl", 3, {"e.wrl", "empty"}},
      {"not vrml", Text("t.wrl", "hello\n"), "info {}/t.wrl", 3, {"t.wrl", "not a VRML97"}},
      {"cut vrml",
       Text("c.wrl", tri.substr(0, tri.size() / 2)),
       "info {}/c.wrl",
       3,
       {"c.wrl", "malformed"}},
      {"a folder",
       [](const testing::TempDir& d) { fs::create_directories(d.path("f.wrl")); },
       "info {}/f.wrl",
       3,
       {"f.wrl"}},
      {"unknown format", Text("m.stl", "solid\n"), "info {}/m.stl", 3, {"m.stl", "unsupported"}},
      {"NaN point",
       Text("n.wrl", Triangle("0 0 0, 1 nan 0, 0 1 0")),
       "info {}/n.wrl",
       3,
       {"n.wrl", "field \"point\""}},
      {"index out of range",
       Text("r.wrl", Triangle("0 0 0, 1 0 0, 0 1 0", "0 1 7 -1")),
       "info {}/r.wrl",
       3,
       {"r.wrl", "out of range"}},
      {"negative index",
       Text("g.wrl", Triangle("0 0 0, 1 0 0, 0 1 0", "0 -3 1 2 -1")),
       "info {}/g.wrl",
       3,
       {"g.wrl", "only -1"}},
      {"number beyond float",
       Text("b.wrl", Triangle("0 0 0, 1e39 0 0, 0 1 0")),
       "info {}/b.wrl",
       3,
       {"b.wrl", "beyond the range of a float"}},
      {"nesting too deep",
       [](const testing::TempDir& d) {
         std::string t = kVrml;
         for (int i = 0; i < 6000; ++i) t += "Transform { children [\n";
         testing::WriteText(d.path("deep.wrl"), t);
       },
       "info {}/deep.wrl",
       3,
       {"deep.wrl", "nested more than"}},
      {"absolute texture",
       Text("a.wrl", Triangle("0 0 0, 1 0 0, 0 1 0", "0 1 2 -1", Texture("/etc/passwd"))),
       "info {}/a.wrl",
       3,
       {"a.wrl", "/etc/passwd", "absolute"}},
      {"texture outside",
       Text("o.wrl", Triangle("0 0 0, 1 0 0, 0 1 0", "0 1 2 -1", Texture("../../x.png"))),
       "info {}/o.wrl",
       3,
       {"o.wrl", "'..'"}},
      {"texture url",
       Text("u.wrl",
            Triangle("0 0 0, 1 0 0, 0 1 0", "0 1 2 -1", Texture("http://127.0.0.1/x.png"))),
       "info {}/u.wrl",
       3,
       {"u.wrl", "URLs are not followed"}},
      {"texture fifo",
       Both(Text("p.wrl", Triangle("0 0 0, 1 0 0, 0 1 0", "0 1 2 -1", Texture("pipe.png"))),
            [](const testing::TempDir& d) { mkfifo(d.path("pipe.png").c_str(), 0600); }),
       "info {}/p.wrl",
       3,
       {"p.wrl", "pipe.png", "not a regular file"}},
      {"texture missing",
       Text("mt.wrl", Triangle("0 0 0, 1 0 0, 0 1 0", "0 1 2 -1", Texture("gone.png"))),
       "info {}/mt.wrl",
       3,
       {"mt.wrl", "gone.png"}},
      {"gzip vrml",
       Text("z.wrl", std::string("\x1f\x8b\x08\x00zzzz", 8)),
       "info {}/z.wrl",
       3,
       {"z.wrl", "gzip"}},
      {"inventor file node",
       Text("f.iv", "#Inventor V2.1 ascii\nFile { name \"/etc/passwd\" }\n"),
       "info {}/f.iv",
       3,
       {"f.iv", "absolute"}},
      // ---------------------------------------------------------------- glb
      {"glb garbage", Text("j.glb", "glTF but not really"), "info {}/j.glb", 3, {"j.glb"}},
      {"glb buffer outside",
       GlbCase("o.glb",
               [](nlohmann::json& j) { j["buffers"][0]["uri"] = "../../../../etc/passwd"; }),
       "info {}/o.glb",
       3,
       {"o.glb", "buffer 0's URI", "'..'"}},
      {"glb absolute buffer",
       GlbCase("a.glb", [](nlohmann::json& j) { j["buffers"][0]["uri"] = "/etc/hostname"; }),
       "info {}/a.glb",
       3,
       {"a.glb", "absolute"}},
      {"glb image url",
       GlbCase("i.glb",
               [](nlohmann::json& j) {
                 j["images"] = {{{"uri", "http://127.0.0.1/a.png"}}};
               }),
       "info {}/i.glb",
       3,
       {"i.glb", "image 0's URI", "URLs"}},
      {"glb node cycle",
       GlbCase("c.glb",
               [](nlohmann::json& j) {
                 j["nodes"] = {{{"mesh", 0}, {"children", {1}}}, {{"children", {0}}}};
               }),
       "info {}/c.glb",
       3,
       {"c.glb", "reached twice"}},
      {"glb node fan-out",
       GlbCase("x.glb",
               [](nlohmann::json& j) {
                 j["nodes"] = nlohmann::json::array();
                 for (int i = 0; i < 41; ++i)
                   j["nodes"].push_back(i < 40 ? nlohmann::json{{"children", {i + 1, i + 1}}}
                                               : nlohmann::json{{"mesh", 0}});
               }),
       "info {}/x.glb",
       3,
       {"x.glb", "reached twice"}},
      {"glb short colours",
       GlbCase("k.glb",
               [](nlohmann::json& j) {
                 j["accessors"].push_back(
                     {{"bufferView", 0}, {"componentType", 5126}, {"count", 1}, {"type", "VEC3"}});
                 j["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = 1;
               }),
       "info {}/k.glb",
       3,
       {"k.glb", "COLOR_0"}},
      {"glb past its buffer",
       GlbCase("p.glb", [](nlohmann::json& j) { j["accessors"][0]["count"] = 1000; }),
       "info {}/p.glb",
       3,
       {"p.glb", "past the end"}},
      {"glb draco",
       GlbCase("d.glb",
               [](nlohmann::json& j) {
                 j["extensionsUsed"] = j["extensionsRequired"] = {"KHR_draco_mesh_compression"};
               }),
       "info {}/d.glb",
       3,
       {"d.glb", "KHR_draco_mesh_compression"}},
      // ---------------------------------------------------------------- OBJ and PLY
      {"obj bad line",
       Text("b.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"),
       "info {}/b.obj",
       3,
       {"b.obj", ":4"}},
      {"obj index out of range",
       Text("r.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"),
       "info {}/r.obj",
       3,
       {"r.obj"}},
      {"ply bad header",
       Text("h.ply", "ply\nformat ascii 1.0\nelement vertex x\nend_header\n"),
       "info {}/h.ply",
       3,
       {"h.ply"}},
      {"ply truncated",
       Text("t.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float "
            "y\nproperty float z\nelement face 1\nproperty list uchar int "
            "vertex_indices\nend_header\n0 0 0\n1 0 0\n"),
       "info {}/t.ply",
       3,
       {"t.ply"}},
      // ---------------------------------------------------------------- convert and render
      {"convert outside glb",
       GlbCase("o.glb",
               [](nlohmann::json& j) { j["buffers"][0]["uri"] = "../../../../etc/passwd"; }),
       "convert {}/o.glb {}/copy.glb",
       3,
       {"o.glb", "refused"}},
      {"convert to unknown format",
       GoodObj(),
       "convert {}/good.obj {}/x.stl",
       2,
       {"x.stl", "unsupported"}},
      {"convert into a missing folder",
       GoodObj(),
       "convert {}/good.obj {}/no/x.glb",
       5,
       {"x.glb", "does not exist"}},
      {"convert onto a folder",
       Both(GoodObj(),
            [](const testing::TempDir& d) { fs::create_directories(d.path("x.glb/y")); }),
       "convert {}/good.obj {}/x.glb",
       5,
       {"x.glb", "directory"}},
      {"render a missing mesh", Nothing(), "render {}/none.glb -o {}/r.png", 3, {"none.glb"}},
      // ---------------------------------------------------------------- photos
      {"photo missing", Nothing(), "photos --front {}/none.jpg --out {}/o", 3, {"none.jpg"}},
      {"photo not an image",
       Text("p.jpg", "not a jpeg at all"),
       "photos --front {}/p.jpg --out {}/o",
       3,
       {"p.jpg"}},
      {"photo cut in half",
       [](const testing::TempDir& d) {
         ASSERT_TRUE(WriteImage(d.path("whole.jpg"), testing::MakeChecker(400, 400, 8)).ok());
         const std::string bytes = testing::ReadText(d.path("whole.jpg"));
         testing::WriteText(d.path("half.jpg"), bytes.substr(0, bytes.size() / 2));
         fs::remove(d.path("whole.jpg"));
       },
       "photos --front {}/half.jpg --out {}/o",
       3,
       {"half.jpg", "truncated"}},
      {"photo without a face",
       Photos(),
       "photos --front {}/front.png --side {}/side.png --out {}/o",
       3,
       {"front.png"}},
      {"photos texture quality",
       Photos(),
       "photos --front {}/front.png --out {}/o --texture-quality 0",
       2,
       {"texture-quality"}},
      {"features beyond any photo",
       Both(Photos(), Features("[1e300, 5]")),
       "photos --front {}/front.png --side {}/side.png --features {}/features.json --out {}/o",
       3,
       {"features.json", "beyond any photo"}},
      {"features unknown source",
       Both(Photos(), Features("[100, 100]", ", \"source\": \"guess\"")),
       "photos --front {}/front.png --side {}/side.png --features {}/features.json --out {}/o",
       3,
       {"features.json", "unknown front source 'guess'"}},
      {"features not json",
       Both(Photos(), Text("features.json", "{\"points\": [")),
       "photos --front {}/front.png --side {}/side.png --features {}/features.json --out {}/o",
       3,
       {"features.json", "malformed JSON"}},
      {"edits in no view",
       Both(Photos(), Text("edits.json",
                           "{\"reliefs\": [{\"view\": \"back\", \"region\": [], "
                           "\"strokes\": []}]}")),
       "photos --front {}/front.png --side {}/side.png --edits {}/edits.json --out {}/o",
       3,
       {"edits.json", "relief 1", "front or side"}},
      // ---------------------------------------------------------------- scan and batch
      {"scan empty", Text("e.wrl", ""), "scan {}/e.wrl --out {}/o", 3, {"e.wrl", "empty"}},
      {"scan not a head", GoodObj(), "scan {}/good.obj --out {}/o", 4, {"good.obj"}},
      {"batch of nothing",
       [](const testing::TempDir& d) { fs::create_directories(d.path("in")); },
       "batch {}/in --out {}/o",
       3,
       {"no scans found"}},
      {"batch bad shard", GoodObj(), "batch {}/good.obj --out {}/o --shard 3/2", 2, {"--shard"}},
      {"batch out is a file",
       Both(GoodObj(), Text("o", "a file")),
       "batch {}/good.obj --out {}/o",
       5,
       {"cannot create the output folder"}},
      // ---------------------------------------------------------------- animate
      {"animate a missing head",
       Text("s.txt", "0 1 joy 1\n"),
       "animate {}/none --script {}/s.txt -o {}/a",
       3,
       {"none", "no such file or folder"}},
      {"fap rate not a number",
       Text("r.fap", FapHeader("0x19", "1") + FapFrames(1)),
       "animate " + DefaultGenericModelsFolder() + "/generic_head.wrl --fap {}/r.fap -o {}/a",
       3,
       {"r.fap", "frame rate"}},
      {"fap promises a million frames",
       Text("m.fap", FapHeader("25", "1000000") + FapFrames(1)),
       "animate " + DefaultGenericModelsFolder() + "/generic_head.wrl --fap {}/m.fap -o {}/a",
       3,
       {"m.fap", "promises"}},
      {"fap too slow for the rate",
       Text("slow.fap", FapHeader("0.001", "2") + FapFrames(2)),
       "animate " + DefaultGenericModelsFolder() +
           "/generic_head.wrl --fap {}/slow.fap -o {}/a --fps 240",
       2,
       {"slow.fap", "frames"}},
      {"animate fps nan",
       Text("s.txt", "0 1 joy 1\n"),
       "animate " + DefaultGenericModelsFolder() +
           "/generic_head.wrl --script {}/s.txt -o {}/a "
           "--fps nan",
       2,
       {"--fps"}},
      {"animate video format",
       Text("s.txt", "0 1 joy 1\n"),
       "animate " + DefaultGenericModelsFolder() +
           "/generic_head.wrl --script {}/s.txt -o {}/a "
           "--video {}/v.mkv",
       2,
       {"v.mkv", ".mp4, .webm or .avi"}},
      {"animate video folder missing",
       Text("s.txt", "0 1 joy 1\n"),
       "animate " + DefaultGenericModelsFolder() +
           "/generic_head.wrl --script {}/s.txt -o {}/a "
           "--video {}/no/v.mp4",
       5,
       {"v.mp4", "does not exist"}},
      {"script unknown target",
       Text("s.txt", "0 1 frobnicate 1\n"),
       "animate " + DefaultGenericModelsFolder() + "/generic_head.wrl --script {}/s.txt -o {}/a",
       3,
       {"s.txt", "frobnicate"}},
  };
  return c;
}

TEST(BadInputCatalogue, EveryCaseExitsAsDocumentedNamesTheProblemAndLeavesNothing) {
  const std::vector<Case> cases = Catalogue();
  EXPECT_GE(cases.size(), 40u);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    testing::TempDir dir;
    c.make(dir);
    const std::set<std::string> before = Listing(dir.dir());
    // stderr into the pipe, stdout (--json's summary is checked elsewhere) dropped.
    const testing::CommandResult r =
        testing::RunCommand(std::string("timeout 120 ") + HEADCLONE_BINARY + " " +
                            Fill(c.args, dir.path("")) + " 2>&1 >/dev/null");
    EXPECT_EQ(r.code, c.exit_code) << r.out;
    for (const std::string& s : c.stderr_has)
      EXPECT_NE(r.out.find(s), std::string::npos) << s << " in: " << r.out;
    EXPECT_EQ(r.out.find("internal error"), std::string::npos) << r.out;
    const std::set<std::string> after = Listing(dir.dir());
    for (const std::string& f : after) EXPECT_TRUE(before.count(f)) << "left behind: " << f;
  }
}

}  // namespace
}  // namespace headclone
