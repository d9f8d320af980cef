#pragma once
// MPEG-4 FAP values mapped onto the generic head's MPAs (its FapMapping table, paper section 3).

#include <vector>

#include "animation/fap_stream.h"
#include "core/generic_head.h"

namespace headclone {

/// FAP values -> MPA intensities through the generic head's FapMapping table: a FAP moves its point
/// by FAP * FAPU (FAPU = FAPU0 / 1024, angles in 1e-5 rad); intensity = weight * that / g with g
/// the action's motion of the point at intensity 1 on the generic head (the head's own actions
/// scale with its FAPU, so the intensities hold for any head). FAP 2 adds the expression table.
class FapMapper {
 public:
  static Status Create(const GenericHead& generic, FapMapper* mapper);
  /// One frame of a stream to intensities (num MPAs); unset FAPs contribute nothing.
  void Intensities(const FapStream& stream, int frame, Eigen::VectorXd* intensities) const;

 private:
  struct Term {
    int fap, mpa;
    double gain;  // intensity per FAP unit
  };
  std::vector<Term> terms_;
  int num_mpas_ = 0;
  const GenericHead* generic_ = nullptr;
};

/// Intensities over time of a FAP stream, one row per frame of the stream: frames by MPAs.
Eigen::MatrixXd SampleFapStream(const FapMapper& mapper, const FapStream& stream);

}  // namespace headclone
