// .glb writing: a small JSON builder, the binary chunk with one buffer view per accessor,
// and the skeleton / skin / mesh / animation objects described in gltf.h.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "runtime/export/gltf.h"
#include "runtime/export/json_text.h"
#include "runtime/export/npy.h"
#include "runtime/motion/rotation.h"

namespace t2mx::exporter {
namespace {

constexpr int kFloat = 5126;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;

std::string json_number(double v) {
  if (v == 0.0) return "0";  // also turns -0 into 0
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.9g", v);
  return buffer;
}

template <typename T>
std::string json_array(const std::vector<T>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += ",";
    out += json_number(static_cast<double>(values[i]));
  }
  return out + "]";
}

// Collects the binary chunk and the accessor / buffer view JSON.
class BinaryBuilder {
 public:
  // Appends `bytes` bytes as a new buffer view plus an accessor over it; returns the
  // accessor index. `min_max_components` > 0 adds min/max over float data.
  int add_accessor(const void* data, std::size_t bytes, int component_type, std::size_t count,
                   const char* type, int target, int min_max_components = 0) {
    while (bin_.size() % 4 != 0) bin_.push_back(0);
    std::size_t offset = bin_.size();
    const std::uint8_t* p = static_cast<const std::uint8_t*>(data);
    bin_.insert(bin_.end(), p, p + bytes);
    std::string view = "{\"buffer\":0,\"byteOffset\":" + std::to_string(offset) +
                       ",\"byteLength\":" + std::to_string(bytes);
    if (target != 0) view += ",\"target\":" + std::to_string(target);
    views_.push_back(view + "}");
    std::string accessor = "{\"bufferView\":" + std::to_string(views_.size() - 1) +
                           ",\"componentType\":" + std::to_string(component_type) +
                           ",\"count\":" + std::to_string(count) + ",\"type\":\"" + type + "\"";
    if (min_max_components > 0 && count > 0) {
      const float* f = static_cast<const float*>(data);
      std::vector<float> lo(f, f + min_max_components), hi(lo);
      for (std::size_t i = 0; i < count; ++i) {
        for (int k = 0; k < min_max_components; ++k) {
          float v =
              f[i * static_cast<std::size_t>(min_max_components) + static_cast<std::size_t>(k)];
          lo[static_cast<std::size_t>(k)] = std::min(lo[static_cast<std::size_t>(k)], v);
          hi[static_cast<std::size_t>(k)] = std::max(hi[static_cast<std::size_t>(k)], v);
        }
      }
      accessor += ",\"min\":" + json_array(lo) + ",\"max\":" + json_array(hi);
    }
    accessors_.push_back(accessor + "}");
    return static_cast<int>(accessors_.size() - 1);
  }

  const std::vector<std::uint8_t>& bin() const { return bin_; }
  std::string views_json() const { return join(views_); }
  std::string accessors_json() const { return join(accessors_); }

 private:
  static std::string join(const std::vector<std::string>& items) {
    std::string out = "[";
    for (std::size_t i = 0; i < items.size(); ++i) out += (i > 0 ? "," : "") + items[i];
    return out + "]";
  }
  std::vector<std::uint8_t> bin_;
  std::vector<std::string> views_;
  std::vector<std::string> accessors_;
};

void put_u32(std::vector<std::uint8_t>* out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

// The validator's rules for skin influences: a joint appears once per vertex among the
// weighted slots (duplicates are merged), unused slots name joint 0, and each row sums to
// 1 as closely as float allows (renormalised in double; the largest weight absorbs the
// rounding).
void sanitise_influences(const std::vector<std::uint16_t>& joints,
                         const std::vector<float>& weights, std::vector<std::uint16_t>* out_joints,
                         std::vector<float>* out_weights) {
  out_joints->assign(joints.size(), 0);
  out_weights->assign(weights.size(), 0.0f);
  for (std::size_t v = 0; v + 4 <= weights.size(); v += 4) {
    double w[4] = {0, 0, 0, 0};
    std::uint16_t id[4] = {0, 0, 0, 0};
    int used = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      if (!(weights[v + k] > 0.0f)) continue;
      int slot = -1;
      for (int u = 0; u < used; ++u) {
        if (id[u] == joints[v + k]) slot = u;
      }
      if (slot < 0) {
        slot = used++;
        id[slot] = joints[v + k];
      }
      w[slot] += weights[v + k];
    }
    double sum = w[0] + w[1] + w[2] + w[3];
    int largest = 0;
    for (int k = 0; k < 4; ++k) {
      if (w[k] > w[largest]) largest = k;
    }
    double others = 0;
    for (int k = 0; k < 4; ++k) {
      (*out_joints)[v + static_cast<std::size_t>(k)] = k < used ? id[k] : 0;
      float value = sum > 0 ? static_cast<float>(w[k] / sum) : 0.0f;
      (*out_weights)[v + static_cast<std::size_t>(k)] = value;
      if (k != largest) others += value;
    }
    (*out_weights)[v + static_cast<std::size_t>(largest)] = static_cast<float>(1.0 - others);
  }
}

}  // namespace

