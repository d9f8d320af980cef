#pragma once
// The generic head deformed by moving its feature points: the Dirichlet FFD of every vertex on
// the feature points (precomputed once per generic head), with the eyes and the teeth restored
// to their generic shape and placed by scale and translation (paper 2.3.1), the eyes and the mouth
// whose points meet closed (opening_seal.h), and the lids kept in front of the eyeballs
// (lid_clearance.h).

#include <vector>

#include "core/generic_head.h"
#include "deform/dirichlet_ffd.h"
#include "deform/lid_clearance.h"
#include "deform/opening_seal.h"

namespace headclone {

class HeadFitter {
 public:
  static Status Create(const GenericHead& head, const DirichletFfdOptions& options,
                       HeadFitter* fitter);
  /// `targets`: #points by 3 feature positions in the generic head's space. Returns the head.
  Mesh Fit(const Eigen::MatrixXd& targets) const;
  /// Pushes skin that a later stage moved into an eyeball back out (LidClearance::Apply).
  void KeepLidsClear(Eigen::MatrixXd* V) const { lids_.Apply(V); }
  /// #points by 3: the generic head's feature positions (the controls).
  const Eigen::MatrixXd& controls() const { return controls_; }

 private:
  const GenericHead* head_ = nullptr;
  DirichletFfd ffd_;
  Eigen::MatrixXd controls_;
  std::vector<std::vector<int>> rigid_groups_;  ///< left eye, right eye, both tooth rows together
  OpeningSeal seal_;
  LidClearance lids_;
};

}  // namespace headclone
