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
  f->rigid_groups_.clear();
  for (const std::vector<const char*>& group : std::vector<std::vector<const char*>>{
           {"eye_l"}, {"eye_r"}, {"teeth_upper", "teeth_lower"}}) {
    std::vector<char> seen(V.rows(), 0);
    std::vector<int> vertices;
    for (const char* part : group) {
      const int p = head.mesh.FindPart(part);
      for (int fi = 0; fi < head.mesh.num_faces(); ++fi) {
        if (head.mesh.face_part[fi] != p) continue;
        for (int k = 0; k < 3; ++k) {
          const int v = head.mesh.F(fi, k);
          if (!seen[v]) seen[v] = 1, vertices.push_back(v);
        }
      }
    }
    f->rigid_groups_.push_back(vertices);
  }
  return DirichletFfd::Precompute(f->controls_, V, bound, options, &f->ffd_);
}

Mesh HeadFitter::Fit(const Eigen::MatrixXd& targets) const {
  Mesh mesh = head_->mesh;
  mesh.V = ffd_.Apply(targets - controls_);
  for (const auto& g : rigid_groups_) RestorePartShape(head_->mesh.V, g, &mesh.V);
  mesh.N.resize(0, 3);
  return mesh;
}

}  // namespace headclone
