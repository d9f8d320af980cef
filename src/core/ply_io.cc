// Stanford PLY (ascii, binary little- and big-endian), as range scanners and MeshLab write it:
// vertex x y z, optional normals, colours (red green blue [alpha], 0..255 integers or 0..1
// floats) and per-vertex texture coordinates (u v, s t or texture_u texture_v); faces as a list
// property vertex_indices (or vertex_index), polygons triangulated, optional per-corner
// texcoord lists; the texture named by a "comment TextureFile NAME" header line (MeshLab's
// convention). Other elements and properties are read past.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/mesh_io.h"
#include "core/texture_files.h"

namespace headclone {

namespace {

enum class Type { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

bool ParseType(const std::string& s, Type* t) {
  static const std::pair<const char*, Type> names[] = {
      {"char", Type::kInt8},      {"int8", Type::kInt8},       {"uchar", Type::kUint8},
      {"uint8", Type::kUint8},    {"short", Type::kInt16},     {"int16", Type::kInt16},
      {"ushort", Type::kUint16},  {"uint16", Type::kUint16},   {"int", Type::kInt32},
      {"int32", Type::kInt32},    {"uint", Type::kUint32},     {"uint32", Type::kUint32},
      {"float", Type::kFloat32},  {"float32", Type::kFloat32}, {"double", Type::kFloat64},
      {"float64", Type::kFloat64}};
  for (const auto& [n, ty] : names)
    if (s == n) return (*t = ty, true);
  return false;
}

int Size(Type t) {
  switch (t) {
    case Type::kInt8:
    case Type::kUint8:
      return 1;
    case Type::kInt16:
    case Type::kUint16:
      return 2;
    case Type::kInt32:
    case Type::kUint32:
    case Type::kFloat32:
      return 4;
    case Type::kFloat64:
      return 8;
  }
  return 0;
}

struct Property {
  std::string name;
  Type type = Type::kFloat32;
  bool list = false;
  Type count_type = Type::kUint8;
};

struct Element {
  std::string name;
  long long count = 0;
  std::vector<Property> props;
};

enum class Format { kAscii, kLittle, kBig };

// Reads one value of a type from the body (text or binary).
class Values {
 public:
  Values(std::istream& in, Format f, const std::string& path) : in_(in), f_(f), path_(path) {}
  double Read(Type t) {
    if (f_ == Format::kAscii) {
      std::string tok;
      if (!(in_ >> tok)) throw StatusError{Status::InputError(path_ + ": the file ends early")};
      try {
        size_t used = 0;
        const double v = std::stod(tok, &used);
        if (used != tok.size()) throw std::invalid_argument(tok);
        return v;
      } catch (const std::exception&) {
        if (tok == "nan" || tok == "NaN") return std::nan("");
        throw StatusError{Status::InputError(path_ + ": '" + tok + "' is not a number")};
      }
    }
    unsigned char b[8];
    const int n = Size(t);
    if (!in_.read(reinterpret_cast<char*>(b), n))
      throw StatusError{Status::InputError(path_ + ": the file ends early")};
    if ((f_ == Format::kBig) == (std::endian::native == std::endian::little))
      std::reverse(b, b + n);
    switch (t) {
      case Type::kInt8:
        return static_cast<int8_t>(b[0]);
      case Type::kUint8:
        return b[0];
      case Type::kInt16: {
        int16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case Type::kUint16: {
        uint16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case Type::kInt32: {
        int32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::kUint32: {
        uint32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::kFloat32: {
        float v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::kFloat64: {
        double v;
        std::memcpy(&v, b, 8);
        return v;
      }
    }
    return 0;
  }

 private:
  std::istream& in_;
  Format f_;
  std::string path_;
};

bool IsInteger(Type t) { return t != Type::kFloat32 && t != Type::kFloat64; }

struct Header {
  Format format = Format::kAscii;
  std::vector<Element> elements;
  std::string texture;  // from "comment TextureFile NAME", or ""
};

// The header from the "ply" line to "end_header"; errors name the line.
Status ReadHeader(std::istream& in, const std::string& path, Header* h) {
  std::string line;
  if (!std::getline(in, line) || line.compare(0, 3, "ply") != 0)
    return Status::InputError(path + ": not a PLY file (no 'ply' header)");
  bool have_format = false;
  int n = 1;
  while (true) {
    if (!std::getline(in, line)) return Status::InputError(path + ": the header never ends");
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "end_header") break;
    if (key == "format") {
      std::string f;
      ls >> f;
      if (f == "ascii")
        h->format = Format::kAscii;
      else if (f == "binary_little_endian")
        h->format = Format::kLittle;
      else if (f == "binary_big_endian")
        h->format = Format::kBig;
      else
        return Status::InputError(path + ":" + std::to_string(n) + ": unknown format '" + f + "'");
      have_format = true;
    } else if (key == "comment") {
      std::string what, name;
      ls >> what;
      if (what == "TextureFile" && (ls >> std::ws, std::getline(ls, name))) h->texture = name;
    } else if (key == "element") {
      Element e;
      if (!(ls >> e.name >> e.count) || e.count < 0)
        return Status::InputError(path + ":" + std::to_string(n) + ": bad element line");
      h->elements.push_back(e);
    } else if (key == "property") {
      if (h->elements.empty())
        return Status::InputError(path + ":" + std::to_string(n) + ": property before element");
      Property p;
      std::string t;
      ls >> t;
      if (t == "list") {
        std::string ct, it;
        ls >> ct >> it >> p.name;
        p.list = true;
        if (!ParseType(ct, &p.count_type) || !ParseType(it, &p.type))
          return Status::InputError(path + ":" + std::to_string(n) + ": unknown list types");
      } else {
        ls >> p.name;
        if (!ParseType(t, &p.type))
          return Status::InputError(path + ":" + std::to_string(n) + ": unknown type '" + t + "'");
      }
      h->elements.back().props.push_back(p);
    } else if (key != "obj_info" && !key.empty()) {
      return Status::InputError(path + ":" + std::to_string(n) + ": unexpected header line");
    }
  }
  if (!have_format) return Status::InputError(path + ": no format line");
  return Status::Ok();
}

// What the body's elements give.
struct Body {
  std::vector<Eigen::RowVector3d> V;
  std::vector<Eigen::RowVector3f> C;
  std::vector<Eigen::RowVector2d> UVv;  // per vertex
  std::vector<Eigen::RowVector2d> UVc;  // per corner (triangulated)
  std::vector<Eigen::RowVector3i> F;
};

// The first of `names` that is a scalar property of `e`, or -1.
int FindProperty(const Element& e, std::initializer_list<const char*> names) {
  for (const char* nm : names)
    for (size_t k = 0; k < e.props.size(); ++k)
      if (e.props[k].name == nm && !e.props[k].list) return static_cast<int>(k);
  return -1;
}

// Reads past one property's value (a list: its count, then that many values).
void SkipProperty(const Property& p, Values* values) {
  const long long c = p.list ? static_cast<long long>(values->Read(p.count_type)) : 1;
  for (long long j = 0; j < c; ++j) values->Read(p.type);
}

// The vertex element: positions, colours when red, green and blue are all there, per-vertex
// texture coordinates when u and v are; list properties read past.
Status ReadVertices(const Element& e, Values* values, const std::string& path,
                    const MeshReadOptions& options, Body* body) {
  const int x = FindProperty(e, {"x"}), y = FindProperty(e, {"y"}), z = FindProperty(e, {"z"});
  if (x < 0 || y < 0 || z < 0) return Status::InputError(path + ": vertices lack x, y or z");
  const int r = FindProperty(e, {"red", "r", "diffuse_red"}),
            g = FindProperty(e, {"green", "g", "diffuse_green"}),
            b = FindProperty(e, {"blue", "b", "diffuse_blue"});
  const int u = FindProperty(e, {"u", "s", "texture_u"}),
            v = FindProperty(e, {"v", "t", "texture_v"});
  std::vector<double> vals(e.props.size());
  for (long long i = 0; i < e.count; ++i) {
    for (size_t k = 0; k < e.props.size(); ++k) {
      const Property& p = e.props[k];
      if (p.list)
        SkipProperty(p, values);
      else
        vals[k] = values->Read(p.type);
    }
    body->V.emplace_back(vals[x], vals[y], vals[z]);
    CheckMeshSize(path, body->V.size(), body->F.size(), options);
    if (r >= 0 && g >= 0 && b >= 0) {
      const float s = IsInteger(e.props[r].type) ? 1.f / 255 : 1.f;
      body->C.emplace_back(s * vals[r], s * vals[g], s * vals[b]);
    }
    if (u >= 0 && v >= 0) body->UVv.emplace_back(vals[u], vals[v]);
  }
  return Status::Ok();
}

// The face element: the vertex_indices (or vertex_index) list fanned into triangles, with the
// per-corner texcoord list when it has two values per corner.
Status ReadFaces(const Element& e, Values* values, const std::string& path,
                 const MeshReadOptions& options, Body* body) {
  int idx = -1, tex = -1;
  for (size_t k = 0; k < e.props.size(); ++k) {
    if (e.props[k].list &&
        (e.props[k].name == "vertex_indices" || e.props[k].name == "vertex_index"))
      idx = static_cast<int>(k);
    if (e.props[k].list && e.props[k].name == "texcoord") tex = static_cast<int>(k);
  }
  if (idx < 0) return Status::InputError(path + ": faces lack vertex_indices");
  for (long long i = 0; i < e.count; ++i) {
    std::vector<int> poly;
    std::vector<double> tc;
    for (size_t k = 0; k < e.props.size(); ++k) {
      const Property& p = e.props[k];
      const long long c = p.list ? static_cast<long long>(values->Read(p.count_type)) : 1;
      if (c < 0 || c > 1000000)
        return Status::InputError(path + ": face " + std::to_string(i) + ": bad list size");
      for (long long j = 0; j < c; ++j) {
        const double val = values->Read(p.type);
        if (static_cast<int>(k) == idx) poly.push_back(static_cast<int>(val));
        if (static_cast<int>(k) == tex) tc.push_back(val);
      }
    }
    for (int vi : poly) {
      if (vi < 0 || vi >= static_cast<int>(body->V.size()))
        return Status::InputError(path + ": face " + std::to_string(i) + ": vertex index " +
                                  std::to_string(vi) + " out of range (" +
                                  std::to_string(body->V.size()) + " vertices)");
    }
    if (poly.size() < 3) continue;
    // A fan: scan faces are triangles or small convex polygons.
    for (size_t j = 1; j + 1 < poly.size(); ++j) {
      body->F.emplace_back(poly[0], poly[j], poly[j + 1]);
      CheckMeshSize(path, body->V.size(), body->F.size(), options);
      if (tc.size() == 2 * poly.size()) {
        for (size_t c : {size_t{0}, j, j + 1}) body->UVc.emplace_back(tc[2 * c], tc[2 * c + 1]);
      }
    }
  }
  return Status::Ok();
}

// Any other element: read past.
void SkipElement(const Element& e, Values* values) {
  for (long long i = 0; i < e.count; ++i)
    for (const Property& p : e.props) SkipProperty(p, values);
}

// The mesh of what the body gave: texture coordinates per corner when every triangle has them,
// else per vertex when every vertex has them.
Mesh BodyMesh(const Body& body) {
  Mesh m;
  m.V = StackRows<Eigen::MatrixXd>(body.V);
  m.F = StackRows<Eigen::MatrixXi>(body.F);
  if (!body.C.empty()) m.C = StackRows<Eigen::MatrixXf>(body.C);
  if (body.UVc.size() == 3 * body.F.size() && !body.F.empty()) {
    m.UV = StackRows<Eigen::MatrixXd>(body.UVc);
    m.FUV.resize(body.F.size(), 3);
    for (int f = 0; f < m.FUV.rows(); ++f) m.FUV.row(f) << 3 * f, 3 * f + 1, 3 * f + 2;
  } else if (body.UVv.size() == body.V.size()) {
    m.UV = StackRows<Eigen::MatrixXd>(body.UVv);
    m.FUV = m.F;
  }
  return m;
}

}  // namespace

Status ReadPly(const std::string& path, Mesh* mesh, const MeshReadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::InputError(path + ": no such file");
  Header header;
  if (Status s = ReadHeader(in, path, &header); !s.ok()) return s;

  Body body;
  Values values(in, header.format, path);
  try {
    for (const Element& e : header.elements) {
      Status s;
      if (e.name == "vertex")
        s = ReadVertices(e, &values, path, options, &body);
      else if (e.name == "face")
        s = ReadFaces(e, &values, path, options, &body);
      else
        SkipElement(e, &values);
      if (!s.ok()) return s;
    }
  } catch (const StatusError& e) {
    return e.status;
  }
  if (body.V.empty()) return Status::InputError(path + ": no vertices");
  Mesh m = BodyMesh(body);
  Material mat;
  mat.name = "material0";
  if (!header.texture.empty() && m.UV.rows() > 0) {
    TextureCache cache;
    try {
      LoadTextureInto(path, header.texture, options, &cache, &mat);
    } catch (const StatusError& e) {
      return e.status;
    }
  }
  m.materials.push_back(mat);
  m.parts.push_back(Part{"shape1", 0});
  m.face_part = Eigen::VectorXi::Zero(m.F.rows());
  Status s = ValidateMesh(m, path);
  if (!s.ok()) return s;
  *mesh = std::move(m);
  return Status::Ok();
}

}  // namespace headclone
