#pragma once
// The Minimum Perceptible Actions of the generic head carried over to any head of its topology
// (paper section 3): precomputed once per head (MpaRig), then evaluated per frame. The head's
// FAPU, and glTF morph targets and clips of the actions. docs/animation.md describes the units.

#include <map>
#include <string>
#include <vector>

#include "animation/muscle_ffd.h"
#include "core/generic_head.h"

namespace headclone {

/// The MPA structure of one head. Displacement actions are pseudo-muscles: FFD lattices
/// over the action's region (one, or two when the table moves the region's parts in opposite
/// directions, as press_lips does), refitted to their regions' boxes on this head, whose
/// control-point displacements (scaled by the head's FAPU ratio for the action) are fitted once,
/// by least squares, to the generic head's displacement table. Rotation actions (jaw, lids,
/// eyeballs) turn weighted vertices about pivots carried to the head. Actions combine:
/// displacements add, then rotations apply. Per vertex the FFD is precomputed (X' - X = I sum dP
/// B), so a frame costs a few operations per moved vertex.
class MpaRig {
 public:
  /// `head` has the generic topology (a clone, a fitted scan, or the generic head itself).
  static Status Create(const GenericHead& generic, const Mesh& head, MpaRig* rig);
  /// A head read back from a glb with one morph target per MPA (named as the MPAs): the actions
  /// are the morph targets, linear in the intensity (rotations linearized at intensity 1).
  static Status FromMorphTargets(const GenericHead& generic, const Mesh& head, MpaRig* rig);

  int num_mpas() const { return static_cast<int>(names_.size()); }
  const std::vector<std::string>& names() const { return names_; }
  int FindMpa(const std::string& name) const;
  double min(int i) const { return range_[i].first; }
  double max(int i) const { return range_[i].second; }
  const Eigen::MatrixXd& neutral() const { return neutral_; }

  /// Vertex positions for one set of intensities (num_mpas(), clamped to each range). Only the
  /// vertices some action moves are written after the first call with `V`.
  void Evaluate(const Eigen::VectorXd& intensities, Eigen::MatrixXd* V) const;
  /// The head at intensity 1 of action `i` minus the neutral head (a glTF morph target).
  Eigen::MatrixXd MorphTarget(int i) const;
  /// The pseudo-muscles of displacement action `i` on this head (one lattice each; none for
  /// rotations), and which of them moves each region vertex.
  const std::vector<MuscleLattice>& muscles(int i) const { return actions_[i].muscles; }
  const std::vector<int>& muscle_of_vertex(int i) const { return actions_[i].muscle_of; }
  /// Named morph targets for every action (what head.glb carries).
  std::vector<headclone::MorphTarget> MorphTargets() const;

 private:
  struct Rotation {
    Eigen::Vector3d pivot, axis;
    double angle_radians = 0;
    std::vector<int> vertices;
    std::vector<double> weights;
  };
  struct Action {
    std::vector<MuscleLattice> muscles;
    std::vector<int> muscle_of;  // per region vertex
    std::vector<int> vertices;
    std::vector<Eigen::Vector3d> displacements;  // per region vertex at intensity 1
    std::vector<Rotation> rotations;
  };
  // The muscles of displacement action `m` on `head`, with `scale` its FAPU ratio, and the
  // displacements they make at intensity 1.
  static void CarryMuscles(const GenericHead& generic, const Mpa& m, const Mesh& head, double scale,
                           Action* a);
  // An eyeball on the generic head and on this head, where the fit placed it by a scale and a
  // translation (deform/restore_parts.h).
  struct EyeFrame {
    Eigen::Vector3d generic_mean, head_mean;
    double generic_spread = 0, scale = 1;  // RMS distance of its vertices from their mean
  };
  static std::vector<EyeFrame> EyeFrames(const GenericHead& generic, const Mesh& head);
  // Rotation `rot` with its pivot carried to `head` (`offset`: head minus generic vertices). A
  // pivot inside an eyeball (the lids', the eyes' own) moves with that eyeball, so the lids turn
  // about the same point of their eyeball as on the generic head and stay in front of it.
  static Rotation CarryRotation(const GenericHead& generic, const MpaRotation& rot,
                                const Mesh& head, const Eigen::MatrixXd& offset,
                                const std::vector<EyeFrame>& eyes);
  void BuildPlayback();  // the vertex-major tables below, from actions_

  std::vector<std::string> names_;
  std::vector<std::pair<double, double>> range_;
  std::vector<Action> actions_;
  Eigen::MatrixXd neutral_;
  // Playback tables over the moved ("touched") vertices only, by local index: per action its
  // displacement entries (contiguous), per rotation group its vertices with an index into the
  // group's distinct weights, so that a frame computes one sine and cosine per distinct weight.
  // Inactive actions cost nothing; a frame copies the touched neutral positions into a scratch
  // buffer, adds the active displacements, applies the active rotations and writes back.
  struct Group {
    int action;
    Eigen::Vector3d pivot, axis;
    double angle_radians;
    std::vector<double> levels;  // distinct weights
    std::vector<int> local, level;
  };
  std::vector<int> touched_;  // mesh vertex of each local index
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> touched_neutral_;
  std::vector<std::vector<int>> disp_local_;        // per action: local indices
  std::vector<std::vector<Eigen::Vector3f>> disp_;  // per action: offsets (float: half the traffic)
  std::vector<Group> groups_;
};

/// The head's FAPU in mm (ES, IRISD, ENS, MNS, MW) measured from its feature points the way the
/// generic head's FAPU0 relate to its own points.
std::map<std::string, double> MeasureFapu(const GenericHead& generic, const Mesh& head);

/// A glTF clip of `weights` (frames by the rig's MPAs, at `fps`) for `targets`: morph targets
/// named as MPAs, in any order (targets that name no MPA stay at 0).
MorphAnimation MpaClip(const MpaRig& rig, const Eigen::MatrixXd& weights, double fps,
                       const std::vector<MorphTarget>& targets, const std::string& name);

}  // namespace headclone
