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

#include <memory>
#include <string>

#include "pipeline/photo_pipeline.h"
#include "rangefit/scan_index.h"

namespace headclone {

struct ScanFitOptions {
  /// The texture defaults to 1024 x 1024: about the detail of a scan's own texture over the head
  /// (the photo path's 2048 would resample it up at four times the cost).
  ScanFitOptions() { pipeline.texture.size = 1024; }
  PhotoPipelineOptions pipeline;  ///< normalization, detection, DFFD and texture
  int render_size = 1024;         ///< pixels of the front and side views (256..4096)
  /// n of the inverse-squared-distance rule (front depths and fine-fit projections).
  int depth_neighbours = 6;
  /// Search for orientations other than the scan's own axes when no face is found in them.
  bool find_orientation = true;
  /// Fine fit (paper 2.3.2): on or off.
  bool fine_fit = true;
  /// Fine fit: a feature point is kept when its DFFD position lies within this distance (mm of
  /// the generic head) of the scan.
  double fine_tolerance_mm = 6.0;
  /// Fine fit: vertices are moved onto the scan vertices within this radius (mm) of them.
  double fine_radius_mm = 10.0;
  /// Refinement. Closest points farther than `refine_max_distance_mm`, on the scan's
  /// boundary or whose normals differ by more than 60 degrees do not pull.
  bool refine = true;
  int refine_rounds = 4;
  double refine_max_distance_mm = 8.0;
  double refine_smoothness = 0.25;   ///< weight of the Laplacian term (data weight is 1)
  double refine_point_weight = 0.1;  ///< point-to-point share beside point-to-plane
  /// Weight of the soft hold of hair, ears and the back of the head to their DFFD places.
  double refine_hold_weight = 0.1;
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
  /// Rounds whose conjugate gradient stopped at kRefineMaxIterations before its tolerance (the
  /// result is still used; report.json says so).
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
  struct Topology;
  struct Views;
  Status Orient(const Mesh& scan, Eigen::Matrix3d* R, Views* views, ScanFitSummary* s) const;
  Status Frame(const Mesh& scan, const Eigen::Vector4i& face_box, const Camera& probe,
               Views* views) const;
  void FineFit(const SurfaceIndex& scan, const Eigen::MatrixXd& coarse, Eigen::MatrixXd* V,
               ScanFitSummary* s) const;
  void PrecomputeRefinement(Topology* topology) const;
  void Refine(const SurfaceIndex& scan, bool oriented, const Eigen::MatrixXd& coarse,
              Eigen::MatrixXd* V, ScanFitSummary* s) const;
  const GenericHead* head_ = nullptr;
  std::shared_ptr<const Topology> topology_;
  ScanFitOptions options_;
  std::unique_ptr<PhotoPipeline> pipeline_;
};

}  // namespace headclone
