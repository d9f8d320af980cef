// Files made to hurt the readers: external URIs that leave the model's folder, FIFOs, node graphs
// with cycles, shared children and deep chains, accessors shorter than POSITION, nesting that
// overflows Coin's parser, DEF/USE graphs with exponentially many paths. Each is refused with a
// message naming the file and the problem, quickly, and nothing outside the folder is read.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <tuple>
#include <vector>

#include "core/atomic_file.h"
#include "core/mesh_io.h"
#include "support/fixtures.h"

namespace headclone {
namespace {
namespace fs = std::filesystem;

// One triangle: three float positions (36 bytes) in buffer 0, optionally more bytes after them.
std::string TriangleBytes() {
  const float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  return std::string(reinterpret_cast<const char*>(p), sizeof(p));
}

nlohmann::json TriangleDoc(const nlohmann::json& nodes, const nlohmann::json& scene_nodes) {
  return {{"asset", {{"version", "2.0"}}},
          {"buffers", {{{"byteLength", 36}}}},
          {"bufferViews", {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}}}},
          {"accessors",
           {{{"bufferView", 0},
             {"componentType", 5126},
             {"count", 3},
             {"type", "VEC3"},
             {"min", {0, 0, 0}},
             {"max", {1, 1, 0}}}}},
          {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}}},
          {"nodes", nodes},
          {"scenes", {{{"nodes", scene_nodes}}}},
          {"scene", 0}};
}

Status ReadBytes(const testing::TempDir& dir, const std::string& name, const std::string& bytes,
                 Mesh* mesh = nullptr) {
  testing::WriteText(dir.path(name), bytes);
  Mesh m;
  return ReadMesh(dir.path(name), mesh ? mesh : &m);
}

void ExpectRefused(const Status& s, const std::string& file, const std::string& why) {
  EXPECT_EQ(s.code(), StatusCode::kInputError) << s.message();
  EXPECT_NE(s.message().find(file), std::string::npos) << s.message();
  EXPECT_NE(s.message().find(why), std::string::npos) << s.message();
}

TEST(HostileGlb, ThePlainTriangleDocumentReads) {  // the control for the cases below
  testing::TempDir dir;
  Mesh m;
  const Status s = ReadBytes(
      dir, "ok.glb", testing::MakeGlb(TriangleDoc({{{"mesh", 0}}}, {0}), TriangleBytes()), &m);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(m.num_vertices(), 3);
  EXPECT_EQ(m.num_faces(), 1);
}

TEST(HostileGlb, BufferUrisOutsideTheFolderAreRefusedAndNothingThereIsRead) {
  testing::TempDir dir;
  fs::create_directories(dir.path("model"));
  testing::WriteText(dir.path("secret.bin"), TriangleBytes());  // beside the folder, not in it
  for (const std::string& uri : std::vector<std::string>{
           "../secret.bin", "%2e%2e/secret.bin", "sub/../../secret.bin", dir.path("secret.bin"),
           "file://" + dir.path("secret.bin"), "http://127.0.0.1/secret.bin"}) {
    nlohmann::json doc = TriangleDoc({{{"mesh", 0}}}, {0});
    doc["buffers"][0]["uri"] = uri;
    const Status s = ReadBytes(dir, "model/m.glb", testing::MakeGlb(doc));
    ExpectRefused(s, "m.glb", "refused");
    EXPECT_NE(s.message().find("buffer 0"), std::string::npos) << s.message();
  }
  // An image URI likewise.
  nlohmann::json doc = TriangleDoc({{{"mesh", 0}}}, {0});
  doc["images"] = {{{"uri", "../../../../etc/hostname"}}};
  ExpectRefused(ReadBytes(dir, "model/i.glb", testing::MakeGlb(doc, TriangleBytes())), "i.glb",
                "image 0's URI");
}

