#include "rangefit/range_fit.h"

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>

#include "core/stopwatch.h"
#include "deform/lid_clearance.h"
#include "rangefit/fine_fit.h"
#include "rangefit/scan_depths.h"
#include "rangefit/scan_orientation.h"
#include "rangefit/scan_topology.h"
#include "rangefit/scan_views.h"
#include "rangefit/surface_refinement.h"

namespace headclone {

Status ScanViewOptions::Check() const {
  if (render_size < 256 || render_size > 4096)
    return Status::InvalidArgument("render size must be in 256..4096");
  if (!(roll_threshold_degrees >= 0 && roll_threshold_degrees <= 45))
    return Status::InvalidArgument("roll threshold must be in 0..45 degrees");
  return Status::Ok();
}

Status ScanDepthOptions::Check() const {
  if (neighbours < 1 || neighbours > 64)
    return Status::InvalidArgument("depth neighbours must be in 1..64");
  if (!(min_facing_cosine >= 0 && min_facing_cosine <= 1))
    return Status::InvalidArgument("depths: the facing cosine must be in 0..1");
  return Status::Ok();
}

Status FineFitOptions::Check() const {
  if (!(tolerance_mm > 0) || !(radius_mm > 0))
    return Status::InvalidArgument("fine fit: the tolerance and the radius must be positive");
  return Status::Ok();
}

Status SurfaceRefinementOptions::Check() const {
  if (rounds < 1 || rounds > 20)
    return Status::InvalidArgument("refinement rounds must be in 1..20");
  if (!(max_distance_mm > 0))
    return Status::InvalidArgument("refinement: the distance must be positive");
  if (!(normal_agreement_cosine >= 0 && normal_agreement_cosine < 1))
    return Status::InvalidArgument("refinement: the normal agreement cosine must be in [0, 1)");
  if (!(smoothness > 0) || !(point_weight >= 0) || !(hold_weight > 0))
    return Status::InvalidArgument(
        "refinement weights: smoothness and hold must be positive, the point weight >= 0");
  if (max_samples < 1) return Status::InvalidArgument("refinement: samples must be at least 1");
  if (!(solver_tolerance > 0 && solver_tolerance < 1) || solver_max_iterations < 1)
    return Status::InvalidArgument(
        "refinement solver: the tolerance must be in (0, 1), the iterations at least 1");
  return Status::Ok();
}

Status ScanPartOptions::Check() const {
  if (!(ear_radius_mm > 0) || !(rigid_contact_mm > 0) || !(eye_follow_radius_mm > 0) ||
      !(teeth_follow_radius_mm > 0))
    return Status::InvalidArgument("part radii (ears, rigid contact, followers) must be positive");
  return Status::Ok();
}

Status ScanFitOptions::Check() const {
  Status s = pipeline.Check();
  if (s.ok()) s = views.Check();
  if (s.ok()) s = depths.Check();
  if (s.ok()) s = fine.Check();
  if (s.ok()) s = refine.Check();
  if (s.ok()) s = parts.Check();
  return s;
}

struct ScanFitter::Prepared {
  ScanTopology topology;
  SurfaceRefinementSystem refinement;
  LidClearance lids;  // the refinement moves the lids onto the scan's, the eyeballs follow
};

Status ScanFitter::Create(const GenericHead& head, const ScanFitOptions& options,
                          std::unique_ptr<ScanFitter>* out) {
  Status s = options.Check();
  if (!s.ok()) return s;
  std::unique_ptr<ScanFitter> f(new ScanFitter);
  f->head_ = &head;
  f->options_ = options;
  if (!(s = PhotoPipeline::Create(head, options.pipeline, &f->pipeline_)).ok()) return s;
  auto prepared = std::make_shared<Prepared>();
  prepared->topology = PrepareScanTopology(head, options.parts);
  prepared->refinement = PrepareSurfaceRefinement(head.mesh, prepared->topology, options.refine);
  prepared->lids = LidClearance::Create(head.mesh, kLidClearanceMm);
  f->prepared_ = prepared;
  *out = std::move(f);
  return Status::Ok();
}

Status ScanFitter::Clone(std::unique_ptr<ScanFitter>* out, int render_display) const {
  std::unique_ptr<ScanFitter> f(new ScanFitter);
  f->head_ = head_;
  f->options_ = options_;
  f->prepared_ = prepared_;
  Status s = pipeline_->Clone(&f->pipeline_, render_display);
  if (!s.ok()) return s;
  *out = std::move(f);
  return Status::Ok();
}

namespace {

// p -> R (p - about) + about.
Eigen::Matrix4d RotationAbout(const Eigen::Matrix3d& R, const Eigen::Vector3d& about) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = about - R * about;
  return T;
}

Eigen::Matrix4d AsMatrix(const Similarity& s) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() *= s.scale;
  T.topRightCorner<3, 1>() = s.translation;
  return T;
}

