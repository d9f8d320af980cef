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

/// A camera of a photo taken the way people photograph each other: `yaw_degrees` from the front
/// toward the subject's left (0: the front view, 90: the studio's side view), orthographic like
/// the studio's when `distance_mm` is 0, else a pinhole camera `distance_mm` from the head's
/// surface that frames the head as the orthographic one does (the same scale at the box's
/// centre: a nearer camera has a wider lens, only the perspective changes).
Camera PhotoSetupCamera(const BoundingBox& box, double yaw_degrees, double distance_mm, int size);

/// A pinhole camera's 35 mm-equivalent focal length (what `headclone photos --focal-mm` takes).
double Focal35mm(const Camera& camera);

}  // namespace headclone