TEST(HostileGlb, ABufferBesideTheModelIsReadButALinkOutOrAFifoIsNot) {
  testing::TempDir dir;
  fs::create_directories(dir.path("model"));
  testing::WriteText(dir.path("model/tri.bin"), TriangleBytes());
  nlohmann::json doc = TriangleDoc({{{"mesh", 0}}}, {0});
  doc["buffers"][0]["uri"] = "tri.bin";
  Mesh m;
  const Status ok = ReadBytes(dir, "model/ext.glb", testing::MakeGlb(doc), &m);
  ASSERT_TRUE(ok.ok()) << ok.message();
  EXPECT_EQ(m.num_faces(), 1);

  testing::WriteText(dir.path("outside.bin"), TriangleBytes());
  fs::create_symlink(dir.path("outside.bin"), dir.path("model/link.bin"));
  doc["buffers"][0]["uri"] = "link.bin";
  ExpectRefused(ReadBytes(dir, "model/link.glb", testing::MakeGlb(doc)), "link.glb", "outside");

  ASSERT_EQ(mkfifo(dir.path("model/fifo.bin").c_str(), 0600), 0);
  doc["buffers"][0]["uri"] = "fifo.bin";
  const auto t0 = std::chrono::steady_clock::now();
  ExpectRefused(ReadBytes(dir, "model/fifo.glb", testing::MakeGlb(doc)), "fifo.glb",
                "not a regular file");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));  // no open() blocks
}

TEST(HostileGlb, NodeCyclesAndSharedChildrenAreRefusedAndLongChainsRead) {
  testing::TempDir dir;
  const std::string bin = TriangleBytes();
  ExpectRefused(
      ReadBytes(dir, "self.glb",
                testing::MakeGlb(TriangleDoc({{{"mesh", 0}, {"children", {0}}}}, {0}), bin)),
      "self.glb", "reached twice");
  ExpectRefused(
      ReadBytes(
          dir, "loop.glb",
          testing::MakeGlb(
              TriangleDoc({{{"mesh", 0}, {"children", {1}}}, {{"children", {0}}}}, {0}), bin)),
      "loop.glb", "reached twice");
  // 41 nodes, each listing the next twice: 2^40 paths through the graph before this check.
  nlohmann::json fan = nlohmann::json::array();
  for (int i = 0; i < 41; ++i) {
    nlohmann::json n = {{"mesh", 0}};
    if (i + 1 < 41) n["children"] = {i + 1, i + 1};
    fan.push_back(n);
  }
  const auto t0 = std::chrono::steady_clock::now();
  ExpectRefused(ReadBytes(dir, "fan.glb", testing::MakeGlb(TriangleDoc(fan, {0}), bin)), "fan.glb",
                "reached twice");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  // Without a scene, a cycle that no root reaches is refused too.
  nlohmann::json doc = TriangleDoc({{{"mesh", 0}, {"children", {1}}}, {{"children", {0}}}}, {0});
  doc.erase("scenes");
  doc.erase("scene");
  ExpectRefused(ReadBytes(dir, "noscene.glb", testing::MakeGlb(doc, bin)), "noscene.glb", "cycle");

  // A chain of 200,000 nodes (a recursive walk overflowed the stack): read, the mesh at its end.
  nlohmann::json chain = nlohmann::json::array();
  const int n = 200000;
  for (int i = 0; i < n; ++i)
    chain.push_back(i + 1 < n ? nlohmann::json{{"children", {i + 1}}}
                              : nlohmann::json{{"mesh", 0}});
  Mesh m;
  const Status s = ReadBytes(dir, "chain.glb", testing::MakeGlb(TriangleDoc(chain, {0}), bin), &m);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(m.num_faces(), 1);
}

