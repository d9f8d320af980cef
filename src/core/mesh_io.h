#pragma once
// Reading and writing meshes by file extension: VRML97 (.wrl) and Open Inventor (.iv) through
// Coin3D, Wavefront OBJ (+MTL), and glTF 2.0 binary (.glb) through tinygltf. Textures travel with
// the mesh: read from files beside the model (or embedded in a .glb) and written beside it (or
// embedded). See docs/formats.md.

#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "core/image.h"
#include "core/mesh.h"
#include "core/status.h"

namespace headclone {

/// VRML97's unit is the metre, and so is Open Inventor's when a Units node names one; headclone's
/// is the millimetre. The writers keep the millimetres and put them under a node of this name
/// that scales them to metres for other programs (VRML: a Transform, Inventor: a Units node);
/// the reader makes that node neutral, so headclone reads back exactly the millimetres it wrote.
inline constexpr const char* kUnitNodeName = "HC_MILLIMETRES";

struct MeshReadOptions {
  /// VRML/Inventor/OBJ/glTF: merge every shape into a single part instead of one part per shape.
  bool merge_parts = false;
  /// Decode referenced textures. When false, Material::texture_name is still filled in and a
  /// missing texture file is not an error.
  bool load_textures = true;
  ImageReadOptions image;  ///< limits for texture images
  /// Vertices and triangles a reader accepts: a larger mesh is refused while it is read, before
  /// it takes the memory (20 million vertices are about 2 GB as a headclone mesh).
  int64_t max_vertices = 20'000'000;
  int64_t max_faces = 40'000'000;
};

/// Throws StatusError (an input error naming `path`) when `vertices` or `faces` pass the limits
/// of `options`. The readers call it as their meshes grow.
void CheckMeshSize(const std::string& path, size_t vertices, size_t faces,
                   const MeshReadOptions& options);

/// Reads .wrl (VRML97), .iv (Inventor), .obj, .glb or .ply (read only) by extension. Errors name
/// the file and, where the format has lines, the line.
Status ReadMesh(const std::string& path, Mesh* mesh, const MeshReadOptions& options = {});

/// Encoded textures shared by several writes of one mesh (a head written as .glb, .wrl, .iv and
/// .obj): each distinct image is encoded once per format and quality, and a texture file already
/// written through the cache with the same bytes is not written again.
struct TextureEncodings {
  struct Key {
    size_t hash;  // of the pixels
    int width, height, channels, jpeg_quality;
    std::string format;
    bool operator<(const Key& o) const {
      return std::tie(hash, width, height, channels, jpeg_quality, format) <
             std::tie(o.hash, o.width, o.height, o.channels, o.jpeg_quality, o.format);
    }
  };
  std::map<Key, std::vector<uint8_t>> bytes;
  std::map<std::string, const std::vector<uint8_t>*> files;  ///< path -> bytes written there
};

struct MeshWriteOptions {
  /// Texture files written beside .wrl/.iv/.obj outputs and embedded in .glb: "png" or "jpeg".
  std::string texture_format = "png";
  int jpeg_quality = 92;
  /// Name texture files after each material's texture_name (PNG or JPEG by its extension)
  /// instead of "<stem>_<material>.<ext>", so that several models written into one folder share
  /// one texture file; .glb embeds by the same format rule.
  bool texture_names_from_materials = false;
  /// Write comments with the program name (off for byte-stable test fixtures it never matters).
  std::string generator = "headclone";
  TextureEncodings* encodings = nullptr;  ///< optional, not owned (see TextureEncodings)
};

/// Writes .wrl, .iv, .obj (+ .mtl) or .glb by extension. Textures go beside text formats as
/// "<stem>_<material>.<png|jpg>", referenced relatively; .glb embeds them. Every file is written
/// to a temporary name and renamed; on failure nothing new is left behind.
Status WriteMesh(const std::string& path, const Mesh& mesh, const MeshWriteOptions& options = {});

/// Resolves a texture reference found in `model_path` relative to the model's folder. Absolute
/// paths, ".." components and URLs with a scheme are refused (a model file must not make the
/// program read files outside its own folder).
Status ResolveTextureReference(const std::string& model_path, const std::string& reference,
                               std::string* resolved);

/// The rule behind ResolveTextureReference for any file a model names (a glTF buffer, an image, a
/// VRML url): relative to the model's folder, no "..", no scheme, and, when it exists, a regular
/// file that stays inside the folder once links are followed (never a FIFO or a device). `what`
/// names the reference in the message ("texture reference", "buffer 0's URI").
Status ResolveFileReference(const std::string& model_path, const std::string& what,
                            const std::string& reference, std::string* resolved);

// Per-format entry points (ReadMesh/WriteMesh dispatch to these).
Status ReadInventorOrVrml(const std::string& path, Mesh* mesh, const MeshReadOptions& options);
Status ReadObj(const std::string& path, Mesh* mesh, const MeshReadOptions& options);
Status ReadGlb(const std::string& path, Mesh* mesh, const MeshReadOptions& options);
/// Stanford PLY, read only (ascii and binary; see ply_io.cc for the properties understood).
Status ReadPly(const std::string& path, Mesh* mesh, const MeshReadOptions& options);
Status WriteVrml(const std::string& path, const Mesh& mesh, const MeshWriteOptions& options);
Status WriteInventor(const std::string& path, const Mesh& mesh, const MeshWriteOptions& options);
Status WriteObj(const std::string& path, const Mesh& mesh, const MeshWriteOptions& options);
Status WriteGlb(const std::string& path, const Mesh& mesh, const MeshWriteOptions& options);

}  // namespace headclone
