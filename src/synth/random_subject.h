#pragma once
// Synthetic subjects with known answers: the generic head deformed by a random but plausible
// shape (anthropometric modes: size, head width, face length, nose, jaw, chin, eye spacing, lips,
// brows, forehead), through the same Dirichlet FFD the pipeline uses. The tests and
// `headclone demo` build on it.

#include <map>
#include <string>

#include "core/generic_head.h"
#include "deform/head_fitter.h"

namespace headclone {

struct RandomSubjectOptions {
  /// Spread of the shape modes: 1 gives roughly the adult population's standard deviations.
  double variation = 1.0;
  /// Left/right asymmetry: the sides shift against each other by up to this much (mm, standard
  /// deviation at the cheeks), smoothly across the face.
  double asymmetry_mm = 1.0;
  Status Check() const;
};

struct RandomSubject {
  Mesh mesh;                            ///< the deformed head (eyes and teeth restored)
  Eigen::MatrixXd feature_points;       ///< #points by 3: the subject's true feature points
  std::map<std::string, double> modes;  ///< the drawn mode values (standard-normal units)
};

/// Precomputed once per generic head: the DFFD of its vertices on its feature points.
class SubjectGenerator {
 public:
  static Status Create(const GenericHead& head, SubjectGenerator* generator);
  /// Same seed, same subject.
  Status Make(unsigned seed, const RandomSubjectOptions& options, RandomSubject* subject) const;
  const GenericHead& head() const { return *head_; }

 private:
  const GenericHead* head_ = nullptr;
  HeadFitter fitter_;
};

}  // namespace headclone
