#pragma once
// Triangle mesh with optional UVs, normals, colours, named parts and materials, morph targets and
// morph-weight animation clips. Plain data in the libigl style: Eigen matrices with documented
// sizes, no inheritance.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "core/image.h"

namespace headclone {

/// A surface look: a base colour and optionally a texture image.
struct Material {
  std::string name;                              ///< unique within a mesh
  Eigen::Vector3f base_color{0.8f, 0.8f, 0.8f};  ///< linear RGB in [0,1]
  Image texture;                                 ///< empty() when the material is untextured
  std::string texture_name;  ///< file name the texture had when read (or should get when written)
};

/// A named group of faces (skin, eyes, teeth, hair ...) drawn with one material.
struct Part {
  std::string name;
  int material = -1;  ///< index into Mesh::materials, or -1 for the default look
};

/// Per-vertex offsets that a glTF morph target adds to the base positions.
struct MorphTarget {
  std::string name;
  Eigen::MatrixXd dV;  ///< #V by 3 displacement of every vertex
};

/// An animation of the morph-target weights, sampled at key times (linear interpolation).
struct MorphAnimation {
  std::string name;
  Eigen::VectorXd times;    ///< #K key times in seconds, strictly increasing
  Eigen::MatrixXd weights;  ///< #K by #targets weights
};

struct Mesh {
  Eigen::MatrixXd V;  ///< #V by 3 vertex positions (model units; mm for heads)
  Eigen::MatrixXi F;  ///< #F by 3 triangle vertex indices, counter-clockwise seen from outside
  Eigen::MatrixXd
      UV;  ///< #UV by 2 texture coordinates (u right, v up, OpenGL convention); may be empty
  Eigen::MatrixXi FUV;  ///< #F by 3 indices into UV, or empty when there are no UVs
  Eigen::MatrixXd N;    ///< #V by 3 unit vertex normals, or empty (computed when needed)
  Eigen::MatrixXf C;    ///< #V by 3 vertex colours in [0,1], or empty

  std::vector<Material> materials;
  std::vector<Part> parts;    ///< at least one part when F is non-empty
  Eigen::VectorXi face_part;  ///< #F part index of every face

  std::vector<MorphTarget> morph_targets;
  std::vector<MorphAnimation> animations;

  int num_vertices() const { return static_cast<int>(V.rows()); }
  int num_faces() const { return static_cast<int>(F.rows()); }
  bool has_uvs() const { return UV.rows() > 0 && FUV.rows() == F.rows(); }
  bool has_texture() const;

  /// Index of the part with this name, or -1.
  int FindPart(const std::string& name) const;
  /// Number of faces in part `p`.
  int PartFaceCount(int p) const;
};

/// Axis-aligned bounding box of the vertices; min > max for an empty mesh.
struct BoundingBox {
  Eigen::Vector3d min, max;
  Eigen::Vector3d center() const { return 0.5 * (min + max); }
  Eigen::Vector3d extent() const { return max - min; }
};
BoundingBox ComputeBoundingBox(const Eigen::MatrixXd& V);

/// Rows gathered by a reader into one matrix (#rows by the row's size).
template <class Matrix, class Row>
Matrix StackRows(const std::vector<Row>& rows) {
  Matrix m(rows.size(), Row::SizeAtCompileTime);
  for (size_t i = 0; i < rows.size(); ++i) m.row(i) = rows[i];
  return m;
}

/// Area-weighted unit vertex normals. Returns #V by 3.
Eigen::MatrixXd ComputeVertexNormals(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

/// Checks internal consistency (sizes, index ranges, finite values). Returns an error naming what
/// is wrong, prefixed by `what` (usually the file name).
Status ValidateMesh(const Mesh& mesh, const std::string& what);

/// Collapses all parts into one named "merged" that keeps the first textured (or first) material.
void MergeParts(Mesh* mesh);

/// Vertices used by the faces of the named parts, ascending and unique (unknown names add none).
std::vector<int> PartVertices(const Mesh& mesh, const std::vector<std::string>& part_names);
/// The mean of rows `rows` of `V` (#V by 3) into `mean`; returns their RMS distance from it (0
/// for no rows). A rigid part placed by a scale and a translation keeps the ratio of the two.
double MeanAndSpread(const Eigen::MatrixXd& V, const std::vector<int>& rows, Eigen::Vector3d* mean);

/// Makes sure every face belongs to a part: adds a part "default" when there are none.
void EnsureParts(Mesh* mesh);

/// Appends `other` to `mesh` (vertices, faces, UVs, parts and materials; colours and normals
/// kept only when both have them). Morph targets are dropped.
void AppendMesh(const Mesh& other, Mesh* mesh);

/// Triangulates a simple polygon given by indices into V (ear clipping in the polygon's best-fit
/// plane; a fan for convex ones, and for polygons of more than 512 corners, whose ear clipping
/// would take minutes). Returns the triangles as triples of positions in `poly`.
std::vector<std::array<int, 3>> TriangulatePolygon(const Eigen::MatrixXd& V,
                                                   const std::vector<int>& poly);

}  // namespace headclone
