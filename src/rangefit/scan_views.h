#pragma once
// The scan's views and frames (step 2): the scan rendered from the front and from the subject's
// left with one orthographic scale, framed on the detected face, under the studio lighting the
// detectors were calibrated with; the side frame the normalization placed made to agree exactly
// with the front one, so that the scan maps into the frames by one similarity; and the views'
// unlit colours handed to the texture (step 7).

#include "core/mesh.h"
#include "normalize/photo_normalize.h"
#include "points/feature_points_3d.h"
#include "render/camera.h"
#include "render/offscreen_renderer.h"

namespace headclone {

struct ScanViews {
  Camera probe;  ///< the whole scan from the front, where the face was found
  Eigen::Vector4i box = Eigen::Vector4i::Zero();  ///< the face in the probe (left, top, w, h)
  int winding = 0;  ///< +1 faces counter-clockwise seen from outside, -1 clockwise, 0 mixed
  Camera front, side;
  RenderResult front_rr, side_rr;  ///< lit, as the detectors expect; with the unlit albedo
  double face_width = 0;           ///< scan units
  Eigen::Vector3d face_center = Eigen::Vector3d::Zero();
};

/// Model point (in the camera's image plane through its centre) of a pixel of an orthographic
/// camera.
Eigen::Vector3d Unproject(const Camera& camera, const Eigen::Vector2d& px);

/// Renders views->front and views->side (`size` pixels square) of `scan` (normals set), framed
/// on views->box of views->probe as the studio photos frame a head; back faces culled when
/// views->winding is known.
Status RenderScanViews(OffscreenRenderer* renderer, const Mesh& scan, int size, ScanViews* views);

/// views.box (in the probe) in the front view's pixels: the face the probe found, for the
/// normalization (the detector need not run again).
Eigen::Vector4i FaceBoxInFront(const ScanViews& views);

/// The side frame made to agree exactly with the front one (one camera scale, shared rows),
/// keeping the depth it gave the nose tip.
void MatchSideFrame(NormalizedPhotos* photos);

/// The similarity from the scan's coordinates (those of the views' cameras) into the photos'
/// frames, once MatchSideFrame made them agree.
Similarity ScanToFrame(const ScanViews& views, const NormalizedPhotos& photos);

/// The views' unlit colours (the scan's albedo) and their coverage become the photos the texture
/// is made from (views' albedo moved out).
void UseUnlitViews(ScanViews* views, NormalizedPhotos* photos);

}  // namespace headclone