TEST(HostileGlb, AccessorsThatDoNotMatchPositionAreRefused) {
  testing::TempDir dir;
  // COLOR_0 with 1 element for 3 positions, then a scalar COLOR_0 (read 3 floats a vertex).
  std::string bin = TriangleBytes() + std::string(12, '\0');
  for (const auto& [count, type] :
       std::vector<std::pair<int, std::string>>{{1, "VEC3"}, {3, "SCALAR"}}) {
    nlohmann::json doc = TriangleDoc({{{"mesh", 0}}}, {0});
    doc["buffers"][0]["byteLength"] = 48;
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 12}});
    doc["accessors"].push_back(
        {{"bufferView", 1}, {"componentType", 5126}, {"count", count}, {"type", type}});
    doc["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = 1;
    ExpectRefused(ReadBytes(dir, "color.glb", testing::MakeGlb(doc, bin)), "color.glb", "COLOR_0");
  }
  // A count whose byte size wraps around 64 bits.
  nlohmann::json doc = TriangleDoc({{{"mesh", 0}}}, {0});
  doc["accessors"][0]["count"] = 1537228672809129302ull;  // * 12 bytes wraps to 8
  const Status s = ReadBytes(dir, "wrap.glb", testing::MakeGlb(doc, TriangleBytes()));
  EXPECT_EQ(s.code(), StatusCode::kInputError) << s.message();
  EXPECT_NE(s.message().find("wrap.glb"), std::string::npos) << s.message();
}

TEST(HostileGlb, SparseAccessorsAreReadAndTheirBoundsChecked) {
  testing::TempDir dir;
  // Vertex 2 replaced by (0, 2, 0) through a sparse substitution: a 16-bit index, then 3 floats.
  std::string bin = TriangleBytes();
  const uint16_t index[2] = {2, 0};
  const float value[3] = {0, 2, 0};
  bin += std::string(reinterpret_cast<const char*>(index), 4) +
         std::string(reinterpret_cast<const char*>(value), 12);
  auto doc_with = [&](int sparse_index, int values_length) {
    nlohmann::json doc = TriangleDoc({{{"mesh", 0}}}, {0});
    doc["buffers"][0]["byteLength"] = 52;
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 4}});
    doc["bufferViews"].push_back(
        {{"buffer", 0}, {"byteOffset", 40}, {"byteLength", values_length}});
    doc["accessors"][0]["max"] = {1, 2, 0};
    doc["accessors"][0]["sparse"] = {{"count", 1},
                                     {"indices", {{"bufferView", 1}, {"componentType", 5123}}},
                                     {"values", {{"bufferView", 2}}}};
    std::string b = bin;
    std::memcpy(b.data() + 36, &sparse_index, 2);
    return testing::MakeGlb(doc, b);
  };
  Mesh m;
  const Status ok = ReadBytes(dir, "sparse.glb", doc_with(2, 12), &m);
  ASSERT_TRUE(ok.ok()) << ok.message();
  EXPECT_EQ(m.V(2, 1), 2000.0);  // the file's metres in millimetres
  ExpectRefused(ReadBytes(dir, "index.glb", doc_with(7, 12)), "index.glb",
                "sparse index 7 out of range");
  ExpectRefused(ReadBytes(dir, "short.glb", doc_with(2, 8)), "short.glb", "reaches past the end");
  // Without a buffer view an accessor is zeros, with or without sparse values (glTF 2.0 3.6.2):
  // the triangle's corners all at the origin. A view that does not exist is refused.
  nlohmann::json doc = TriangleDoc({{{"mesh", 0}}}, {0});
  doc["accessors"][0].erase("bufferView");
  Mesh zeros;
  const Status read = ReadBytes(dir, "none.glb", testing::MakeGlb(doc, TriangleBytes()), &zeros);
  ASSERT_TRUE(read.ok()) << read.message();
  ASSERT_GE(zeros.V.rows(), 1);  // (the reader welds coincident corners)
  EXPECT_EQ(zeros.V.cwiseAbs().maxCoeff(), 0.0);
  doc["accessors"][0]["bufferView"] = 9;
  ExpectRefused(ReadBytes(dir, "missing.glb", testing::MakeGlb(doc, TriangleBytes())),
                "missing.glb", "has no buffer view");
}

TEST(HostileGlb, RequiredExtensionsThatAreNotReadAreNamed) {
  testing::TempDir dir;
  nlohmann::json doc = TriangleDoc({{{"mesh", 0}}}, {0});
  doc["extensionsUsed"] = {"KHR_draco_mesh_compression", "EXT_meshopt_compression"};
  doc["extensionsRequired"] = doc["extensionsUsed"];
  const Status s = ReadBytes(dir, "draco.glb", testing::MakeGlb(doc, TriangleBytes()));
  ExpectRefused(s, "draco.glb", "KHR_draco_mesh_compression, EXT_meshopt_compression");
}

