#pragma once
// The generic head's separate parts as triangle meshes: eyeballs (UV spheres whose pole is the
// pupil) and tooth rows (a rectangle swept along a parabolic arch). Each call appends its
// vertices, texture coordinates and faces (indices into what it appended, offset by what was
// there before).

#include <Eigen/Core>
#include <vector>

namespace headclone::head_builder {

/// A sphere with its pole along +z (the pupil), rings at the given polar angles (degrees) and
/// `segments` around. UV: azimuthal map, radius 0.5 * sqrt(polar / pi) around (0.5, 0.5).
void AddSphere(const Eigen::Vector3d& center, double radius, const std::vector<double>& polar_deg,
               int segments, std::vector<Eigen::Vector3d>* V, std::vector<Eigen::Vector2d>* UV,
               std::vector<Eigen::Vector3i>* F);

/// A tooth row: a rectangle swept along a parabolic arch, closed at both ends. The outer face
/// uses the upper half of the teeth texture (where the tooth boundaries are), the inner faces the
/// plain lower half.
void AddTeethRow(double y_top, double y_bottom, double z_front, double depth, bool upper,
                 std::vector<Eigen::Vector3d>* V, std::vector<Eigen::Vector2d>* UV,
                 std::vector<Eigen::Vector3i>* F);

}  // namespace headclone::head_builder
