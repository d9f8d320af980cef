#include "cli/animation_input.h"

#include <cmath>
#include <filesystem>

#include "animation/animation_script.h"
#include "animation/fap_mapper.h"
#include "core/mesh_io.h"

namespace headclone::cli {
namespace fs = std::filesystem;

namespace {
// A head folder (its head.wrl: the generic vertex order), a model file of the generic topology,
// or a glb with one morph target per MPA.
Status LoadAnimatableHead(const GenericHead& generic, const std::string& path, Mesh* mesh,
                          MpaRig* rig) {
  std::error_code ec;
  std::string file = path;
  if (!fs::exists(path, ec)) return Status::InputError(path + ": no such file or folder");
  if (fs::is_directory(path, ec)) {
    file = (fs::path(path) / "head.wrl").string();
    if (!fs::exists(file, ec))
      return Status::InputError(path + ": a head folder holds head.wrl (as photos writes)");
  }
  Status s = ReadMesh(file, mesh);
  if (!s.ok()) return s;
  if (!mesh->morph_targets.empty()) {
    s = MpaRig::FromMorphTargets(generic, *mesh, rig);
    return s.ok() ? s : Status::InputError(file + ": " + s.message());
  }
  if (mesh->num_vertices() != generic.mesh.num_vertices())
    return Status::InputError(file + ": " + std::to_string(mesh->num_vertices()) +
                              " vertices: not a head of the generic topology and no MPA morph "
                              "targets");
  return MpaRig::Create(generic, *mesh, rig);
}

}  // namespace

Status CheckFrameCount(const std::string& source, double frames) {
  if (frames <= kMaxAnimationFrames) return Status::Ok();
  return Status::InvalidArgument(source + ": " + std::to_string(static_cast<long long>(frames)) +
                                 " frames at this frame rate, more than the " +
                                 std::to_string(kMaxAnimationFrames) +
                                 " a clip may have; choose a lower --fps");
}

Status LoadAnimationInput(const std::string& head_path, const std::string& fap,
                          const std::string& script, double fps, AnimationInput* in) {
  GenericHead generic;
  Status s = LoadGenericHead(DefaultGenericModelsFolder(), &generic);
  if (!s.ok()) return s;
  if (!(s = LoadAnimatableHead(generic, head_path, &in->head, &in->rig)).ok()) return s;
  in->weights.resize(0, 0);
  in->fps = fps > 0 ? fps : 25;
  if (!fap.empty()) {
    FapStream stream;
    if (!(s = ReadFapStream(fap, &stream)).ok()) return s;
    FapMapper mapper;
    if (!(s = FapMapper::Create(generic, &mapper)).ok()) return s;
    if (fps <= 0) in->fps = stream.fps;
    const double frames = std::max(1.0, std::floor(stream.num_frames() / stream.fps * in->fps));
    if (!(s = CheckFrameCount(fap, frames)).ok()) return s;
    in->weights = SampleFapStream(mapper, stream);
    if (in->fps != stream.fps) {  // resample the stream's frames to the requested rate
      const int n = static_cast<int>(frames);
      Eigen::MatrixXd r(n, in->weights.cols());
      for (int i = 0; i < n; ++i)
        r.row(i) = in->weights.row(
            std::min<int>(in->weights.rows() - 1, static_cast<int>(i * stream.fps / in->fps)));
      in->weights = r;
    }
    in->source = fap;
  } else if (!script.empty()) {
    AnimationScript sc;
    if (!(s = ReadAnimationScript(generic, script, &sc)).ok()) return s;
    if (!(s = CheckFrameCount(script, std::ceil(sc.length * in->fps) + 1)).ok()) return s;
    in->weights = SampleScript(sc, in->fps, in->rig.num_mpas());
    in->source = script;
  }
  for (int i = 0; i < in->weights.rows(); ++i)
    for (int j = 0; j < in->weights.cols(); ++j)
      in->weights(i, j) = std::clamp(in->weights(i, j), in->rig.min(j), in->rig.max(j));
  return Status::Ok();
}

}  // namespace headclone::cli
