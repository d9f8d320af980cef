#pragma once
// jobs: writing a head of the photo path (or of a scan) into a folder: the textured head
// (head.glb, head.wrl, head.iv, head.obj + head.mtl, texture.jpg), features.json, report.json,
// preview.png (docs/cli.md lists them), all or none.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pipeline/photo_pipeline.h"
#include "render/offscreen_renderer.h"

namespace headclone {

struct HeadOutputOptions {
  int jpeg_quality = 92;  ///< texture.jpg (1..100)
  /// head.glb's morph targets (animation/blendshapes.h): "mpa" (one per MPA) or "arkit" (the
  /// MPAs, the ARKit blendshapes and the Oculus visemes).
  std::string blendshapes = "mpa";
  Status Check() const;
};

/// The morph targets `options.blendshapes` names for `mesh`, a head of the generic topology.
/// Errors say why the mesh cannot carry them.
Status HeadMorphTargets(const GenericHead& generic, const Mesh& mesh,
                        const HeadOutputOptions& options, std::vector<MorphTarget>* targets);

/// The files WriteHeadOutputs writes, in order.
extern const std::vector<std::string> kHeadOutputFiles;

/// Writes every output file into `folder` (created when missing): all of them are written into a
/// hidden folder inside it first and moved into place together, report.json last (it marks a
/// complete output); on failure no new file is left and a folder this call created goes again.
/// `report_extra` is merged into report.json, which is also returned in `report`.
Status WriteHeadOutputs(const std::string& folder, const GenericHead& head, const PhotoHead& result,
                        OffscreenRenderer* renderer, const HeadOutputOptions& options,
                        const nlohmann::json& report_extra, nlohmann::json* report);

}  // namespace headclone
