// Random SMPL-X-topology rigs for the rig tests (see random_rig.h).
#include "tests/rig/random_rig.h"

#include <algorithm>
#include <cstring>
#include <random>

#include "runtime/core/half.h"
#include "runtime/motion/skeleton.h"
#include "runtime/rig/smplx_layout.h"

namespace t2mx::rig::testing {
namespace {

constexpr int kJoints = motion::kNumJoints;
constexpr int kPoseFeatures = 486;

std::vector<double> widen(const std::vector<float>& values) {
  return std::vector<double>(values.begin(), values.end());
}

// `count` distinct joints, chosen at random.
std::vector<int> distinct_joints(std::mt19937& rng, int count) {
  std::vector<int> all(kJoints);
  for (int j = 0; j < kJoints; ++j) all[j] = j;
  std::shuffle(all.begin(), all.end(), rng);
  all.resize(count);
  return all;
}

}  // namespace

RandomRig make_random_rig(const RandomRigOptions& options) {
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::uniform_real_distribution<float> positive(0.1f, 1.0f);
  const int V = options.num_vertices;
  const int K = options.num_shape + options.num_expression;

  // A body-sized cloud: x, z in +-0.4 m, y in 0..1.8 m.
  std::vector<float> template_vertices(V * 3);
  for (int v = 0; v < V; ++v) {
    template_vertices[v * 3 + 0] = 0.4f * unit(rng);
    template_vertices[v * 3 + 1] = 0.9f + 0.9f * unit(rng);
    template_vertices[v * 3 + 2] = 0.4f * unit(rng);
  }
  // Shape components move every vertex; expression components only the first third, so the
  // expression basis gets a sparse support.
  std::vector<float> shapedirs(static_cast<std::size_t>(V) * 3 * K, 0.0f);
  for (int v = 0; v < V; ++v) {
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < K; ++k) {
        const bool expression = k >= options.num_shape;
        if (expression && v >= V / 3) continue;
        shapedirs[(v * 3 + c) * K + k] = (expression ? 0.01f : 0.03f) * unit(rng);
      }
    }
  }
  // Each joint averages 6 vertices; each vertex is skinned to 1..4 joints.
  std::vector<float> regressor(static_cast<std::size_t>(kJoints) * V, 0.0f);
  std::uniform_int_distribution<int> any_vertex(0, V - 1);
  for (int j = 0; j < kJoints; ++j) {
    float weights[6];
    float sum = 0.0f;
    for (float& w : weights) sum += (w = positive(rng));
    for (float w : weights) regressor[j * V + any_vertex(rng)] += w / sum;
  }
  std::vector<float> weights(static_cast<std::size_t>(V) * kJoints, 0.0f);
  std::uniform_int_distribution<int> influences(1, 4);
  for (int v = 0; v < V; ++v) {
    const std::vector<int> joints = distinct_joints(rng, influences(rng));
    std::vector<float> w(joints.size());
    float sum = 0.0f;
    for (float& x : w) sum += (x = positive(rng));
    for (std::size_t i = 0; i < joints.size(); ++i) weights[v * kJoints + joints[i]] = w[i] / sum;
  }
  // Pose correctives where a vertex is skinned to the joint (local, as SMPL-X's are).
  std::vector<float> posedirs;
  if (options.with_correctives) {
    posedirs.assign(static_cast<std::size_t>(V) * 3 * kPoseFeatures, 0.0f);
    for (int v = 0; v < V; ++v) {
      for (int j = 1; j < kJoints; ++j) {
        if (!options.dense_correctives && weights[v * kJoints + j] == 0.0f) continue;
        for (int c = 0; c < 3; ++c) {
          for (int e = 0; e < 9; ++e) {
            posedirs[(v * 3 + c) * kPoseFeatures + (j - 1) * 9 + e] = 0.02f * unit(rng);
          }
        }
      }
    }
  }

  RandomRig out;
  DenseRig& dense = out.dense;
  dense.num_vertices = V;
  dense.num_shape = options.num_shape;
  dense.num_expression = options.num_expression;
  dense.template_vertices = widen(template_vertices);
  dense.shapedirs = widen(shapedirs);
  dense.posedirs = widen(posedirs);
  dense.joint_regressor = widen(regressor);
  dense.weights = widen(weights);

  RigSource& source = out.source;
  source.name = "random_test_rig";
  source.provenance = "tests/rig/random_rig.cc";
  source.num_vertices = static_cast<std::uint32_t>(V);
  source.template_vertices = template_vertices;
  source.shape = blend_shapes_from_smplx(shapedirs.data(), V, K, 0, options.num_shape);
  source.expression =
      blend_shapes_from_smplx(shapedirs.data(), V, K, options.num_shape, options.num_expression);
  source.joint_regressor = sparse_rows_from_dense(regressor.data(), kJoints, V);
  source.skin_weights = sparse_rows_from_dense(weights.data(), V, kJoints);
  if (options.with_correctives) source.correctives = correctives_from_posedirs(posedirs.data(), V);
  source.correctives_fp16 = options.correctives_fp16;
  for (int v = 0; v + 2 < V; v += 3) {
    source.faces.insert(source.faces.end(),
                        {static_cast<std::uint32_t>(v), static_cast<std::uint32_t>(v + 1),
                         static_cast<std::uint32_t>(v + 2)});
  }
  return out;
}

void round_posedirs_to_half(DenseRig* dense) {
  for (double& value : dense->posedirs) {
    value = half_to_float(float_to_half(static_cast<float>(value)));
  }
}

AlignedBytes::AlignedBytes(const std::vector<std::uint8_t>& bytes, std::size_t shift)
    : storage_(new std::uint8_t[bytes.size() + 128 + shift]), size_(bytes.size()) {
  const auto base = reinterpret_cast<std::uintptr_t>(storage_.get());
  data_ = storage_.get() + ((64 - base % 64) % 64) + shift;
  std::memcpy(data_, bytes.data(), bytes.size());
}

LoadedRig load_rig(const RigSource& source) {
  LoadedRig loaded;
  loaded.bytes = std::make_unique<AlignedBytes>(build_rig_file(source));
  Result<Rig> rig = Rig::from_bytes(loaded.bytes->data(), loaded.bytes->size());
  if (rig.ok()) loaded.rig = std::make_unique<Rig>(std::move(rig).value());
  return loaded;
}

std::vector<float> random_full_pose(unsigned seed, float max_angle) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::vector<float> pose(kJoints * 3);
  for (float& value : pose) value = max_angle / 1.7320508f * unit(rng);
  return pose;
}

std::vector<float> random_coefficients(unsigned seed, int count, float scale) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::vector<float> values(count);
  for (float& value : values) value = scale * unit(rng);
  return values;
}

}  // namespace t2mx::rig::testing