// ------------------------------------------------------------------------- VRML and Inventor

const char* kTriangle =
    "Shape { geometry IndexedFaceSet { coord Coordinate { point [0 0 0, 1 0 0, 0 1 0] } "
    "coordIndex [0 1 2 -1] } }\n";

TEST(HostileVrml, NestingBeyondTheLimitIsRefusedBeforeCoinParsesIt) {
  testing::TempDir dir;
  std::string deep = "#VRML V2.0 utf8\n";
  const int levels = 6000;  // Coin's parser overflowed the stack here
  for (int i = 0; i < levels; ++i) deep += "Transform { children [\n";
  deep += kTriangle;
  for (int i = 0; i < levels; ++i) deep += "] }\n";
  ExpectRefused(ReadBytes(dir, "deep.wrl", deep), "deep.wrl", "nested more than");
  // 100 levels (more than real files have) still read.
  std::string fine = "#VRML V2.0 utf8\n";
  for (int i = 0; i < 100; ++i) fine += "Transform { children [\n";
  fine += kTriangle;
  for (int i = 0; i < 100; ++i) fine += "] }\n";
  Mesh m;
  const Status s = ReadBytes(dir, "fine.wrl", fine, &m);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(m.num_faces(), 1);
}

TEST(HostileVrml, FileUrlsThatCoinWouldOpenFollowTheTextureRules) {
  testing::TempDir dir;
  fs::create_directories(dir.path("m"));
  ASSERT_EQ(mkfifo(dir.path("m/fifo.png").c_str(), 0600), 0);
  const std::string vrml = "#VRML V2.0 utf8\n";
  const std::string iv = "#Inventor V2.1 ascii\n";
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {"fifo.wrl",
       vrml + "Shape { appearance Appearance { texture ImageTexture { url \"fifo.png\" } } }\n",
       "not a regular file"},
      {"list.wrl",
       vrml + "Shape { appearance Appearance { texture ImageTexture { url [ \"ok.png\", "
              "\"/etc/passwd\" ] } } }\n",
       "absolute paths"},
      {"inline.wrl", vrml + "Inline { url \"../../x.wrl\" }\n", "'..'"},
      {"file.iv", iv + "Separator { File { name \"/etc/passwd\" } }\n", "absolute paths"},
      {"bare.iv", iv + "Separator { Texture2 { filename ../outside.png } }\n", "'..'"},
      {"http.iv", iv + "Separator { Texture2 { filename \"http://127.0.0.1/a.png\" } }\n", "URLs"},
  };
  for (const auto& [name, text, why] : cases) {
    const auto t0 = std::chrono::steady_clock::now();
    const Status s = ReadBytes(dir, "m/" + name, text);
    ExpectRefused(s, name, why);
    EXPECT_NE(s.message().find("line 2"), std::string::npos) << s.message();
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5)) << name;
  }
}

TEST(HostileVrml, NumbersBeyondFloatsAndNegativeIndicesOtherThanMinusOneAreRefused) {
  testing::TempDir dir;
  const std::string h = "#VRML V2.0 utf8\n";
  ExpectRefused(ReadBytes(dir, "big.wrl",
                          h + "Shape { geometry IndexedFaceSet { coord Coordinate { point [0 0 0, "
                              "1e39 0 0, 0 1 0] } coordIndex [0 1 2 -1] } }\n"),
                "big.wrl", "beyond the range of a float");
  ExpectRefused(ReadBytes(dir, "neg.wrl",
                          h + "Shape { geometry IndexedFaceSet { coord Coordinate { point [0 0 0, "
                              "1 0 0, 0 1 0] } coordIndex [0 1 2 -2] } }\n"),
                "neg.wrl", "only -1 may end a face");
}

