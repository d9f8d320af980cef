#!/usr/bin/env python3
"""Writes the seed corpus fuzz/corpus/<harness>/ (small hand-made inputs, no outside files). The
mesh seeds name the texture "tex.png" that every harness process writes beside its input.

Usage: python3 fuzz/make_corpus.py     (rewrites fuzz/corpus; commit the result)
"""
import json
import os
import struct
import zlib

ROOT = os.path.dirname(os.path.abspath(__file__))
CORPUS = os.path.join(ROOT, "corpus")
GENERIC = os.path.join(ROOT, "..", "generic_models")


def put(harness, name, data):
    d = os.path.join(CORPUS, harness)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


# --- VRML97 / Inventor ----------------------------------------------------------------------
put("vrml", "tri.wrl", """#VRML V2.0 utf8
# one textured triangle
Shape {
  appearance Appearance {
    material Material { diffuseColor 0.8 0.6 0.5 }
    texture ImageTexture { url "tex.png" }
  }
  geometry IndexedFaceSet {
    coord Coordinate { point [ 0 0 0, 1 0 0, 0 1 0 ] }
    texCoord TextureCoordinate { point [ 0 0, 1 0, 0 1 ] }
    coordIndex [ 0, 1, 2, -1 ]
    texCoordIndex [ 0, 1, 2, -1 ]
  }
}
""")
put("vrml", "transform_def_use.wrl", """#VRML V2.0 utf8
DEF Head Transform {
  translation 0 10 0
  rotation 0 1 0 1.57
  scale 2 2 2
  children [
    DEF Skin Shape {
      appearance Appearance { material Material { diffuseColor 1 0 0 } }
      geometry IndexedFaceSet {
        coord DEF C Coordinate { point [ 0 0 0, 1 0 0, 1 1 0, 0 1 0, 0.5 0.5 1 ] }
        coordIndex [ 0 1 2 3 -1, 0 1 4 -1, 1 2 4 -1, 2 3 4 -1 3 0 4 ]
        solid FALSE
      }
    }
    Group { children [ USE Skin ] }
    Shape { geometry PointSet { coord USE C } }
  ]
}
Transform { translation 5 0 0 children USE Head }
""")
put("vrml", "quad.iv", """#Inventor V2.1 ascii
Separator {
  Material { diffuseColor 0.2 0.4 0.6 }
  Texture2 { filename "tex.png" }
  Coordinate3 { point [ 0 0 0, 1 0 0, 1 1 0, 0 1 0 ] }
  TextureCoordinate2 { point [ 0 0, 1 0, 1 1, 0 1 ] }
  Transform { translation 1 2 3 scaleFactor 1 1 1 }
  IndexedFaceSet { coordIndex [ 0, 1, 2, 3, -1 ] textureCoordIndex [ 0, 1, 2, 3, -1 ] }
}
""")
put("vrml", "groups.iv", """#Inventor V2.1 ascii
Separator {
  DEF Part Separator {
    Coordinate3 { point [ 0 0 0, 1 0 0, 0 1 0, 0 0 1 ] }
    IndexedFaceSet { coordIndex [ 0, 1, 2, -1, 0, 2, 3, -1, 0, 3, 1, -1 ] }
  }
  Translation { translation 2 0 0 }
  USE Part
  Group { Scale { scaleFactor 2 2 2 } USE Part }
}
""")