// Steps 1-2: the scan oriented (its axes, its winding, the head's roll) with its normals set,
// its views rendered and normalized (into h->photos; the side frame not yet matched).
struct ViewedScan {
  Mesh scan;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // the input's axes -> the oriented scan's
  Eigen::Matrix4d to_oriented = Eigen::Matrix4d::Identity();  // the input -> the oriented scan
  ScanViews views;
};

Status ViewScan(const PhotoPipeline& pipeline, const ScanViewOptions& options, const Mesh& scan_in,
                ViewedScan* out, PhotoHead* h, ScanFitSummary* sum) {
  const auto t = std::chrono::steady_clock::now();
  ScanViews& views = out->views;
  Eigen::Matrix3d& R = out->R;
  Status s = FindScanOrientation(pipeline, scan_in, options, &R, &views, sum);
  if (!s.ok()) return s;
  const Eigen::Vector3d about = ComputeBoundingBox(scan_in.V).center();
  Mesh& scan = out->scan;
  scan = R.isIdentity() ? scan_in : RotatedAbout(scan_in, R, about);
  if (!R.isIdentity()) out->to_oriented = RotationAbout(R, about);
  if (views.winding < 0) {  // faces wound inside out: turned so that culling works
    scan.F.col(1).swap(scan.F.col(2));
    if (scan.FUV.rows()) scan.FUV.col(1).swap(scan.FUV.col(2));
    views.winding = 1;
  }
  scan.N = ComputeVertexNormals(scan.V, scan.F);  // once, for every view rendered below
  OffscreenRenderer* renderer = pipeline.renderer();
  if (!(s = RenderScanViews(renderer, scan, options.render_size, &views)).ok()) return s;
  h->seconds["views"] = Since(t);
  // Normalization only: the features are found once the side frame is made exact.
  auto normalize = [&](PhotoHead* ph) {
    const auto t0 = std::chrono::steady_clock::now();
    const Eigen::Vector4i front_box = FaceBoxInFront(views);
    const Status st =
        pipeline.Normalize(views.front_rr.color, views.side_rr.color, &ph->photos, &front_box);
    ph->seconds["normalize"] += Since(t0);
    return st;
  };
  if (!(s = normalize(h)).ok()) return s;
  // A rolled head is turned upright about the view axis through the face, and looked at again.
  const double roll = h->photos.front_m.roll_degrees;
  if (std::abs(roll) > options.roll_threshold_degrees) {
    const Eigen::Matrix3d Rz =
        Eigen::AngleAxisd(roll * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    scan = RotatedAbout(scan, Rz, views.face_center);
    out->to_oriented = RotationAbout(Rz, views.face_center) * out->to_oriented;
    scan.N = ComputeVertexNormals(scan.V, scan.F);
    R = Rz * R;
    sum->roll_degrees = roll;
    views.box = h->photos.front_m.face_box;
    views.probe = views.front;
    if (!(s = RenderScanViews(renderer, scan, options.render_size, &views)).ok()) return s;
    PhotoHead again;
    again.seconds = h->seconds;
    if (!(s = normalize(&again)).ok()) return s;
    *h = std::move(again);
  }
  sum->orientation = R;
  if (h->photos.side_frame.mirrored)
    return Status::ProcessingError("the scan's side view was taken for a right profile");
  return Status::Ok();
}

}  // namespace

