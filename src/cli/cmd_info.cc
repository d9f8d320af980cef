// headclone info FILE: what a mesh file contains.
#include <fmt/format.h>

#include <iostream>

#include "cli/command.h"
#include "core/mesh_io.h"

namespace headclone::cli {

namespace {
struct InfoArgs {
  std::string file;
};

nlohmann::json Describe(const std::string& file, const Mesh& m) {
  const BoundingBox box = ComputeBoundingBox(m.V);
  nlohmann::json parts = nlohmann::json::array();
  for (size_t p = 0; p < m.parts.size(); ++p) {
    nlohmann::json j{{"name", m.parts[p].name},
                     {"triangles", m.PartFaceCount(static_cast<int>(p))}};
    if (m.parts[p].material >= 0) j["material"] = m.materials[m.parts[p].material].name;
    parts.push_back(j);
  }
  nlohmann::json textures = nlohmann::json::array();
  for (const auto& mat : m.materials) {
    if (mat.texture_name.empty() && mat.texture.empty()) continue;
    nlohmann::json t{{"material", mat.name}, {"file", mat.texture_name}};
    if (!mat.texture.empty()) {
      t["width"] = mat.texture.width;
      t["height"] = mat.texture.height;
    }
    textures.push_back(t);
  }
  nlohmann::json targets = nlohmann::json::array();
  for (const auto& t : m.morph_targets) targets.push_back(t.name);
  nlohmann::json anims = nlohmann::json::array();
  for (const auto& a : m.animations) {
    anims.push_back({{"name", a.name},
                     {"keys", a.times.size()},
                     {"duration", a.times.size() ? a.times[a.times.size() - 1] : 0.0}});
  }
  nlohmann::json j{
      {"file", file},         {"vertices", m.num_vertices()}, {"triangles", m.num_faces()},
      {"parts", parts},       {"uvs", m.has_uvs()},           {"vertex_colors", m.C.rows() > 0},
      {"textures", textures}, {"morph_targets", targets},     {"animations", anims}};
  if (m.V.rows() > 0) {
    j["bounding_box"] = {{"min", {box.min.x(), box.min.y(), box.min.z()}},
                         {"max", {box.max.x(), box.max.y(), box.max.z()}},
                         {"size", {box.extent().x(), box.extent().y(), box.extent().z()}}};
  }
  return j;
}

void PrintHuman(const nlohmann::json& j) {
  std::cout << fmt::format("{}\n  vertices   {}\n  triangles  {}\n", j["file"].get<std::string>(),
                           j["vertices"].get<int>(), j["triangles"].get<int>());
  std::cout << fmt::format("  parts      {}\n", j["parts"].size());
  for (const auto& p : j["parts"]) {
    std::cout << fmt::format(
        "    {:<16} {:>7} triangles{}\n", p["name"].get<std::string>(), p["triangles"].get<int>(),
        p.contains("material") ? "  (" + p["material"].get<std::string>() + ")" : "");
  }
  if (j.contains("bounding_box")) {
    const auto& b = j["bounding_box"];
    std::cout << fmt::format(
        "  bounds     min ({:.4g}, {:.4g}, {:.4g})  max ({:.4g}, {:.4g}, {:.4g})\n",
        b["min"][0].get<double>(), b["min"][1].get<double>(), b["min"][2].get<double>(),
        b["max"][0].get<double>(), b["max"][1].get<double>(), b["max"][2].get<double>());
    std::cout << fmt::format("  size       {:.4g} x {:.4g} x {:.4g}\n", b["size"][0].get<double>(),
                             b["size"][1].get<double>(), b["size"][2].get<double>());
  }
  std::cout << fmt::format("  uvs        {}\n", j["uvs"].get<bool>() ? "yes" : "no");
  if (j["vertex_colors"].get<bool>()) std::cout << "  colours    per vertex\n";
  for (const auto& t : j["textures"]) {
    std::cout << fmt::format("  texture    {}", t["file"].get<std::string>());
    if (t.contains("width"))
      std::cout << fmt::format(" ({}x{})", t["width"].get<int>(), t["height"].get<int>());
    std::cout << "\n";
  }
  if (!j["morph_targets"].empty()) {
    std::cout << fmt::format("  morphs     {}:", j["morph_targets"].size());
    for (const auto& n : j["morph_targets"]) std::cout << " " << n.get<std::string>();
    std::cout << "\n";
  }
  for (const auto& a : j["animations"]) {
    std::cout << fmt::format("  animation  {} ({} keys, {:.3g} s)\n", a["name"].get<std::string>(),
                             a["keys"].get<int>(), a["duration"].get<double>());
  }
}
}  // namespace

void RegisterInfo(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand("info", "Show what a mesh file contains (.wrl .iv .obj .glb)");
  cmd->footer(
      "Example:\n  headclone info ../shared/data/scans/lee-perry-smith/lps_front_scan.wrl\n"
      "  headclone --json info head.glb");
  cmd->add_option("file", args->file, "Mesh file")->required();
  cmd->callback([&ctx, args]() {
    ctx.run = [&ctx, args]() {
      Mesh mesh;
      MeshReadOptions ro;
      Status s = ReadMesh(args->file, &mesh, ro);
      if (!s.ok()) return Fail(ctx, s);
      const nlohmann::json j = Describe(args->file, mesh);
      if (ctx.flags.json)
        PrintJson(ctx, j);
      else
        PrintHuman(j);
      return static_cast<int>(kExitOk);
    };
  });
}

}  // namespace headclone::cli
