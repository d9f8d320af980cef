#pragma once
// Range scans to animatable heads (paper 2.1, 2.2, 2.3.2, 2.4; ALGORITHMS.md section 4):
//
// 1. Orientation. The scan is tried in its own axes first (y up, face toward +z); when no
//    frontal face is found there, in each of the 23 other axis-aligned orientations, keeping the
//    one where the face detector is surest. A head roll measured from the landmarks is then
//    undone in 3D.
// 2. Views. The textured (or vertex-coloured) scan is rendered from the front and from the
//    subject's left with one orthographic scale, framed on the detected face, under the studio
//    lighting the detectors were calibrated with. The photo path's normalization places the
//    front and side frames from the measured height (paper 2.1); the side frame is then made to
//    agree exactly with the front one, so the scan maps into the frames by one similarity.
// 3. Features. The photo path's detection runs on the views. Each front point takes its depth
//    from the scan: the inverse-squared-distance mean of the z of its n nearest scan vertices in
//    the (x, y) plane, among the vertices the front view sees (paper 2.2), unless the scan turns
//    away from the view there (silhouette points). Side points the scan lacks (on its open
//    boundary; on the back of the head when it has none) are dropped; those, and the points
//    neither view gives, come from the typical-face relation.
// 4. Coarse fit: the photo path's global scale and translation and Dirichlet FFD.
// 5. Fine fit (paper 2.3.2): feature points within a tolerance of the scan are kept, triangulated
//    (Delaunay in the front projection), and the skin vertices inside the larger-than-average
//    triangles are moved onto the scan along the axis the triangle's normal picks, by the same
//    inverse-squared-distance rule over the scan vertices near them. The kept feature vertices
//    take their scan positions.
// 6. Refinement (optional, beyond the paper): the skin is drawn onto the scan surface by a
//    regularized least-squares problem, a few rounds of closest points: vertices toward
//    their closest scan points and scan points toward their closest points on the head
//    (point-to-plane plus a point-to-point share, only between surfaces facing alike), and a
//    Laplacian term toward the coarse shape's local detail. Hair, the ears and the back of the
//    head are held softly to their DFFD positions; the skin touching the eyes and teeth is not
//    pulled; eyes and teeth follow the lids and lips rigidly.
// 7. Texture: the views' unlit colours (the scan's own texture or colours, read back from the
//    same passes) go through the photo path's mosaic, whose fill covers what the scan lacks.
//
// One step a file: scan_orientation.cc (1), scan_views.cc (2), scan_depths.cc (3), fine_fit.cc
// (5), surface_refinement.cc (6: its equations precomputed with the fitter, solved per scan),
// scan_topology.cc (the generic head's parts as the fits use them); range_fit.cc has the options
// and ScanFitter, which runs the steps in order. Their headers are the module's own.

#include <memory>
#include <string>

#include "pipeline/photo_pipeline.h"
#include "rangefit/scan_index.h"

