#include "fapkit/converters/gltf.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/base/image_header.h"

// stb's PNG writer for the head's atlas, compiled into this file only.
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

namespace fs = std::filesystem;

namespace fapkit {

std::vector<int> reduce_keyframes(const std::vector<std::vector<float>>& w, double tol) {
  std::vector<int> keep;
  const int n = static_cast<int>(w.size());
  if (n == 0) return keep;
  keep.push_back(0);
  int anchor = 0;
  for (int k = 2; k < n; ++k) {
    // Can the segment anchor → k stand in for every frame between?
    bool ok = true;
    for (int j = anchor + 1; j < k && ok; ++j) {
      const double t = static_cast<double>(j - anchor) / (k - anchor);
      for (std::size_t c = 0; c < w[j].size() && ok; ++c)
        ok = std::abs((1 - t) * w[anchor][c] + t * w[k][c] - w[j][c]) <= tol;
    }
    if (!ok) {
      keep.push_back(k - 1);
      anchor = k - 1;
    }
  }
  if (n > 1) keep.push_back(n - 1);
  return keep;
}

namespace {

// Appends bytes to the one buffer, 4-byte aligned, and returns a new buffer view.
int add_view(tinygltf::Model& g, const void* data, std::size_t bytes, int target = 0) {
  auto& buf = g.buffers[0].data;
  while (buf.size() % 4) buf.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = buf.size();
  v.byteLength = bytes;
  if (target) v.target = target;
  const auto* p = static_cast<const unsigned char*>(data);
  buf.insert(buf.end(), p, p + bytes);
  g.bufferViews.push_back(v);
  return static_cast<int>(g.bufferViews.size() - 1);
}

int add_accessor(tinygltf::Model& g, int view, int component, int type, std::size_t count,
                 std::vector<double> min = {}, std::vector<double> max = {}) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.componentType = component;
  a.type = type;
  a.count = count;
  a.minValues = std::move(min);
  a.maxValues = std::move(max);
  g.accessors.push_back(a);
  return static_cast<int>(g.accessors.size() - 1);
}

void bounds(const std::vector<float>& xyz, std::vector<double>& lo, std::vector<double>& hi) {
  lo.assign(3, std::numeric_limits<double>::infinity());
  hi.assign(3, -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], static_cast<double>(xyz[i]));
    hi[i % 3] = std::max(hi[i % 3], static_cast<double>(xyz[i]));
  }
  if (xyz.empty()) lo.assign(3, 0), hi.assign(3, 0);
}

// A float array as a buffer view and its accessor.
// Every float array of the file passes here (add_floats, a sparse target's values).
void require_finite(const std::vector<float>& v) {
  if (!std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); }))
    throw Error("the glTF would hold a number that is not finite (a degenerate mesh or timing?)");
}

int add_floats(tinygltf::Model& g, const std::vector<float>& v, int type, std::size_t count,
               std::vector<double> min = {}, std::vector<double> max = {}, int target = 0) {
  require_finite(v);
  return add_accessor(g, add_view(g, v.data(), v.size() * 4, target), TINYGLTF_COMPONENT_TYPE_FLOAT,
                      type, count, std::move(min), std::move(max));
}

