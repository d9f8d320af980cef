#pragma once
// The generic head's base surface: horizontal cross-sections (a polar superellipse per height,
// lofted from midline profile curves) carry the skull, face, jaw and neck; the face and ear
// relief (relief.h) is added along the section normal.

#include <Eigen/Core>

namespace headclone::head_builder {

/// Polar superellipse section at height y: the surface point at polar angle theta (0 = front,
/// +pi/2 = the subject's left) in the horizontal plane, as (x, z).
Eigen::Vector2d Section(double y, double theta);

/// Outward unit normal of the section curve in the horizontal plane, as (nx, nz).
Eigen::Vector2d SectionNormal(double y, double theta);

/// The skin surface at height y and polar angle theta: the section with the face and ear relief.
Eigen::Vector3d SurfacePoint(double y, double theta);

/// The top of the head (the pole of the skull cap).
Eigen::Vector3d VertexPole();

/// Hairline height as a function of the polar angle (degrees, 0 = front): short hair above it.
double HairlineY(double theta_deg);

}  // namespace headclone::head_builder
