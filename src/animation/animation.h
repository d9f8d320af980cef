#pragma once
// Animation of any head with the generic head's topology (paper section 3): the pseudo-muscle
// Minimum Perceptible Actions of the generic head carried over to the head, MPEG-4 FAP streams
// mapped onto them, named expressions and visemes, and a timed script format. Precompute once per
// head (MpaRig), then evaluate per frame. docs/animation.md describes the units and formats.

#include <array>
#include <map>
#include <string>
#include <vector>

#include "core/generic_head.h"

namespace headclone {

/// The FFD lattice of a pseudo-muscle (Kalra et al. 1992; ALGORITHMS.md 6.1): a box (origin,
/// size) over the muscle's region with (degree+1)^3 Bernstein control points
/// P_ijk = origin + (i, j, k) / degree * size. At intensity I the control points move by I * dP and
/// a region point X goes to X' = sum P'_ijk B_ijk(s,t,u). The generic table's muscles act by
/// displacing control points only: the RFFD weights stay 1, where the rational FFD is this FFD.
struct MuscleLattice {
  static constexpr int kDegree = 3;  ///< 4 x 4 x 4 control points
  Eigen::Vector3d origin = Eigen::Vector3d::Zero(), size = Eigen::Vector3d::Ones();
  Eigen::MatrixXd dP;  ///< 64 by 3 control-point displacements at intensity 1 (mm)
};
/// The lattice's image of X at intensity I (direct evaluation of the formula above).
Eigen::Vector3d MuscleFfd(const MuscleLattice& lattice, const Eigen::Vector3d& X, double I);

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

/// An MPEG-4 FAP text stream (ISO 14496-2 FAP file, as Xface writes): a header line
/// "2.1 NAME FPS FRAMES", then per frame a line of 68 mask bits and a line with the frame number
/// and the values of the FAPs the mask sets (FAP 1, viseme, takes 4 values and FAP 2, expression,
/// 6).
struct FapStream {
  std::string name;
  double fps = 25;
  /// frames by 69: column f is FAP f (columns 0..2 unused); NaN where the mask does not set it.
  Eigen::MatrixXd values;
  /// Per frame: FAP 2 (expression_select1, intensity1, select2, intensity2), or -1 when unset.
  std::vector<std::array<int, 4>> expression;
  int num_frames() const { return static_cast<int>(values.rows()); }
};

/// Reads a .fap file. Errors name the file and the line.
Status ReadFapStream(const std::string& path, FapStream* stream);
/// As ReadFapStream, from text (`what` names it in errors).
Status ParseFapStream(const std::string& text, const std::string& what, FapStream* stream);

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

/// Named expressions and visemes as MPA intensities (docs/animation.md lists them).
struct NamedPose {
  std::string name;
  std::vector<std::pair<std::string, double>> intensities;
};
const std::vector<NamedPose>&
Expressions();                            ///< neutral, joy, sadness, anger, fear, disgust, surprise
const std::vector<NamedPose>& Visemes();  ///< MPEG-4's 15 visemes, "viseme_pbm" ...
/// MPA intensities of a named expression or viseme; false when unknown.
bool PoseIntensities(const GenericHead& generic, const std::string& name, Eigen::VectorXd* out);

/// A timed animation script (docs/animation.md): lines "START DURATION TARGET INTENSITY [EASING]",
/// TARGET an expression, a viseme or an MPA name, EASING linear | ease-in | ease-out | ease-in-out
/// (default). Each key rises from 0 over the first third of its duration (at most 0.3 s), holds and
/// falls back over the last third; keys add. '#' starts a comment.
struct ScriptKey {
  double start = 0, duration = 1;
  std::string target;
  double intensity = 1;
  std::string easing = "ease-in-out";
  Eigen::VectorXd pose;  ///< the target's MPA intensities at intensity 1
};
struct AnimationScript {
  std::vector<ScriptKey> keys;
  double length = 0;  ///< seconds: the end of the last key
  /// MPA intensities at time t (seconds).
  void Evaluate(double t, Eigen::VectorXd* intensities) const;
};
Status ParseAnimationScript(const GenericHead& generic, const std::string& text,
                            const std::string& what, AnimationScript* script);
Status ReadAnimationScript(const GenericHead& generic, const std::string& path,
                           AnimationScript* script);

/// A glTF clip of `weights` (frames by the rig's MPAs, at `fps`) for `targets`: morph targets
/// named as MPAs, in any order (targets that name no MPA stay at 0).
MorphAnimation MpaClip(const MpaRig& rig, const Eigen::MatrixXd& weights, double fps,
                       const std::vector<MorphTarget>& targets, const std::string& name);

/// Intensities over time of a FAP stream or a script, sampled at `fps`: frames by MPAs.
Eigen::MatrixXd SampleFapStream(const FapMapper& mapper, const FapStream& stream);
Eigen::MatrixXd SampleScript(const AnimationScript& script, double fps, int num_mpas);

}  // namespace headclone
