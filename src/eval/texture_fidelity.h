#pragma once
// Texture fidelity of a photo clone (the benchmarks' protocol, issue #5; photo_bench and
// scan_bench): the textured head re-rendered unlit with the cameras of its photos
// (RerenderInPhotoView) against those photos, over the face.

#include <nlohmann/json.hpp>

#include "core/generic_head.h"
#include "pipeline/photo_pipeline.h"

namespace headclone {

/// CompareImages (eval/image_fidelity.h) over the face: skin facing the camera, between the
/// hairline and the chin, across the cheekbones (front) or from the nose tip back to the tragus
/// (side); for a scan's views, where the scan covers them.
/// {"front": {psnr_db, ssim, pixels}, "side": {...}}.
Status TextureFidelity(OffscreenRenderer* renderer, const GenericHead& head, const PhotoHead& r,
                       nlohmann::json* out);

}  // namespace headclone
