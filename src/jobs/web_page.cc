#include "jobs/web_page.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/data_folder.h"
#include "core/mesh_io.h"

namespace headclone {
namespace fs = std::filesystem;

std::string DefaultWebViewerFolder() {
#ifdef HEADCLONE_WEB_VIEWER_DIR
  const std::string compiled = HEADCLONE_WEB_VIEWER_DIR;
#else
  const std::string compiled = "web";
#endif
  return FindDataPath("HEADCLONE_WEB_VIEWER", "web", compiled);
}

Status WebPageOptions::Check() const {
  if (viewer_folder.empty()) return Status::InvalidArgument("the web viewer folder is not set");
  return Status::Ok();
}

namespace {
constexpr const char* kThree = "node_modules/three/";
constexpr const char* kPageGlb = "head.glb";
}  // namespace

// three.module.js imports three.core.js; GLTFLoader imports BufferGeometryUtils and
// SkeletonUtils; the addons import "three", which index.html's import map resolves.
const std::vector<std::pair<std::string, std::string>> kWebPageFiles = {
    {"page/viewer.css", "viewer.css"},
    {"page/viewer.js", "viewer.js"},
    {"page/morph_panel.js", "morph_panel.js"},
    {"page/clip_panel.js", "clip_panel.js"},
    {"page/page_state.js", "page_state.js"},
    {std::string(kThree) + "LICENSE", "three/LICENSE"},
    {std::string(kThree) + "build/three.module.js", "three/three.module.js"},
    {std::string(kThree) + "build/three.core.js", "three/three.core.js"},
    {std::string(kThree) + "examples/jsm/loaders/GLTFLoader.js",
     "three/addons/loaders/GLTFLoader.js"},
    {std::string(kThree) + "examples/jsm/controls/OrbitControls.js",
     "three/addons/controls/OrbitControls.js"},
    {std::string(kThree) + "examples/jsm/utils/BufferGeometryUtils.js",
     "three/addons/utils/BufferGeometryUtils.js"},
    {std::string(kThree) + "examples/jsm/utils/SkeletonUtils.js",
     "three/addons/utils/SkeletonUtils.js"},
    {"page/index.html", "index.html"},  // last: it marks a complete page
};

Status FindHeadGlb(const std::string& head, std::string* glb) {
  std::error_code ec;
  if (!fs::is_directory(head, ec)) {
    if (!fs::is_regular_file(head, ec))
      return Status::InputError(head + ": no such file or folder");
    if (LowerExtension(head) != ".glb")
      return Status::InputError(head + ": not a .glb file (or a head folder with head.glb)");
    *glb = head;
    return Status::Ok();
  }
  for (const char* name : {"animation.glb", "head.glb"}) {
    const fs::path path = fs::path(head) / name;
    if (fs::is_regular_file(path, ec)) {
      *glb = path.string();
      return Status::Ok();
    }
  }
  return Status::InputError(head +
                            ": a head folder has animation.glb (animate) or head.glb (photos, "
                            "demo, scan); this one has neither");
}

namespace {

// An input error naming the first page file missing from the viewer folder, and what to run.
Status CheckViewerFolder(const std::string& viewer) {
  std::error_code ec;
  for (const auto& [source, dest] : kWebPageFiles) {
    const fs::path path = fs::path(viewer) / source;
    if (fs::is_regular_file(path, ec)) continue;
    if (source.starts_with(kThree))
      return Status::InputError(path.string() +
                                " is missing: three.js is not installed; run `npm ci` in " +
                                viewer + " (tools/build.sh does it)");
    return Status::InputError(path.string() +
                              " is missing: the web viewer's sources are not there (set "
                              "HEADCLONE_WEB_VIEWER to the repository's web/ folder)");
  }
  return Status::Ok();
}

// Copies the page's files and the glb into `staging`.
Status CopyPage(const std::string& glb, const std::string& viewer, const fs::path& staging) {
  std::vector<std::pair<fs::path, fs::path>> copies;
  for (const auto& [source, dest] : kWebPageFiles)
    copies.emplace_back(fs::path(viewer) / source, staging / dest);
  copies.emplace_back(glb, staging / kPageGlb);
  for (const auto& [from, to] : copies) {
    std::error_code ec;
    fs::create_directories(to.parent_path(), ec);
    if (!ec) fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
    if (ec)
      return Status::OutputError(to.string() + ": cannot copy " + from.string() + ": " +
                                 ec.message());
  }
  return Status::Ok();
}

// Moves the entries of `staging` (files and the three/ folder) into `folder`, replacing those of
// the same names, index.html last. A file where a folder goes (or the reverse) is refused before
// the first move.
Status MoveIntoPlace(const fs::path& staging, const fs::path& folder) {
  std::error_code ec;
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(staging, ec))
    if (e.path().filename() != "index.html") entries.push_back(e.path());
  if (ec) return Status::OutputError(staging.string() + ": " + ec.message());
  std::sort(entries.begin(), entries.end());
  entries.push_back(staging / "index.html");
  for (const fs::path& from : entries) {
    const fs::path to = folder / from.filename();
    if (fs::exists(to, ec) && fs::is_directory(to, ec) != fs::is_directory(from, ec))
      return Status::OutputError(
          to.string() + (fs::is_directory(to, ec) ? ": is a folder" : ": is not a folder") +
          "; the page's " + from.filename().string() + " cannot take its place");
  }
  for (const fs::path& from : entries) {
    const fs::path to = folder / from.filename();
    if (fs::is_directory(from, ec)) fs::remove_all(to, ec);
    fs::rename(from, to, ec);
    if (ec) return Status::OutputError(to.string() + ": cannot move into place: " + ec.message());
  }
  return Status::Ok();
}

}  // namespace

Status WriteWebPage(const std::string& glb, const std::string& folder,
                    const WebPageOptions& options, WebPageSummary* summary) {
  if (Status s = options.Check(); !s.ok()) return s;
  std::error_code same;
  if (fs::equivalent(fs::absolute(glb).parent_path(), folder, same))
    return Status::InvalidArgument(folder + ": is the folder of " + glb +
                                   "; the page goes into a folder of its own");
  Mesh mesh;
  if (Status s = ReadMesh(glb, &mesh); !s.ok()) return s;
  if (Status s = CheckViewerFolder(options.viewer_folder); !s.ok()) return s;

  bool created = false;
  if (Status s = MakeOutputFolder(folder, &created); !s.ok()) return s;
  static std::atomic<int> counter{0};
  const fs::path staging = fs::path(folder) / (".headclone-partial-" + std::to_string(::getpid()) +
                                               "-" + std::to_string(counter++));
  std::error_code ec;
  fs::create_directory(staging, ec);
  Status s = ec ? Status::OutputError(folder + ": cannot create a folder in it: " + ec.message())
                : CopyPage(glb, options.viewer_folder, staging);
  if (s.ok()) s = MoveIntoPlace(staging, folder);
  fs::remove_all(staging, ec);
  if (!s.ok()) {
    if (created) fs::remove_all(folder, ec);
    return s;
  }
  if (summary) {
    summary->glb = glb;
    summary->morph_targets.clear();
    for (const MorphTarget& t : mesh.morph_targets) summary->morph_targets.push_back(t.name);
    summary->clips.clear();
    for (const MorphAnimation& a : mesh.animations) summary->clips.push_back(a.name);
    summary->files = {kPageGlb};
    for (const auto& [source, dest] : kWebPageFiles) summary->files.push_back(dest);
  }
  return Status::Ok();
}

}  // namespace headclone