std::vector<float> compute_vertex_normals(const std::vector<float>& positions,
                                          const std::vector<std::uint32_t>& indices) {
  std::size_t v = positions.size() / 3;
  std::vector<double> sum(v * 3, 0.0);
  for (std::size_t t = 0; t + 3 <= indices.size(); t += 3) {
    const std::uint32_t a = indices[t], b = indices[t + 1], c = indices[t + 2];
    if (a >= v || b >= v || c >= v) continue;
    double e1[3], e2[3];
    for (int k = 0; k < 3; ++k) {
      e1[k] = positions[b * 3 + static_cast<std::size_t>(k)] -
              positions[a * 3 + static_cast<std::size_t>(k)];
      e2[k] = positions[c * 3 + static_cast<std::size_t>(k)] -
              positions[a * 3 + static_cast<std::size_t>(k)];
    }
    double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                   e1[0] * e2[1] - e1[1] * e2[0]};
    for (std::uint32_t i : {a, b, c}) {
      for (int k = 0; k < 3; ++k) sum[i * 3 + static_cast<std::size_t>(k)] += n[k];
    }
  }
  std::vector<float> normals(v * 3);
  for (std::size_t i = 0; i < v; ++i) {
    double* n = &sum[i * 3];
    double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int k = 0; k < 3; ++k) {
      normals[i * 3 + static_cast<std::size_t>(k)] =
          len > 1e-20 ? static_cast<float>(n[k] / len) : (k == 1 ? 1.0f : 0.0f);
    }
  }
  return normals;
}