// The indices of the triangles that take the photo (`photo`) or the others.
int add_indices(tinygltf::Model& g, const MorphAnimation& a, bool photo) {
  std::vector<std::uint32_t> idx;
  std::uint32_t top = 0;
  for (std::size_t t = 0; t < a.triangles.size(); ++t) {
    if (!a.photo_triangles.empty() && a.photo_triangles[t] != photo) continue;
    for (int v : a.triangles[t]) {
      idx.push_back(static_cast<std::uint32_t>(v));
      top = std::max(top, idx.back());
    }
  }
  if (idx.empty()) return -1;
  return add_accessor(
      g, add_view(g, idx.data(), idx.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
      TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, idx.size(),
      {static_cast<double>(*std::min_element(idx.begin(), idx.end()))}, {static_cast<double>(top)});
}

// The base mesh: positions relative to the pivot (the pivot node carries it back) in
// metres, smooth normals, UVs, triangles.
tinygltf::Primitive base_mesh(tinygltf::Model& g, const MorphAnimation& a, double k) {
  const int n = static_cast<int>(a.neutral.rows());
  std::vector<float> pos(3 * n), nrm(3 * n);
  const Vertices normals = vertex_normals(a.neutral, a.triangles);
  for (int v = 0; v < n; ++v)
    for (int c = 0; c < 3; ++c) {
      pos[3 * v + c] = static_cast<float>(k * (a.neutral(v, c) - a.pivot[c]));
      nrm[3 * v + c] = static_cast<float>(normals(v, c));
    }
  std::vector<double> lo, hi;
  bounds(pos, lo, hi);
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] =
      add_floats(g, pos, TINYGLTF_TYPE_VEC3, n, lo, hi, TINYGLTF_TARGET_ARRAY_BUFFER);
  prim.attributes["NORMAL"] =
      add_floats(g, nrm, TINYGLTF_TYPE_VEC3, n, {}, {}, TINYGLTF_TARGET_ARRAY_BUFFER);
  if (static_cast<int>(a.uv_top_down.size()) == n) {
    std::vector<float> uv;
    for (const auto& t : a.uv_top_down)
      uv.push_back(static_cast<float>(t.x())), uv.push_back(static_cast<float>(t.y()));
    prim.attributes["TEXCOORD_0"] =
        add_floats(g, uv, TINYGLTF_TYPE_VEC2, n, {}, {}, TINYGLTF_TARGET_ARRAY_BUFFER);
  }
  if (static_cast<int>(a.colours.size()) == n) {
    std::vector<float> rgb;
    for (const auto& c : a.colours) rgb.insert(rgb.end(), c.begin(), c.end());
    prim.attributes["COLOR_0"] =
        add_floats(g, rgb, TINYGLTF_TYPE_VEC3, n, {}, {}, TINYGLTF_TARGET_ARRAY_BUFFER);
  }
  prim.indices = add_indices(g, a, true);
  return prim;
}

// One morph target's POSITION accessor: dense or sparse, whichever is smaller.
int morph_target(tinygltf::Model& g, const Vertices& t, double k, int& sparse_targets) {
  const int n = static_cast<int>(t.rows());
  std::vector<std::uint32_t> which;
  std::vector<float> values, dense(3 * n);
  for (int v = 0; v < n; ++v) {
    const Eigen::Vector3d d = k * t.row(v).transpose();
    for (int c = 0; c < 3; ++c) dense[3 * v + c] = static_cast<float>(d[c]);
    if (d.norm() > 1e-9) {
      which.push_back(static_cast<std::uint32_t>(v));
      for (int c = 0; c < 3; ++c) values.push_back(static_cast<float>(d[c]));
    }
  }
  std::vector<double> lo, hi;
  bounds(dense, lo, hi);
  constexpr std::size_t kSparseBytesPerVertex = 16, kDenseBytesPerVertex = 12;
  if (which.empty() || which.size() * kSparseBytesPerVertex >= n * kDenseBytesPerVertex)
    return add_floats(g, dense, TINYGLTF_TYPE_VEC3, n, lo, hi, TINYGLTF_TARGET_ARRAY_BUFFER);
  tinygltf::Accessor acc;
  acc.bufferView = -1;
  acc.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  acc.type = TINYGLTF_TYPE_VEC3;
  acc.count = static_cast<std::size_t>(n);
  acc.minValues = lo;
  acc.maxValues = hi;
  acc.sparse.isSparse = true;
  acc.sparse.count = static_cast<int>(which.size());
  acc.sparse.indices.bufferView = add_view(g, which.data(), which.size() * 4);
  acc.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  acc.sparse.indices.byteOffset = 0;  // tinygltf 2.7 leaves these uninitialised
  acc.sparse.values.byteOffset = 0;
  require_finite(values);
  acc.sparse.values.bufferView = add_view(g, values.data(), values.size() * 4);
  g.accessors.push_back(acc);
  ++sparse_targets;
  return static_cast<int>(g.accessors.size() - 1);
}