# --- OBJ (+ MTL after a "#--mtl--" line) ------------------------------------------------------
cube = ["# a textured cube", "mtllib in.mtl", "o cube"]
cube += ["v %g %g %g" % (x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
cube += ["vt 0 0", "vt 1 0", "vt 1 1", "vt 0 1", "vn 0 0 1", "vn 0 0 -1"]
cube += ["g front", "usemtl skin", "f 1/1/1 2/2/1 4/3/1 3/4/1", "f 5/1/2 6/2/2 8/3/2 7/4/2",
         "g back", "usemtl hair", "f 1//1 5//1 6//1", "f -1 -2 -3", "f 1/1 3/2 7/3 5/4", "s off"]
put("obj", "cube_mtl.obj", "\n".join(cube) + "\n#--mtl--\n" +
    "newmtl skin\nKd 0.8 0.6 0.5\nmap_Kd tex.png\n\nnewmtl hair\nKd 0.1 0.1 0.1\n")
put("obj", "tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
put("obj", "ngon_groups.obj",
    "o a\nv 0 0 0 1\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\nf 1 2 3 4 5\n"
    "g b c\nvt 0.5 0.5\nf 1/1 2/1 3/1\nl 1 2\np 3\n")

# --- PLY ------------------------------------------------------------------------------------
ply_verts = [(0, 0, 0, 0, 0, 1, 0, 0, 255, 0, 0), (1, 0, 0, 0, 0, 1, 1, 0, 0, 255, 0),
             (0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 255), (1, 1, 0, 0, 0, 1, 1, 1, 9, 9, 9)]
ply_faces = [(0, 1, 2), (1, 3, 2)]
ply_header = ("ply\nformat %s 1.0\ncomment TextureFile tex.png\nelement vertex 4\n"
              "property float x\nproperty float y\nproperty float z\n"
              "property float nx\nproperty float ny\nproperty float nz\n"
              "property float s\nproperty float t\n"
              "property uchar red\nproperty uchar green\nproperty uchar blue\n"
              "element face 2\nproperty list uchar int vertex_indices\nend_header\n")
put("ply", "ascii.ply", ply_header % "ascii" +
    "".join(" ".join(str(v) for v in row) + "\n" for row in ply_verts) +
    "".join("3 %d %d %d\n" % f for f in ply_faces))
for fmt, e in (("binary_little_endian", "<"), ("binary_big_endian", ">")):
    body = b"".join(struct.pack(e + "8f3B", *row) for row in ply_verts)
    body += b"".join(struct.pack(e + "B3i", 3, *f) for f in ply_faces)
    put("ply", fmt + ".ply", (ply_header % fmt).encode() + body)
put("ply", "points_double.ply",
    "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
    "property double z\nelement face 0\nproperty list uint8 uint32 vertex_index\nend_header\n"
    "0 0 0\n1 2 3\n")


# --- images ---------------------------------------------------------------------------------
def png(width, height, color_type, bit_depth, rows):
    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff))
    raw = b"".join(b"\0" + r for r in rows)
    return (b"\x89PNG\r\n\x1a\n" +
            chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, bit_depth, color_type, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def flat_jpeg(width, height, ncomp, levels):
    """A baseline JPEG of flat 8x8 blocks (DC only), components sampled 1x1."""
    # Standard luminance DC and AC tables (ITU T.81 K.3); only DC categories and EOB are used.
    dc_bits = [0, 1, 5, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0]
    dc_vals = list(range(12))
    ac_bits = [0, 2, 1, 3, 3, 2, 4, 3, 5, 5, 4, 4, 0, 0, 1, 0x7d]
    ac_vals = bytes.fromhex(
        "01020300041105122131410613516107227114328191a1082342b1c11552d1f02433627282090a161718191a"
        "25262728292a3435363738393a434445464748494a535455565758595a636465666768696a73747576777879"
        "7a838485868788898a92939495969798999aa2a3a4a5a6a7a8a9aab2b3b4b5b6b7b8b9bac2c3c4c5c6c7c8c9"
        "cad2d3d4d5d6d7d8d9dae1e2e3e4e5e6e7e8e9eaf1f2f3f4f5f6f7f8f9fa")
    codes, code = {}, 0
    k = 0
    for length, n in enumerate(dc_bits, 1):
        for _ in range(n):
            codes[dc_vals[k]] = (code, length)
            code += 1
            k += 1
        code <<= 1
    seg = lambda m, d: b"\xff" + bytes([m]) + struct.pack(">H", len(d) + 2) + d
    out = b"\xff\xd8" + seg(0xE0, b"JFIF\0\x01\x01\0\0\x01\0\x01\0\0")
    out += seg(0xDB, b"\0" + bytes([1] * 64))
    out += seg(0xC0, struct.pack(">BHHB", 8, height, width, ncomp) +
               b"".join(bytes([i + 1, 0x11, 0]) for i in range(ncomp)))
    out += seg(0xC4, b"\x00" + bytes(dc_bits) + bytes(dc_vals))
    out += seg(0xC4, b"\x10" + bytes(ac_bits) + ac_vals)
    out += seg(0xDA, bytes([ncomp]) + b"".join(bytes([i + 1, 0]) for i in range(ncomp)) +
               b"\x00\x3f\x00")
    bits, pred = [], [0] * ncomp
    for b in range((width + 7) // 8 * ((height + 7) // 8)):
        for c in range(ncomp):
            dc = levels[(b + c) % len(levels)] * 8 - 1024  # level 0..255, quantizer 1
            diff, pred[c] = dc - pred[c], dc
            cat = abs(diff).bit_length()
            code, length = codes[cat]
            bits += [(code >> (length - 1 - i)) & 1 for i in range(length)]
            v = diff if diff >= 0 else diff + (1 << cat) - 1
            bits += [(v >> (cat - 1 - i)) & 1 for i in range(cat)]
            bits += [1, 0, 1, 0]  # EOB in the standard AC table
    bits += [1] * (-len(bits) % 8)
    data = bytearray()
    for i in range(0, len(bits), 8):
        byte = int("".join(map(str, bits[i:i + 8])), 2)
        data.append(byte)
        if byte == 0xFF:
            data.append(0)
    return out + bytes(data) + b"\xff\xd9"


put("image", "rgb_4x3.png", png(4, 3, 2, 8, [bytes(range(y * 12, y * 12 + 12)) for y in range(3)]))
put("image", "grey_alpha16_2x2.png", png(2, 2, 4, 16, [b"\x00\x10\xff\xff\x80\x00\x7f\xff"] * 2))
put("image", "palette_2x1.png", png(2, 1, 0, 1, [b"\x80"]))
put("image", "grey_16x8.jpg", flat_jpeg(16, 8, 1, [20, 200]))
put("image", "ycc_8x8.jpg", flat_jpeg(8, 8, 3, [128, 90, 170]))


# --- glb ------------------------------------------------------------------------------------
def glb(gltf, binary):
    binary += b"\0" * (-len(binary) % 4)
    js = json.dumps(gltf, separators=(",", ":")).encode()
    js += b" " * (-len(js) % 4)
    total = 12 + 8 + len(js) + 8 + len(binary)
    return (struct.pack("<4sII", b"glTF", 2, total) + struct.pack("<I4s", len(js), b"JSON") + js +
            struct.pack("<I4s", len(binary), b"BIN\0") + binary)


positions = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
normals = struct.pack("<9f", 0, 0, 1, 0, 0, 1, 0, 0, 1)
uvs = struct.pack("<6f", 0, 0, 1, 0, 0, 1)
indices = struct.pack("<3H", 0, 1, 2) + b"\0\0"
morph = struct.pack("<9f", 0, 0, 0.1, 0, 0, 0.1, 0, 0, 0.1)
times = struct.pack("<2f", 0, 1)
weights = struct.pack("<2f", 0, 1)
image = png(2, 2, 2, 8, [b"\xff\0\0\0\xff\0", b"\0\0\xff\xff\xff\xff"])
image += b"\0" * (-len(image) % 4)
parts = [positions, normals, uvs, indices, morph, times, weights, image]
offsets, binary = [], b""
for p in parts:
    offsets.append(len(binary))
    binary += p
views = [{"buffer": 0, "byteOffset": o, "byteLength": len(p)} for o, p in zip(offsets, parts)]
views[3]["byteLength"] = 6
accessors = [
    {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0],
     "max": [1, 1, 0]},
    {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"},
    {"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC2"},
    {"bufferView": 3, "componentType": 5123, "count": 3, "type": "SCALAR"},
    {"bufferView": 4, "componentType": 5126, "count": 3, "type": "VEC3"},
    {"bufferView": 5, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
    {"bufferView": 6, "componentType": 5126, "count": 2, "type": "SCALAR"},
]
full = {
    "asset": {"version": "2.0", "generator": "headclone fuzz seed"},
    "scene": 0,
    "scenes": [{"nodes": [0]}],
    "nodes": [{"name": "head", "children": [1], "translation": [0, 1, 0]},
              {"name": "skin", "mesh": 0, "rotation": [0, 0, 0, 1], "scale": [2, 2, 2]}],
    "meshes": [{"name": "skin", "weights": [0], "extras": {"targetNames": ["open_jaw"]},
                "primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2},
                                "indices": 3, "material": 0, "targets": [{"POSITION": 4}]}]}],
    "materials": [{"name": "skin", "pbrMetallicRoughness": {
        "baseColorFactor": [1, 0.8, 0.7, 1], "baseColorTexture": {"index": 0}}}],
    "textures": [{"source": 0, "sampler": 0}],
    "samplers": [{"magFilter": 9729, "minFilter": 9729}],
    "images": [{"bufferView": 7, "mimeType": "image/png", "name": "skin"}],
    "animations": [{"name": "jaw", "samplers": [{"input": 5, "output": 6,
                                                  "interpolation": "LINEAR"}],
                    "channels": [{"sampler": 0, "target": {"node": 1, "path": "weights"}}]}],
    "accessors": accessors,
    "bufferViews": views,
    "buffers": [{"byteLength": len(binary)}],
}
put("glb", "textured_morph.glb", glb(full, binary))
plain = {
    "asset": {"version": "2.0"},
    "nodes": [{"mesh": 0, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}],
    "scenes": [{"nodes": [0]}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": 4}]}],
    "accessors": [accessors[0]],
    "bufferViews": [views[0]],
    "buffers": [{"byteLength": len(positions)}],
}
put("glb", "triangle.glb", glb(plain, positions))

# --- FAP streams ----------------------------------------------------------------------------
def fap_frame(number, faps):
    """faps: {fap number (1-based): [values]}."""
    mask = ["1" if i + 1 in faps else "0" for i in range(68)]
    vals = [str(number)] + [str(v) for i in sorted(faps) for v in faps[i]]
    return " ".join(mask) + "\n" + " ".join(vals) + "\n"


put("fap", "joy.fap", "# two frames\n2.1 joy 25 2\n" +
    fap_frame(0, {2: [1, 40, 6, 20, 0, 1], 3: [300], 4: [-50]}) +
    fap_frame(1, {1: [2, 50, 3, 20], 3: [0], 19: [100], 20: [100], 31: [80], 32: [80]}))
put("fap", "spaces_in_name.fap", "2.1 a long name 30.5 1\n" + fap_frame(0, {i: [i] for i in range(3, 69)}))
put("fap", "empty_mask.fap", "\n  # comment\n2.1 x 1000 1\n" + fap_frame(7, {}))

# --- expression scripts -----------------------------------------------------------------------
put("script", "tour.txt", "# START DURATION TARGET INTENSITY [EASING]\n"
    "0.0  1.2  joy          1.0\n1.2  1.2  surprise     1.0\n2.4 1.2 sadness 0.9 ease-in-out\n"
    "4.8  0.4  viseme_aa    0.8  ease-out\n5.6  0.4  viseme_u     0.8  ease-in\n"
    "6.0  1.0  look_left    0.8  linear\n")
put("script", "mpas.txt", "0 1 open_jaw 1\n0.5 2.5 raise_cornerlip_l -0.5 # comment\n"
    "1e-3 1e2 close_upper_lid_r 1e0\n\n3 1 puff_cheek_r 0.25\n")

# --- features.json ----------------------------------------------------------------------------
names = [p["name"] for p in json.load(open(os.path.join(GENERIC, "feature_points.json")))["points"]]
points = []
for i, n in enumerate(names):
    p = {"name": n, "front": {"px": [100 + i, 200 + i % 7], "confidence": 0.9, "anchored": i % 3 == 0,
                              "source": "landmarks"}}
    if i % 2:
        p["side"] = {"px": [50.5, 200 + i % 7], "source": "operator"}
    points.append(p)
put("features", "complete.json", json.dumps({"version": 1, "points": points}, separators=(",", ":")))
put("features", "missing_points.json", json.dumps({"points": points[:3] + [{"name": "nope"}]}, indent=1))
