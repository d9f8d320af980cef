#pragma once
// Photos of a synthetic subject: orthographic front and side (subject's left) renders against a
// light studio backdrop, one directional light plus ambient, as the benchmark renders are made.

#include "render/offscreen_renderer.h"

namespace headclone {

struct SubjectPhotos {
  Image front, side;
  Camera front_camera, side_camera;
};

/// The studio lighting: one directional light (from the upper left of each camera) plus ambient.
RenderOptions StudioLighting();

/// Renders `mesh` at `size` x `size` from the front and the subject's left, lit by `lighting`
/// (its background is the backdrop).
Status RenderSubjectPhotos(OffscreenRenderer* renderer, const Mesh& mesh, int size,
                           SubjectPhotos* photos, const RenderOptions& lighting = StudioLighting());

}  // namespace headclone