TEST(HostileVrml, DefUseGraphsWithExponentiallyManyPathsStopQuickly) {
  testing::TempDir dir;
  std::string text =
      "#VRML V2.0 utf8\nDEF N0 Group { children [ " + std::string(kTriangle) + " ] }\n";
  for (int i = 1; i <= 40; ++i)
    text += "DEF N" + std::to_string(i) + " Group { children [ USE N" + std::to_string(i - 1) +
            " USE N" + std::to_string(i - 1) + " ] }\n";
  const auto t0 = std::chrono::steady_clock::now();
  ExpectRefused(ReadBytes(dir, "dag.wrl", text), "dag.wrl", "nodes to traverse");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(60));
}

TEST(HostileVrml, CompressedAndBinaryFilesAreNamedAsSuch) {
  testing::TempDir dir;
  ExpectRefused(ReadBytes(dir, "z.wrl", std::string("\x1f\x8b\x08\x00", 4) + "xxxx"), "z.wrl",
                "gzip");
  ExpectRefused(ReadBytes(dir, "b.iv", "#Inventor V2.1 binary\n\x01\x02"), "b.iv", "binary");
}

TEST(HostileObj, APolygonOfAHundredThousandCornersReadsQuickly) {
  testing::TempDir dir;
  std::string text;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    text += "v " + std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " 0\n";
  }
  text += "f";
  for (int i = 1; i <= n; ++i)
    (text += ' ') += std::to_string(i);  // not " " + ...: GCC 12 -Wrestrict bug 105329
  text += "\n";
  const auto t0 = std::chrono::steady_clock::now();
  Mesh m;
  const Status s = ReadBytes(dir, "big.obj", text, &m);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(m.num_faces(), n - 2);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));  // 30 s before
}

TEST(MeshLimits, EveryReaderStopsAtTheVertexAndTriangleLimits) {
  testing::TempDir dir;
  const Mesh box = testing::MakeBox({0, 0, 0}, {1, 1, 1});  // 8 vertices, 12 triangles
  for (const char* ext : {".wrl", ".iv", ".obj", ".glb"}) {
    const std::string file = dir.path(std::string("box") + ext);
    ASSERT_TRUE(WriteMesh(file, box).ok()) << ext;
    MeshReadOptions options;
    Mesh m;
    ASSERT_TRUE(ReadMesh(file, &m, options).ok()) << ext;
    options.max_vertices = 7;
    ExpectRefused(ReadMesh(file, &m, options), file, "more than 7 vertices");
    options.max_vertices = 8;
    options.max_faces = 11;
    ExpectRefused(ReadMesh(file, &m, options), file, "more than 11 triangles");
  }
  testing::WriteText(dir.path("box.ply"),
                     "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float "
                     "y\nproperty float z\nelement face 1\nproperty list uchar int "
                     "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  MeshReadOptions options;
  options.max_vertices = 2;
  Mesh m;
  ExpectRefused(ReadMesh(dir.path("box.ply"), &m, options), "box.ply", "more than 2 vertices");
}

// -------------------------------------------------------------------------------- writing

TEST(AtomicFile, AFailedRenameReportsTheRealError) {
  testing::TempDir dir;
  fs::create_directories(dir.path("taken/inside"));  // a non-empty folder where the file goes
  const Status s = WriteTextFileAtomically(dir.path("taken"), "x");
  EXPECT_EQ(s.code(), StatusCode::kOutputError);
  EXPECT_EQ(s.message().find("Success"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("directory"), std::string::npos) << s.message();
  for (const auto& e : fs::directory_iterator(dir.dir()))
    EXPECT_EQ(e.path().filename(), "taken") << "left behind: " << e.path();
}

TEST(FolderLock, ASecondLockOnTheSameFolderIsRefusedUntilTheFirstGoes) {
  testing::TempDir dir;
  FolderLock first, second;
  ASSERT_TRUE(FolderLock::Acquire(dir.path(""), "batch", &first).ok());
  // flock locks belong to the open file description: a second open in this process conflicts
  // just as another process's would.
  const Status s = FolderLock::Acquire(dir.path(""), "scan", &second);
  EXPECT_EQ(s.code(), StatusCode::kOutputError);
  EXPECT_NE(s.message().find("in use"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("batch"), std::string::npos) << s.message();
  first = FolderLock();
  EXPECT_TRUE(FolderLock::Acquire(dir.path(""), "scan", &second).ok());
}

}  // namespace
}  // namespace headclone