Status ScanFitter::Run(const Mesh& scan_in, ScanHead* out) const {
  if (scan_in.num_faces() == 0) return Status::InputError("the scan has no faces");
  Status s = ValidateMesh(scan_in, "scan");
  if (!s.ok()) return Status::InputError(s.message());
  ScanHead r;
  ScanFitSummary& sum = r.summary;
  PhotoHead& h = r.head;
  const ScanTopology& topology = prepared_->topology;

  // 1-2. Orientation, framing, the lit views; the frames made to agree, the features found in
  // them (the side points at the heights the exact frames give).
  ViewedScan viewed;
  if (!(s = ViewScan(*pipeline_, options_.views, scan_in, &viewed, &h, &sum)).ok()) return s;
  const Mesh& scan = viewed.scan;
  MatchSideFrame(&h.photos);
  if (!(s = pipeline_->DetectFeatures(&h)).ok()) return s;
  r.scan_to_frame = ScanToFrame(viewed.views, h.photos);
  const Eigen::MatrixXd Sf = r.scan_to_frame.Apply(scan.V);

  // 3. Feature points: depth of the front points from the scan, side points the scan supports.
  auto t = std::chrono::steady_clock::now();
  std::vector<FeatureObservation> obs = pipeline_->Observations(h);
  // The scan's surface index, built once: here in the scan's coordinates (its open boundary),
  // moved into the head's space for the fit below.
  SurfaceIndex surface;
  if (!(s = SurfaceIndex::Build(scan.V, scan.F, &surface)).ok())
    return Status::InputError("scan: " + s.message());
  const ScanInFrame in_frame{scan,    Sf,           r.scan_to_frame.scale,
                             surface, viewed.views, h.photos.front_frame.mm_per_pixel};
  TakeDepthsFromScan(*head_, topology, in_frame, options_.depths, &obs, &sum);
  // Without the back of the head the depth relation is fitted on the face alone; its slope would
  // stretch the back of the head it is extrapolated to, so it keeps the width's slope.
  FeaturePoints3dOptions points = pipeline_->options().points;
  if (!sum.covers_back) points.fit_depth_scale = false;
  // The scan gives the face's depths itself; the profile's relief is for photos.
  points.profile_relief_mm = 0;
  if (!(s = pipeline_->Points(obs, &h, &points)).ok()) return s;
  h.seconds["points"] = Since(t);

  // 4. Coarse fit.
  pipeline_->Deform(&h);
  r.coarse = h.mesh.V;

  // 5-6. Fine fit and refinement against the scan in the head's space.
  r.scan_in_head = h.to_generic.Apply(Sf);
  r.scan_to_head = AsMatrix(h.to_generic) * AsMatrix(r.scan_to_frame) * viewed.to_oriented;
  surface.ApplySimilarity(r.scan_to_frame.scale, r.scan_to_frame.translation);
  surface.ApplySimilarity(h.to_generic.scale, h.to_generic.translation);
  Eigen::MatrixXd V = r.coarse;
  t = std::chrono::steady_clock::now();
  if (options_.fine.enabled)
    FineFit(*head_, topology, surface, r.coarse, options_.fine, options_.depths.neighbours, &V,
            &sum);
  r.fine = V;
  h.seconds["fine_fit"] = Since(t);
  t = std::chrono::steady_clock::now();
  if (options_.refine.enabled) {
    RefineSurface(prepared_->refinement, topology, head_->mesh.F, surface,
                  viewed.views.winding != 0, r.coarse, options_.refine, &V, &sum);
  }
  ApplyFollowers(topology, r.coarse, &V);
  prepared_->lids.Apply(&V);
  h.mesh.V = V;
  h.mesh.N.resize(0, 3);
  if (options_.refine.enabled) h.seconds["refine"] = Since(t);

  // 7. Texture from the views' unlit colours (the scan's albedo), through the photo path's
  // mosaic; what the views do not cover is filled.
  t = std::chrono::steady_clock::now();
  UseUnlitViews(&viewed.views, &h.photos);
  h.seconds["views"] += Since(t);
  // The head lies on the scan's own surface as these frames see it: the views are read through
  // the frames as they are (no detectors' offset to take back, pipeline/pixel_frame.h).
  h.front_pixels = h.photos.front_frame;
  h.side_pixels = h.photos.side_frame;
  if (!(s = pipeline_->Texture(&h)).ok()) return s;
  h.warnings = h.photos.warnings;
  for (const auto& w : h.points3d.warnings) h.warnings.push_back(w);
  if (sum.orientation_searched)
    h.warnings.push_back("the scan was not in the y-up, face-toward-+z convention; reoriented");
  *out = std::move(r);
  return Status::Ok();
}

}  // namespace headclone
