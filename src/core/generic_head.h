#pragma once
// The generic animatable head every clone is made from (paper section 2.3, 3): its mesh, the ~160
// named feature points bound to skin vertices, the front and side wireframes the snakes start
// from, and the animation structure (Minimum Perceptible Actions, FAP -> MPA mapping, FAPU).
// The files live in generic_models/ and are written by tools/make_generic_head.

#include <map>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "core/status.h"

namespace headclone {

/// Which photo sees a feature point.
enum class FeatureView { kFront, kSide, kBoth };

/// One named feature point (ALGORITHMS.md section 7).
struct FeaturePoint {
  std::string name;   ///< unique, e.g. "eye_outer_corner_l"
  std::string group;  ///< outline, hairline, brows, eyes, nose, mouth, ears, chin, neck, back ...
  FeatureView view = FeatureView::kFront;
  /// Coordinates each view gives, e.g. front "xy", side "z"; ear points: front "x", side "yz".
  std::string front_coords, side_coords;
  std::string fdp;     ///< MPEG-4 FDP number ("3.7") or ""
  std::string mirror;  ///< name of the mirror partner, "" for midline points
  int vertex = -1;     ///< bound vertex of the generic mesh
  std::string part;    ///< part of that vertex ("skin" for all but the pupils)
};

/// An ordered contour of a wireframe; node k always maps to the same feature point.
struct Contour {
  std::string name;
  bool closed = false;
  std::vector<std::string> nodes;  ///< feature point names in order
};

/// One of the two 2D wireframes. Front coordinates are (x, y); side coordinates are (z, y) as seen
/// from the subject's left (image right is -z).
struct Wireframe {
  std::string view;  ///< "front" or "side"
  std::vector<Contour> contours;
};

/// Vertices turning about one pivot: by weight * intensity * angle_degrees about axis.
struct MpaRotation {
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  ///< unit; right-hand rule
  double angle_degrees = 0;                         ///< at intensity 1
  std::vector<int> vertices;
  std::vector<double> weights;
};

/// A Minimum Perceptible Action of the pseudo-muscle structure (Kalra et al. 1991).
struct Mpa {
  std::string name;
  std::string description;
  double min = 0, max = 1;  ///< intensity range
  std::string kind;         ///< "displace" or "rotate"
  std::string driver;       ///< feature point whose motion characterises the action
  // kind == "displace": per-vertex displacement (mm) at intensity 1, scaled by the intensity.
  std::vector<int> vertices;
  std::vector<Eigen::Vector3d> displacements;
  // kind == "rotate": jaw and eyes turn about pivots (one group per pivot).
  std::vector<MpaRotation> rotations;
};

/// FAP -> MPA. The FAP moves feature point `point` by FAP * FAPU along `axis` (its positive
/// direction); the MPA moves that point by g (mm, along `axis`) at intensity 1, so
/// intensity = weight * FAP * FAPU / g. Angle FAPs (AU = 1e-5 rad) use the MPA's rotation:
/// intensity = weight * FAP * 1e-5 / angle (radians); axis is then "angle".
struct FapMapping {
  int fap = 0;
  std::string fap_name;
  std::string mpa;
  std::string point;  ///< feature point the FAP moves
  std::string axis;   ///< "x", "-x", "y", "-y", "z", "-z", or "angle"
  std::string fapu;   ///< "MNS", "MW", "ENS", "ES", "IRISD" or "AU"
  double weight = 1;  ///< share of the FAP this MPA carries (several MPAs can split one FAP)
};

struct GenericHead {
  Mesh mesh;
  std::vector<FeaturePoint> points;
  Wireframe front, side;
  std::vector<Mpa> mpas;
  std::vector<FapMapping> fap_mappings;
  std::map<std::string, double> fapu0;  ///< ES0, IRISD0, ENS0, MNS0, MW0 in mm

  /// Index of the feature point with this name, or -1.
  int FindPoint(const std::string& name) const;
  /// Position of a feature point on the mesh.
  Eigen::Vector3d PointPosition(int i) const { return mesh.V.row(points[i].vertex).transpose(); }
};

/// File names inside a generic-model folder.
inline constexpr const char* kGenericMeshFile = "generic_head.wrl";
inline constexpr const char* kFeaturePointsFile = "feature_points.json";
inline constexpr const char* kWireframesFile = "wireframes.json";
inline constexpr const char* kAnimationFile = "animation.json";

/// Loads the generic head from a folder (mesh, tables), checking that every reference resolves.
Status LoadGenericHead(const std::string& folder, GenericHead* head);

/// Writes the tables (not the mesh) as pretty-printed JSON with fixed precision (diffable,
/// deterministic).
Status WriteGenericHeadTables(const std::string& folder, const GenericHead& head);

std::string FeatureViewName(FeatureView v);

/// The folder of the generic model: $HEADCLONE_GENERIC_MODELS if set, else the installed copy
/// (share/headclone/generic_models beside the executable's bin/), else the source tree's
/// generic_models/ baked in at build time (core/data_folder.h).
std::string DefaultGenericModelsFolder();

}  // namespace headclone