namespace headclone {

/// Steps 1-2: the orientation and the rendered views (scan_orientation.cc, scan_views.cc).
struct ScanViewOptions {
  int render_size = 1024;  ///< pixels of the front and side views (256..4096)
  /// Search for orientations other than the scan's own axes when no face is found in them.
  bool find_orientation = true;
  /// A head roll (measured from the front view's landmarks) beyond this (degrees) is undone in
  /// 3D and the views are rendered again; smaller ones are left (the face's own asymmetry).
  double roll_threshold_degrees = 1.5;
  Status Check() const;
};

/// Step 3: the front points' depths from the scan (scan_depths.cc).
struct ScanDepthOptions {
  /// n of the inverse-squared-distance rule (front depths and the fine fit's projections).
  int neighbours = 6;
  /// A front point takes no depth from the scan where the scan's normal there (the neighbours'
  /// inverse-squared-distance mean) has a z below this: the scan turns away from the front view
  /// (the silhouette). 0.5: 60 degrees from the view axis.
  double min_facing_cosine = 0.5;
  Status Check() const;
};

/// Step 5: the paper's fine fit (2.3.2, fine_fit.cc).
struct FineFitOptions {
  bool enabled = true;
  /// A feature point is kept when its DFFD position lies within this distance (mm of the generic
  /// head) of the scan.
  double tolerance_mm = 6.0;
  /// Vertices are moved onto the scan vertices within this radius (mm) of them.
  double radius_mm = 10.0;
  Status Check() const;
};

/// Step 6: the surface refinement (surface_refinement.cc).
struct SurfaceRefinementOptions {
  bool enabled = true;
  int rounds = 4;  ///< rounds of closest points (1..20)
  /// Closest points farther than this (mm) do not pull (nor those on the scan's boundary).
  double max_distance_mm = 8.0;
  /// Closest points pull only where the two surfaces' normals agree: their cosine (its absolute
  /// value when the scan's winding is unknown) above this. 0.5: within 60 degrees.
  double normal_agreement_cosine = 0.5;
  double smoothness = 0.25;   ///< weight of the Laplacian term (the data weight is 1)
  double point_weight = 0.1;  ///< point-to-point share beside point-to-plane
  /// Weight of the soft hold of hair, ears and the back of the head to their DFFD places.
  double hold_weight = 0.1;
  /// Scan vertices pulling toward the head (evenly strided, at most this many).
  int max_samples = 20000;
  /// Relative residual each round's conjugate gradient stops at. The fits it gives have the
  /// accuracy figures of an exact solve (a sparse Cholesky factorization: 0.3-0.5 s a round,
  /// against about 15 ms).
  double solver_tolerance = 1e-6;
  /// Iterations a round's solve may take before it stops short of its tolerance (counted in
  /// ScanFitSummary::refine_capped_rounds; the result is still used).
  int solver_max_iterations = 2000;
  Status Check() const;
};

/// How the generic head's parts take part in the fine fit and the refinement (held, not pulled,
/// following), prepared with the fitter (scan_topology.cc).
struct ScanPartOptions {
  /// Skin within this distance (mm) of an ear point is held to its DFFD place (with the back of
  /// the head, behind the ears): scans are unreliable there.
  double ear_radius_mm = 12.0;
  /// Skin within this distance (mm) of an eye or tooth vertex (lid margins, inner lips) takes
  /// no pull from the scan and follows its neighbours (closed eyes would otherwise pull the
  /// lids through the eyeballs).
  double rigid_contact_mm = 4.0;
  /// Each eye moves rigidly by the mean displacement of the skin within this distance (mm) of
  /// its centre.
  double eye_follow_radius_mm = 20.0;
  /// The teeth move rigidly by the mean displacement of the skin within this distance (mm) of
  /// their centre.
  double teeth_follow_radius_mm = 30.0;
  Status Check() const;
};

struct ScanFitOptions {
  /// The scan-specific defaults of the photo path's options, which a caller may change:
  /// - the texture is 1024 x 1024: about the detail of a scan's own texture over the head (the
  ///   photo path's 2048 would resample it up at four times the cost);
  /// - roll and pitch corrections of the views are off in effect (45 degrees): a rolled scan is
  ///   turned upright in 3D (views.roll_threshold_degrees), not its rendered view in 2D, and its
  ///   side view is rendered by the same camera as the front one, so it is never pitched
  ///   against it;
  /// - no profile detector: the side view is rendered facing left.
  ScanFitOptions() {
    pipeline.texture.size = 1024;
    pipeline.normalize.roll_correction_degrees = 45;
    pipeline.normalize.pitch_correction_degrees = 45;
    pipeline.normalize.profile_detector = false;
  }
  PhotoPipelineOptions pipeline;  ///< normalization, detection, DFFD and texture
  ScanViewOptions views;
  ScanDepthOptions depths;
  FineFitOptions fine;
  SurfaceRefinementOptions refine;
  ScanPartOptions parts;
  Status Check() const;
};

struct ScanFitSummary {
  Eigen::Matrix3d orientation = Eigen::Matrix3d::Identity();  ///< scan axes -> head axes
  bool orientation_searched = false;  ///< the scan's own axes showed no face
  double face_confidence = 0;         ///< the face detector's score on the chosen front view
  double roll_degrees = 0;            ///< head roll undone in 3D
  int front_depths = 0;               ///< front points whose depth came from the scan
  int grazing_points = 0;             ///< front points where the scan turns away (no front depth)
  int side_points_dropped = 0;        ///< side points the scan lacks (open boundary, no back)
  bool covers_back = false;           ///< the scan has the back of the head
  int reliable_points = 0;            ///< fine fit: feature points kept
  int fine_triangles = 0, fine_big_triangles = 0, fine_vertices = 0;
  int refined_vertices = 0;   ///< vertices with a data term in the last round
  int refine_iterations = 0;  ///< conjugate-gradient iterations over all rounds
  /// Rounds whose conjugate gradient stopped at refine.solver_max_iterations before its
  /// tolerance (the result is still used; report.json says so).
  int refine_capped_rounds = 0;
  double refine_rms_mm = 0;  ///< their RMS distance to the scan after the last round
  bool open_scan = false;    ///< the scan has an open boundary (a partial scan)
};

struct ScanHead {
  PhotoHead head;  ///< mesh (generic space), photos (the views), features, points, texture
  ScanFitSummary summary;
  /// The scan (after `summary.orientation`) into the photos' frame; head.to_generic then takes
  /// that frame to the head's space.
  Similarity scan_to_frame;
  Eigen::MatrixXd coarse;  ///< #V by 3 vertices after the DFFD (before the fine fit)
  Eigen::MatrixXd fine;    ///< #V by 3 vertices after the fine fit (before refinement)
  /// The oriented scan's vertices in the head's space (what the fit was measured against).
  Eigen::MatrixXd scan_in_head;
  /// The similarity from the scan's own coordinates to the head's space, as the fit composed it
  /// (a 4 x 4 of a rotation, `summary.orientation`, a uniform scale and a translation): the axis
  /// turn and the roll undone, scan_to_frame, then head.to_generic. It takes the scan's
  /// vertices to scan_in_head (to rounding).
  Eigen::Matrix4d scan_to_head = Eigen::Matrix4d::Identity();
};

/// Models (landmarks, DFFD weights, calibration) are prepared once; Run for many scans, from the
/// thread that created the fitter (its renderer's).
class ScanFitter {
 public:
  static Status Create(const GenericHead& head, const ScanFitOptions& options,
                       std::unique_ptr<ScanFitter>* fitter);
  /// Another fitter for another thread (call it from that thread): its own renderer (on EGL
  /// display `render_display`: see OffscreenRenderer::Displays) and detector, the rest shared
  /// or copied.
  Status Clone(std::unique_ptr<ScanFitter>* fitter, int render_display = 0) const;
  /// `scan` in any units; textured, vertex-coloured or plain.
  Status Run(const Mesh& scan, ScanHead* result) const;
  OffscreenRenderer* renderer() const { return pipeline_->renderer(); }
  const PhotoPipeline& pipeline() const { return *pipeline_; }
  const ScanFitOptions& options() const { return options_; }

 private:
  struct Prepared;  // the generic head's parts and the refinement's equations
  const GenericHead* head_ = nullptr;
  std::shared_ptr<const Prepared> prepared_;
  ScanFitOptions options_;
  std::unique_ptr<PhotoPipeline> pipeline_;
};

}  // namespace headclone
