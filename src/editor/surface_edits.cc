#include "editor/surface_edits.h"

#include <chrono>

namespace headclone {
namespace {

// The vertices moved by their rows of `D` (the rows that are zero left bit for bit as they are),
// and the normals, when the mesh has them, computed again if any moved.
void Displace(const Eigen::MatrixXd& D, bool moved, Mesh* mesh) {
  for (int v = 0; v < mesh->num_vertices(); ++v)
    if (D.row(v).squaredNorm() > 0) mesh->V.row(v) += D.row(v);
  if (mesh->N.rows() == mesh->num_vertices() && moved)
    mesh->N = ComputeVertexNormals(mesh->V, mesh->F);
}

}  // namespace

Camera MeshFrameCamera(const PhotoHead& head, View view) {
  // The photo frame is the mesh's frame scaled and moved (to_generic: no rotation).
  Camera cam = PhotoCamera(head, view);
  const Similarity& g = head.to_generic;
  cam.center = g.scale * cam.center + g.translation;
  cam.pixels_per_unit /= g.scale;
  cam.distance *= g.scale;
  return cam;
}

Status ApplyInflation(const GenericHead& generic, const InflationEdit& edit,
                      const InflationOptions& options, PhotoHead* head, InflationSummary* summary) {
  if (edit.view != View::kFront && edit.view != View::kSide)
    return Status::InvalidArgument("inflation: a silhouette is drawn in the front or side photo");
  if (edit.view == View::kSide && !head->photos.has_side)
    return Status::InvalidArgument(
        "inflation: the silhouette is in the side photo, and there is none");
  Mesh& mesh = head->mesh;
  const std::vector<char> movable = SkinAndHairVertices(mesh);
  InflationField field;
  Status s = InflationField::Create(edit.shape, mesh.V, mesh.F, MeshFrameCamera(*head, edit.view),
                                    options, &field);
  if (!s.ok()) return s;
  Eigen::MatrixXd D;
  InflationSummary sum;
  s = ComputeInflation(field, mesh.V, mesh.F, movable,
                       OperatorPinnedVertices(generic, head->features, mesh.num_vertices()),
                       options, &D, &sum);
  if (!s.ok()) return s;
  Displace(D, sum.moved > 0, &mesh);
  if (summary) *summary = sum;
  return Status::Ok();
}

Status ApplyCrossSketch(const GenericHead& generic, const CrossSketchEdit& edit,
                        const CrossSketchOptions& options, PhotoHead* head,
                        CrossSketchSummary* summary) {
  if (edit.view != View::kFront && edit.view != View::kSide)
    return Status::InvalidArgument("cross sketch: strokes are drawn in the front or side photo");
  if (edit.view == View::kSide && !head->photos.has_side)
    return Status::InvalidArgument(
        "cross sketch: the strokes are in the side photo, and there is "
        "none");
  Mesh& mesh = head->mesh;
  const Camera cam = MeshFrameCamera(*head, edit.view);
  const std::vector<int> pins =
      OperatorPinnedVertices(generic, head->features, mesh.num_vertices());
  std::vector<Eigen::Vector2d> held;
  for (const int v : pins) held.push_back(cam.Project(mesh.V.row(v).transpose()));
  CrossSketchField field;
  Status s = CrossSketchField::Create(edit.strokes, mesh.V, mesh.F, cam, held, options, &field);
  if (!s.ok()) return s;
  Eigen::MatrixXd D;
  CrossSketchSummary sum;
  s = ComputeCrossSketch(field, mesh.V, mesh.F, SkinAndHairVertices(mesh), pins, options, &D, &sum);
  if (!s.ok()) return s;
  Displace(D, sum.moved > 0, &mesh);
  if (summary) *summary = sum;
  return Status::Ok();
}

Status ApplySurfaceEdits(const GenericHead& generic, const SurfaceEdits& edits,
                         const InflationOptions& inflation, const ReliefOptions& relief,
                         const CrossSketchOptions& cross_sketch, PhotoHead* head) {
  auto since = [](std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  auto start = std::chrono::steady_clock::now();
  for (const InflationEdit& e : edits.inflations)
    if (Status s = ApplyInflation(generic, e, inflation, head); !s.ok()) return s;
  if (!edits.inflations.empty()) head->seconds["inflation"] = since(start);
  start = std::chrono::steady_clock::now();
  for (const CrossSketchEdit& c : edits.cross_sketches)
    if (Status s = ApplyCrossSketch(generic, c, cross_sketch, head); !s.ok()) return s;
  if (!edits.cross_sketches.empty()) head->seconds["cross_sketch"] = since(start);
  start = std::chrono::steady_clock::now();
  for (const ReliefEdit& r : edits.reliefs)
    if (Status s = ApplyRelief(generic, r, relief, head); !s.ok()) return s;
  if (!edits.reliefs.empty()) head->seconds["relief"] = since(start);
  return Status::Ok();
}

}  // namespace headclone