Result<std::vector<std::uint8_t>> make_glb(const ExportSkeleton& skeleton,
                                           const ExportAnimation& animation, const ExportMesh* mesh,
                                           const GltfOptions& options) {
  T2MX_RETURN_IF_ERROR(validate_skeleton(skeleton));
  T2MX_RETURN_IF_ERROR(validate_animation(skeleton, animation));
  if (mesh != nullptr) T2MX_RETURN_IF_ERROR(validate_mesh(skeleton, *mesh, animation.num_frames));
  const std::size_t joints = skeleton.names.size();
  const std::size_t frames = static_cast<std::size_t>(animation.num_frames);
  if (joints > 65535) {
    return Status::error(StatusCode::kOutOfRange, "glTF export: %zu joints do not fit 16 bits",
                         joints);
  }
  BinaryBuilder bin;
  std::string json = "{\"asset\":{\"version\":\"2.0\",\"generator\":\"t2mx\"}";
  const int mesh_node = static_cast<int>(joints);
  json += ",\"scene\":0,\"scenes\":[{\"nodes\":[0";
  if (mesh != nullptr) json += "," + std::to_string(mesh_node);
  json += "]}]";

  // Nodes: the joint tree, then the mesh node.
  json += ",\"nodes\":[";
  for (std::size_t j = 0; j < joints; ++j) {
    int parent = skeleton.parents[j];
    std::vector<float> t(3);
    for (std::size_t k = 0; k < 3; ++k) {
      t[k] = skeleton.rest_positions[j][k] -
             (parent < 0 ? 0.0f : skeleton.rest_positions[static_cast<std::size_t>(parent)][k]);
    }
    std::vector<int> children;
    for (std::size_t c = j + 1; c < joints; ++c) {
      if (skeleton.parents[c] == static_cast<int>(j)) children.push_back(static_cast<int>(c));
    }
    json += std::string(j > 0 ? "," : "") + "{\"name\":" + json_string(skeleton.names[j]) +
            ",\"translation\":" + json_array(t);
    if (!children.empty()) json += ",\"children\":" + json_array(children);
    json += "}";
  }
  if (mesh != nullptr) {
    json += ",{\"name\":" + json_string(options.mesh_name) + ",\"mesh\":0,\"skin\":0}";
  }
  json += "]";

  if (mesh != nullptr) {
    const std::size_t v = mesh->num_vertices();
    // Skin.
    std::vector<float> ibm(joints * 16, 0.0f);
    for (std::size_t j = 0; j < joints; ++j) {
      float* m = &ibm[j * 16];  // column-major
      m[0] = m[5] = m[10] = m[15] = 1.0f;
      for (std::size_t k = 0; k < 3; ++k) m[12 + k] = -skeleton.rest_positions[j][k];
    }
    int ibm_accessor = bin.add_accessor(ibm.data(), ibm.size() * 4, kFloat, joints, "MAT4", 0);
    std::vector<int> joint_nodes(joints);
    for (std::size_t j = 0; j < joints; ++j) joint_nodes[j] = static_cast<int>(j);
    json += ",\"skins\":[{\"joints\":" + json_array(joint_nodes) +
            ",\"skeleton\":0,\"inverseBindMatrices\":" + std::to_string(ibm_accessor) + "}]";

    // Mesh.
    std::vector<float> normals = mesh->normals.empty()
                                     ? compute_vertex_normals(mesh->positions, mesh->indices)
                                     : mesh->normals;
    for (std::size_t i = 0; i < v; ++i) {  // exact unit length, as the validator checks
      double len = std::sqrt(double(normals[3 * i]) * normals[3 * i] +
                             double(normals[3 * i + 1]) * normals[3 * i + 1] +
                             double(normals[3 * i + 2]) * normals[3 * i + 2]);
      for (std::size_t k = 0; k < 3; ++k) {
        normals[3 * i + k] =
            len > 1e-20 ? static_cast<float>(normals[3 * i + k] / len) : (k == 1 ? 1.0f : 0.0f);
      }
    }
    std::vector<std::uint16_t> influence_joints;
    std::vector<float> weights;
    sanitise_influences(mesh->joints, mesh->weights, &influence_joints, &weights);
    int position =
        bin.add_accessor(mesh->positions.data(), v * 12, kFloat, v, "VEC3", kArrayBuffer, 3);
    int normal = bin.add_accessor(normals.data(), v * 12, kFloat, v, "VEC3", kArrayBuffer);
    int joint_ids =
        bin.add_accessor(influence_joints.data(), v * 8, kUnsignedShort, v, "VEC4", kArrayBuffer);
    int weight = bin.add_accessor(weights.data(), v * 16, kFloat, v, "VEC4", kArrayBuffer);
    int index = bin.add_accessor(mesh->indices.data(), mesh->indices.size() * 4, kUnsignedInt,
                                 mesh->indices.size(), "SCALAR", kElementArrayBuffer);
    json += ",\"meshes\":[{\"name\":" + json_string(options.mesh_name) +
            ",\"primitives\":[{\"attributes\":{\"POSITION\":" + std::to_string(position) +
            ",\"NORMAL\":" + std::to_string(normal) + ",\"JOINTS_0\":" + std::to_string(joint_ids) +
            ",\"WEIGHTS_0\":" + std::to_string(weight) + "},\"indices\":" + std::to_string(index) +
            ",\"mode\":4";
    if (!mesh->morph_targets.empty()) {
      json += ",\"targets\":[";
      for (std::size_t t = 0; t < mesh->morph_targets.size(); ++t) {
        int delta = bin.add_accessor(mesh->morph_targets[t].deltas.data(), v * 12, kFloat, v,
                                     "VEC3", kArrayBuffer, 3);
        json += std::string(t > 0 ? "," : "") + "{\"POSITION\":" + std::to_string(delta) + "}";
      }
      json += "]";
    }
    json += "}]";
    if (!mesh->morph_targets.empty()) {
      json += ",\"weights\":" + json_array(std::vector<float>(mesh->morph_targets.size(), 0.0f));
      json += ",\"extras\":{\"targetNames\":[";
      for (std::size_t t = 0; t < mesh->morph_targets.size(); ++t) {
        json += std::string(t > 0 ? "," : "") + json_string(mesh->morph_targets[t].name);
      }
      json += "]}";
    }
    json += "}]";
  }

  // Animation.
  std::vector<float> times(frames);
  for (std::size_t f = 0; f < frames; ++f)
    times[f] = static_cast<float>(static_cast<double>(f) / animation.fps);
  int time_accessor = bin.add_accessor(times.data(), frames * 4, kFloat, frames, "SCALAR", 0, 1);
  std::string samplers, channels;
  int num_samplers = 0;
  auto add_channel = [&](int output, int node, const char* path) {
    int sampler = num_samplers++;
    samplers += std::string(samplers.empty() ? "" : ",") +
                "{\"input\":" + std::to_string(time_accessor) +
                ",\"output\":" + std::to_string(output) + ",\"interpolation\":\"LINEAR\"}";
    channels += std::string(channels.empty() ? "" : ",") +
                "{\"sampler\":" + std::to_string(sampler) +
                ",\"target\":{\"node\":" + std::to_string(node) + ",\"path\":\"" + path + "\"}}";
  };
  std::vector<float> quats(frames * 4);
  for (std::size_t j = 0; j < joints; ++j) {
    motion::Quat previous;
    for (std::size_t f = 0; f < frames; ++f) {
      motion::Quat q = motion::matrix_to_quat(&animation.local_rotations[(f * joints + j) * 9]);
      double norm =
          std::sqrt(double(q.w) * q.w + double(q.x) * q.x + double(q.y) * q.y + double(q.z) * q.z);
      q.w = static_cast<float>(q.w / norm);
      q.x = static_cast<float>(q.x / norm);
      q.y = static_cast<float>(q.y / norm);
      q.z = static_cast<float>(q.z / norm);
      if (f > 0 && q.w * previous.w + q.x * previous.x + q.y * previous.y + q.z * previous.z < 0) {
        q = motion::Quat{-q.w, -q.x, -q.y, -q.z};
      }
      previous = q;
      float* out = &quats[f * 4];
      out[0] = q.x;
      out[1] = q.y;
      out[2] = q.z;
      out[3] = q.w;
    }
    add_channel(bin.add_accessor(quats.data(), frames * 16, kFloat, frames, "VEC4", 0),
                static_cast<int>(j), "rotation");
  }
  std::vector<float> root(frames * 3);
  for (std::size_t f = 0; f < frames; ++f) {
    for (std::size_t k = 0; k < 3; ++k) {
      root[f * 3 + k] = skeleton.rest_positions[0][k] + animation.root_translations[f * 3 + k];
    }
  }
  add_channel(bin.add_accessor(root.data(), frames * 12, kFloat, frames, "VEC3", 0), 0,
              "translation");
  if (mesh != nullptr && !mesh->morph_targets.empty() && !mesh->morph_weights.empty()) {
    add_channel(bin.add_accessor(mesh->morph_weights.data(), mesh->morph_weights.size() * 4, kFloat,
                                 mesh->morph_weights.size(), "SCALAR", 0),
                mesh_node, "weights");
  }
  json += ",\"animations\":[{\"name\":" + json_string(options.animation_name) + ",\"samplers\":[" +
          samplers + "],\"channels\":[" + channels + "]}]";

  const std::vector<std::uint8_t>& data = bin.bin();
  if (data.size() > 0xFFFFFF00u) {
    return Status::error(StatusCode::kOutOfRange,
                         "glTF export: binary chunk of %zu bytes passes 4 GiB", data.size());
  }
  json += ",\"buffers\":[{\"byteLength\":" + std::to_string(data.size()) + "}]";
  json += ",\"bufferViews\":" + bin.views_json() + ",\"accessors\":" + bin.accessors_json() + "}";
  while (json.size() % 4 != 0) json += ' ';
  std::size_t bin_padded = (data.size() + 3) / 4 * 4;
  std::size_t total = 12 + 8 + json.size() + 8 + bin_padded;
  std::vector<std::uint8_t> glb;
  glb.reserve(total);
  put_u32(&glb, 0x46546C67);  // "glTF"
  put_u32(&glb, 2);
  put_u32(&glb, static_cast<std::uint32_t>(total));
  put_u32(&glb, static_cast<std::uint32_t>(json.size()));
  put_u32(&glb, 0x4E4F534A);  // "JSON"
  glb.insert(glb.end(), json.begin(), json.end());
  put_u32(&glb, static_cast<std::uint32_t>(bin_padded));
  put_u32(&glb, 0x004E4942);  // "BIN\0"
  glb.insert(glb.end(), data.begin(), data.end());
  glb.resize(total, 0);
  return glb;
}

Status write_glb_file(const char* path, const ExportSkeleton& skeleton,
                      const ExportAnimation& animation, const ExportMesh* mesh,
                      const GltfOptions& options) {
  T2MX_ASSIGN_OR_RETURN(std::vector<std::uint8_t> bytes,
                        make_glb(skeleton, animation, mesh, options));
  return write_binary_file(path, bytes);
}

}  // namespace t2mx::exporter