// The material: the photo (PNG or JPEG bytes, embedded as they are), the head's atlas
// (encoded as PNG), or skin.
tinygltf::Material material(tinygltf::Model& g, const std::string& texture, bool has_uvs,
                            const MorphAnimation& a) {
  tinygltf::Material mat;
  mat.name = "skin";
  mat.doubleSided = true;
  mat.pbrMetallicRoughness.metallicFactor = 0;
  mat.pbrMetallicRoughness.roughnessFactor = 0.8;
  std::string bytes;
  if (texture.empty() && a.atlas_px > 0 && has_uvs) {
    stbi_write_png_to_func(
        [](void* out, void* data, int size) {
          static_cast<std::string*>(out)->append(static_cast<const char*>(data),
                                                 static_cast<std::size_t>(size));
        },
        &bytes, a.atlas_px, a.atlas_px, 3, a.atlas_rgb.data(), a.atlas_px * 3);
  } else if (texture.empty()) {
    mat.pbrMetallicRoughness.baseColorFactor = {0.88, 0.70, 0.58, 1.0};
    return mat;
  }
  if (!has_uvs) throw Error("a texture needs UVs, and the mesh has none");
  if (!texture.empty()) {
    bytes = read_file(texture);
    check_image_file(bytes, texture);  // a glTF viewer decodes it: whole, and within limits
  }
  tinygltf::Image img;
  if (bytes.size() > 8 && std::memcmp(bytes.data(), "\x89PNG", 4) == 0)
    img.mimeType = "image/png";
  else if (bytes.size() > 3 && static_cast<unsigned char>(bytes[0]) == 0xFF &&
           static_cast<unsigned char>(bytes[1]) == 0xD8)
    img.mimeType = "image/jpeg";
  else
    throw Error("texture must be a PNG or JPEG file", texture);
  img.name = texture.empty() ? "skin atlas" : fs::path(texture).filename().string();
  img.bufferView = add_view(g, bytes.data(), bytes.size());
  g.images.push_back(img);
  tinygltf::Sampler s;
  s.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
  s.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
  s.wrapS = s.wrapT = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
  g.samplers.push_back(s);
  tinygltf::Texture tex;
  tex.source = 0;
  tex.sampler = 0;
  g.textures.push_back(tex);
  mat.pbrMetallicRoughness.baseColorTexture.index = 0;
  return mat;
}

constexpr int kHeadNode = 0, kFaceNode = 1;

// Nodes: the pivot (at FDP 7.1, carries the head's rotation) → the face mesh → FDP points.
void add_nodes(tinygltf::Model& g, const MorphAnimation& a, double k) {
  tinygltf::Node pivot, face;
  pivot.name = "head";
  pivot.translation = {k * a.pivot.x(), k * a.pivot.y(), k * a.pivot.z()};
  face.name = a.name;
  face.mesh = 0;
  g.nodes.push_back(pivot);
  g.nodes.push_back(face);
  g.nodes[kHeadNode].children.push_back(kFaceNode);
  for (const auto& [name, p] : a.points) {
    tinygltf::Node pt;
    pt.name = "FDP " + name;
    pt.translation = {k * (p.x() - a.pivot.x()), k * (p.y() - a.pivot.y()),
                      k * (p.z() - a.pivot.z())};
    g.nodes.push_back(pt);
    g.nodes[kFaceNode].children.push_back(static_cast<int>(g.nodes.size() - 1));
  }
  tinygltf::Scene scene;
  scene.name = "fapkit";
  scene.nodes.push_back(kHeadNode);
  g.scenes.push_back(scene);
  g.defaultScene = 0;
}

// A linear sampler over `times` (seconds) driving `path` of `node`.
void add_channel(tinygltf::Model& g, tinygltf::Animation& anim, const std::vector<float>& times,
                 const std::vector<float>& values, int type, std::size_t count, int node,
                 const std::string& path) {
  tinygltf::AnimationSampler s;
  s.input =
      add_floats(g, times, TINYGLTF_TYPE_SCALAR, times.size(), {times.front()}, {times.back()});
  s.output = add_floats(g, values, type, count);
  s.interpolation = "LINEAR";
  anim.samplers.push_back(s);
  tinygltf::AnimationChannel c;
  c.sampler = static_cast<int>(anim.samplers.size() - 1);
  c.target_node = node;
  c.target_path = path;
  anim.channels.push_back(c);
}

