#include "jobs/head_outputs.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>

#include "animation/blendshapes.h"
#include "core/atomic_file.h"
#include "core/mesh_io.h"
#include "core/pyramid.h"

namespace headclone {
namespace fs = std::filesystem;

namespace {
nlohmann::json Px(const Eigen::Vector2d& p) {
  const Eigen::Vector2d r = RoundFeaturePixel(p);
  return {r.x(), r.y()};
}

Image Fit512(const Image& img) {
  Image out = img;
  while (out.height > 600) out = Reduce(out);
  return out;
}
}  // namespace

Status HeadOutputOptions::Check() const {
  if (jpeg_quality < 1 || jpeg_quality > 100)
    return Status::InvalidArgument("texture quality must be in 1..100");
  if (BlendshapeSet set; !ParseBlendshapeSet(blendshapes, &set))
    return Status::InvalidArgument("blendshapes must be mpa or arkit, not '" + blendshapes + "'");
  return Status::Ok();
}

Status HeadMorphTargets(const GenericHead& generic, const Mesh& mesh,
                        const HeadOutputOptions& options, std::vector<MorphTarget>* targets) {
  if (Status s = options.Check(); !s.ok()) return s;
  BlendshapeSet set = BlendshapeSet::kMpa;
  ParseBlendshapeSet(options.blendshapes, &set);
  MpaRig rig;
  if (Status s = MpaRig::Create(generic, mesh, &rig); !s.ok()) return s;
  *targets = BlendshapeTargets(generic, rig, set);
  return Status::Ok();
}

const std::vector<std::string> kHeadOutputFiles = {"head.glb",      "head.wrl",    "head.iv",
                                                   "head.obj",      "head.mtl",    "texture.jpg",
                                                   "features.json", "report.json", "preview.png"};

namespace {

// features.json: every point, both views, with where it came from; and the 3D points.
Status WriteFeaturesJson(const fs::path& dir, const GenericHead& head, const PhotoHead& r) {
  nlohmann::json pts = nlohmann::json::array();
  for (size_t i = 0; i < head.points.size(); ++i) {
    const DetectedPoint& d = r.features.points[i];
    nlohmann::json j{{"name", head.points[i].name}, {"fdp", head.points[i].fdp}};
    for (View v : {View::kFront, View::kSide}) {
      const ViewPoint& vp = d.view(v);
      if (!vp.seen) continue;
      j[ViewName(v)] = {{"px", Px(vp.px)},
                        {"confidence", vp.confidence},
                        {"anchored", vp.anchored},
                        {"source", PointSourceName(vp.source)}};
    }
    const Eigen::Vector3d p = r.fitted_points.row(i).transpose();
    j["point3d"] = {std::round(p.x() * 1000) / 1000, std::round(p.y() * 1000) / 1000,
                    std::round(p.z() * 1000) / 1000};
    j["point3d_source"] = r.points3d.source[i];
    pts.push_back(j);
  }
  nlohmann::json features{
      {"description",
       "Detected feature points (pixels of the normalized photos; the side photo "
       "is mirrored when it faced right) and 3D points in the generic head's space (mm)."},
      {"side_mirrored", r.photos.side_frame.mirrored},
      {"points", pts}};
  return WriteTextFileAtomically((dir / "features.json").string(), features.dump(1) + "\n");
}

// preview.png: both photos with the points, and renders of the result.
Status WritePreview(const fs::path& dir, const GenericHead& head, const PhotoHead& r,
                    OffscreenRenderer* renderer) {
  Status s;
  std::vector<Image> tiles;
  auto draw = [&](Image img, View v) {
    for (size_t i = 0; i < head.points.size(); ++i) {
      const ViewPoint& vp = r.features.points[i].view(v);
      if (!vp.seen) continue;
      const double conf = vp.confidence;
      const Eigen::Vector3f c = conf > 0.8   ? Eigen::Vector3f(0.1f, 0.8f, 0.2f)
                                : conf > 0.5 ? Eigen::Vector3f(0.95f, 0.75f, 0.1f)
                                             : Eigen::Vector3f(0.9f, 0.2f, 0.2f);
      DrawDisc(&img, vp.px, 3.5, c);
    }
    return Fit512(img);
  };
  tiles.push_back(draw(r.photos.front, View::kFront));
  if (r.photos.has_side) tiles.push_back(draw(r.photos.side, View::kSide));
  // Second row: the textured head from four sides (lit as the photos are: texture only), and the
  // mosaic with its feature lines.
  const int th = tiles[0].height;
  std::vector<Image> renders;
  const BoundingBox box = ComputeBoundingBox(r.mesh.V);
  RenderOptions ro;
  ro.ambient = 1.f, ro.diffuse = 0.f;
  // Thumbnails: with llvmpipe's anisotropic filtering they would take 2.3 times as long.
  ro.max_anisotropy = 1;
  for (View v : {View::kFront, View::kSide, View::kThreeQuarter, View::kBack}) {
    RenderResult rr;
    s = renderer->Render(r.mesh, FrameBox(box, v, th, th, 1.1), ro, &rr);
    if (!s.ok()) return s;
    renders.push_back(rr.color);
  }
  Image mosaic = r.texture.image;
  for (const auto& seam : r.texture.seams)
    for (size_t i = 1; i < seam.size(); i += 4)
      DrawLine(&mosaic, seam[i - 1], seam[std::min(i + 3, seam.size() - 1)],
               std::max(2.0, mosaic.width / 512.0), {0.1f, 0.9f, 0.2f});
  while (mosaic.height > th + th / 2) mosaic = Reduce(mosaic);
  renders.push_back(mosaic);
  return WriteImage(
      (dir / "preview.png").string(),
      VerticalConcat({HorizontalConcat(tiles, {1, 1, 1}), HorizontalConcat(renders, {1, 1, 1})},
                     {1, 1, 1}));
}

// Per group of feature points: how many the photos measured in all three coordinates, how
// many in part (the others from the typical-face relation), how many were predicted whole (no
// photo measured them: the relation, the generic head).
nlohmann::json PartsJson(const GenericHead& head, const PhotoHead& r) {
  nlohmann::json parts = nlohmann::json::object();
  for (size_t i = 0; i < head.points.size(); ++i) {
    const std::string& src = r.points3d.source[i];
    const char* kind = src.find("relation") == std::string::npos ? "measured"
                       : src.rfind("relation x,y", 0) == 0 && src.find("side") == std::string::npos
                           ? "predicted"
                           : "partly_measured";
    auto& g = parts[head.points[i].group];
    if (g.is_null()) g = {{"measured", 0}, {"partly_measured", 0}, {"predicted", 0}};
    g[kind] = g[kind].get<int>() + 1;
  }
  return parts;
}

// report.json's contents: `extra`, the stages, the texture's figures, the photos' measures, the
// head's proportions and which parts were measured, the feature counts.
nlohmann::json ReportJson(const GenericHead& head, const PhotoHead& r,
                          const nlohmann::json& extra) {
  nlohmann::json report = extra;
  report["stages"] = nlohmann::json::object();
  double total = 0;
  for (const auto& [k, v] : r.seconds) {
    report["stages"][k] = {{"status", "ok"}, {"seconds", v}};
    total += v;
  }
  const PhotoTextureResult& t = r.texture;
  report["texture"] = {{"size", t.image.width},
                       {"photo_coverage", t.photo_coverage},
                       {"sampled_texels", t.sampled_texels},
                       {"faces_front_left_right", t.faces_per_piece},
                       {"seam_gradient_ratio", t.seam_gradient_ratio},
                       {"boundary_step_ratio", t.boundary_step_ratio},
                       {"mosaic_mm", {{"s", {t.s_min, t.s_max}}, {"t", {t.t_min, t.t_max}}}}};
  report["seconds_total"] = total;
  report["warnings"] = r.warnings;
  report["side_used"] = r.points3d.side_used;
  report["side_mirrored"] = r.photos.side_frame.mirrored;
  report["front_roll_degrees"] = r.photos.front_m.roll_degrees;
  report["front_roll_corrected"] = r.photos.front_m.roll_corrected;
  report["head_proportions"] = {{"width_mm", r.proportions.width_mm},
                                {"depth_mm", r.proportions.depth_mm},
                                {"height_mm", r.proportions.height_mm},
                                {"predicted", r.proportions.predicted}};
  report["parts"] = PartsJson(head, r);
  report["photos"] = {{"front_scale", r.photos.front_m.photo_scale},
                      {"side_scale", r.photos.side_m.photo_scale},
                      {"front_person_segmented", r.photos.front_m.person_segmented},
                      {"side_person_segmented", r.photos.side_m.person_segmented}};
  // The outlines against the photos' silhouettes (pixels of each normalized photo; the same
  // before and after when the silhouette fit is off).
  nlohmann::json outlines = nlohmann::json::object();
  for (const auto& v : r.silhouettes.views) {
    auto distance = [](const ContourDistance& d) {
      return nlohmann::json{{"mean_px", d.mean_px}, {"p90_px", d.p90_px}, {"pixels", d.pixels}};
    };
    outlines[v.name] = {{"offset_px", {v.offset_px.x(), v.offset_px.y()}},
                        {"before_fit", distance(v.before)},
                        {"after_fit", distance(v.after)},
                        {"rim_vertices", v.rim_vertices}};
  }
  report["silhouette_distance"] = outlines;
  report["yaw_degrees"] = r.yaw_degrees;
  report["yaw_corrected"] = r.yaw_corrected;
  report["frames"] = {
      {"front_mm_per_pixel", r.photos.front_frame.mm_per_pixel},
      {"side_mm_per_pixel", r.photos.has_side ? r.photos.side_frame.mm_per_pixel : 0.0},
      {"side_chin_px", Px(r.photos.side_m.chin)},
      {"side_nose_tip_px", Px(r.photos.side_m.nose_tip)},
      {"front_chin_px", Px(r.photos.front_m.landmarks[8])}};
  if (r.photos.has_side) {
    nlohmann::json marks = nlohmann::json::object();
    for (const auto& [name, px] : r.photos.side_m.marks) marks[name] = Px(px);
    report["side_profile_marks_px"] = marks;
    report["side_height_residual_mm"] = r.photos.side_m.height_residual_mm;
    report["side_pitch_degrees"] = r.photos.side_m.pitch_degrees;
    report["side_pitch_corrected"] = r.photos.side_m.pitch_corrected;
  }
  int landmarks = 0, silhouette = 0, profile = 0, wireframe = 0, front_snake = 0, side_snake = 0;
  for (const auto& d : r.features.points) {
    front_snake += d.front.seen && d.front.source == PointSource::kSnake;
    side_snake += d.side.seen && d.side.source == PointSource::kSnake;
    landmarks += d.front.source == PointSource::kLandmark;
    silhouette += d.front.source == PointSource::kSilhouette;
    wireframe += d.front.source == PointSource::kWireframe;
    profile += d.side.source == PointSource::kProfile;
  }
  report["feature_points"] = {{"total", head.points.size()},    {"front_landmark", landmarks},
                              {"front_silhouette", silhouette}, {"front_wireframe", wireframe},
                              {"side_profile", profile},        {"front_snake", front_snake},
                              {"side_snake", side_snake}};
  report["mesh"] = {{"vertices", r.mesh.num_vertices()}, {"triangles", r.mesh.num_faces()}};
  report["outputs"] = kHeadOutputFiles;
  return report;
}

// Every file into `folder` (which exists), each atomically.
Status WriteAllInto(const std::string& folder, const GenericHead& head, const PhotoHead& r,
                    OffscreenRenderer* renderer, const HeadOutputOptions& options,
                    const nlohmann::json& extra, nlohmann::json* report_out) {
  const fs::path dir(folder);
  // Every model references (or embeds) one texture.jpg and the generic eye and teeth textures.
  MeshWriteOptions wo;
  wo.texture_names_from_materials = true;
  wo.jpeg_quality = options.jpeg_quality;
  TextureEncodings encodings;  // each texture encoded once for the four models
  wo.encodings = &encodings;
  // head.glb also carries one morph target per MPA (the head plays in any glTF viewer), and
  // with --blendshapes arkit the ARKit blendshapes and the visemes.
  Mesh with_targets = r.mesh;
  Status s = HeadMorphTargets(head, r.mesh, options, &with_targets.morph_targets);
  if (!s.ok()) return s;
  s = WriteMesh((dir / "head.glb").string(), with_targets, wo);
  for (const char* name : {"head.wrl", "head.iv", "head.obj"})
    if (s.ok()) s = WriteMesh((dir / name).string(), r.mesh, wo);
  if (!s.ok()) return s;

  s = WriteFeaturesJson(dir, head, r);
  if (s.ok()) s = WritePreview(dir, head, r, renderer);
  if (!s.ok()) return s;
  const nlohmann::json report = ReportJson(head, r, extra);
  s = WriteTextFileAtomically((dir / "report.json").string(), report.dump(2) + "\n");
  if (report_out) *report_out = report;
  return s;
}

}  // namespace

Status WriteHeadOutputs(const std::string& folder, const GenericHead& head, const PhotoHead& r,
                        OffscreenRenderer* renderer, const HeadOutputOptions& options,
                        const nlohmann::json& extra, nlohmann::json* report_out) {
  if (Status checked = options.Check(); !checked.ok()) return checked;
  bool created = false;
  if (Status made = MakeOutputFolder(folder, &created); !made.ok()) return made;
  std::error_code ec;
  // The files are written into a hidden folder inside `folder` and moved into place once all of
  // them are there (report.json last: it marks a complete output), so that a failure on the way
  // (a full disk, a renderer error) leaves no new file behind.
  static std::atomic<int> counter{0};
  const fs::path staging = fs::path(folder) / (".headclone-partial-" + std::to_string(::getpid()) +
                                               "-" + std::to_string(counter++));
  fs::create_directory(staging, ec);
  if (ec) return Status::OutputError(folder + ": cannot create a folder in it: " + ec.message());
  nlohmann::json report;
  Status s = WriteAllInto(staging.string(), head, r, renderer, options, extra, &report);
  if (s.ok()) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(staging, ec))
      if (e.path().filename() != "report.json") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    files.push_back(staging / "report.json");
    // A folder where a file goes would stop the moves half way: refused before the first.
    for (const fs::path& f : files) {
      if (fs::is_directory(fs::path(folder) / f.filename(), ec)) {
        s = Status::OutputError((fs::path(folder) / f.filename()).string() +
                                ": is a folder; the file cannot take its place");
        break;
      }
    }
    for (const fs::path& f : files) {
      if (!s.ok()) break;
      fs::rename(f, fs::path(folder) / f.filename(), ec);
      if (ec) {
        s = Status::OutputError((fs::path(folder) / f.filename()).string() +
                                ": cannot move into place: " + ec.message());
        break;
      }
    }
  }
  std::error_code cleanup;
  fs::remove_all(staging, cleanup);
  if (!s.ok()) {
    if (created) fs::remove_all(folder, cleanup);
    return s;
  }
  if (report_out) *report_out = std::move(report);
  return Status::Ok();
}

}  // namespace headclone
