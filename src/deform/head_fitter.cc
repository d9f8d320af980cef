#include "deform/head_fitter.h"

#include "deform/restore_parts.h"

namespace headclone {

Status HeadFitter::Create(const GenericHead& head, const DirichletFfdOptions& options,
                          HeadFitter* f) {
  f->head_ = &head;
  const Eigen::MatrixXd& V = head.mesh.V;
  f->controls_.resize(head.points.size(), 3);
  std::vector<int> bound(V.rows(), -1);
  for (size_t i = 0; i < head.points.size(); ++i) {
    f->controls_.row(i) = V.row(head.points[i].vertex);
    bound[head.points[i].vertex] = static_cast<int>(i);
  }
  // The two tooth rows move as one so that their bite stays closed.
  f->rigid_groups_ = {PartVertices(head.mesh, {"eye_l"}), PartVertices(head.mesh, {"eye_r"}),
                      PartVertices(head.mesh, {"teeth_upper", "teeth_lower"})};
  f->seal_ = OpeningSeal::Create(head, HeadOpenings());
  f->lids_ = LidClearance::Create(head.mesh, kLidClearanceMm);
  return DirichletFfd::Precompute(f->controls_, V, bound, options, &f->ffd_);
}

Mesh HeadFitter::Fit(const Eigen::MatrixXd& targets) const {
  Mesh mesh = head_->mesh;
  mesh.V = ffd_.Apply(targets - controls_);
  for (const auto& g : rigid_groups_) RestorePartShape(head_->mesh.V, g, &mesh.V);
  seal_.Apply(targets, &mesh.V);
  lids_.Apply(&mesh.V);
  mesh.N.resize(0, 3);
  return mesh;
}

}  // namespace headclone