// The animation: weights on the face when there are morph targets, the head's rotation
// when the stream turns it (a stream of FAPs 48–50 alone has only that).
void add_animation(tinygltf::Model& g, const MorphAnimation& a, const GltfOptions& o,
                   GltfSummary& summary) {
  const bool morphs = !a.weights.empty() && !a.targets.empty();
  if (!morphs && a.rotations.empty()) return;
  tinygltf::Animation anim;
  anim.name = a.name + " expression";
  if (morphs) {
    std::vector<int> keys;
    if (o.bake) {
      for (int f = 0; f < static_cast<int>(a.weights.size()); ++f) keys.push_back(f);
    } else {
      keys = reduce_keyframes(a.weights, o.tolerance);
    }
    summary.keyframes = static_cast<int>(keys.size());
    std::vector<float> times, w;
    for (int f : keys) {
      times.push_back(static_cast<float>(f / a.fps));
      w.insert(w.end(), a.weights[f].begin(), a.weights[f].end());
    }
    add_channel(g, anim, times, w, TINYGLTF_TYPE_SCALAR, w.size(), kFaceNode, "weights");
  }
  if (!a.rotations.empty()) {
    std::vector<float> times, q;
    for (std::size_t f = 0; f < a.rotations.size(); ++f) {
      times.push_back(static_cast<float>(static_cast<double>(f) / a.fps));
      const Eigen::Quaterniond& r = a.rotations[f];
      q.insert(q.end(), {static_cast<float>(r.x()), static_cast<float>(r.y()),
                         static_cast<float>(r.z()), static_cast<float>(r.w())});
    }
    add_channel(g, anim, times, q, TINYGLTF_TYPE_VEC4, a.rotations.size(), kHeadNode, "rotation");
  }
  g.animations.push_back(anim);
}

}  // namespace

GltfSummary write_gltf(const fs::path& path, const MorphAnimation& a, const GltfOptions& o) {
  const std::string ext = path.extension().string();
  if (ext != ".glb" && ext != ".gltf")
    throw Error("unknown glTF file type '" + ext + "' (expected .glb or .gltf)", path.string());
  if (a.neutral.rows() == 0) throw Error("nothing to export: the mesh has no vertices");
  const double k = o.metres_per_es0 / (a.units_per_es0 > 0 ? a.units_per_es0 : 1);
  tinygltf::Model g;
  g.asset.version = "2.0";
  g.asset.generator = "fapkit 0.1.0";
  g.buffers.resize(1);
  g.buffers[0].name = "fapkit";
  GltfSummary summary;
  tinygltf::Primitive prim = base_mesh(g, a, k);
  for (const Vertices& t : a.targets)
    prim.targets.push_back({{"POSITION", morph_target(g, t, k, summary.sparse_targets)}});
  g.materials.push_back(material(g, o.texture, prim.attributes.count("TEXCOORD_0") > 0, a));
  prim.material = 0;
  tinygltf::Mesh mesh;
  mesh.name = a.name;
  mesh.primitives.push_back(prim);
  // The head's parts that do not take the photo: the same vertices, their own triangles
  // and a material coloured by COLOR_0.
  if (!o.texture.empty() && !a.photo_triangles.empty()) {
    tinygltf::Primitive rest = prim;
    rest.indices = add_indices(g, a, false);
    if (rest.indices >= 0) {
      tinygltf::Material plain = material(g, "", false, MorphAnimation{});
      plain.name = "mouth";
      plain.pbrMetallicRoughness.baseColorFactor = {1, 1, 1, 1};
      g.materials.push_back(plain);
      rest.material = 1;
      mesh.primitives.push_back(rest);
    }
  }
  if (!a.targets.empty()) {
    mesh.weights.assign(a.targets.size(), 0.0);
    tinygltf::Value::Array names;
    for (const auto& t : a.target_names) names.emplace_back(t);
    tinygltf::Value::Object extras;
    extras["targetNames"] = tinygltf::Value(names);
    mesh.extras = tinygltf::Value(extras);
  }
  g.meshes.push_back(mesh);
  add_nodes(g, a, k);
  summary.frames = static_cast<int>(a.weights.size());
  add_animation(g, a, o, summary);

  std::ostringstream bytes;
  if (!tinygltf::TinyGLTF().WriteGltfSceneToStream(&g, bytes, ext == ".gltf", ext == ".glb"))
    throw Failure("cannot serialise the glTF", path.string());
  write_file_atomic(path, bytes.view());
  summary.vertices = static_cast<int>(a.neutral.rows());
  summary.triangles = static_cast<int>(a.triangles.size());
  summary.targets = static_cast<int>(a.targets.size());
  summary.bytes = bytes.view().size();
  return summary;
}

}  // namespace fapkit
