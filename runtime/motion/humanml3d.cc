// HumanML3D 263 <-> joint positions and 263 -> our 260 body feature (see humanml3d.h).
// Read from HumanML3D's motion_representation / paramUtil / skeleton code (not copied).
#include "runtime/motion/humanml3d.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "runtime/motion/body_feature.h"
#include "runtime/motion/humanml3d_stream.h"
#include "runtime/motion/root_integrator.h"
#include "runtime/motion/rotation.h"

namespace t2mx::motion {
namespace {

// HumanML3D's t2m_raw_offsets: the rest direction of the bone ending at each joint.
constexpr float kRawOffsets[kHumanMl3dJoints][3] = {
    {0, 0, 0},  {1, 0, 0},  {-1, 0, 0}, {0, 1, 0},  {0, -1, 0}, {0, -1, 0}, {0, 1, 0},  {0, -1, 0},
    {0, -1, 0}, {0, 1, 0},  {0, 0, 1},  {0, 0, 1},  {0, 1, 0},  {1, 0, 0},  {-1, 0, 0}, {0, 0, 1},
    {0, -1, 0}, {0, -1, 0}, {0, -1, 0}, {0, -1, 0}, {0, -1, 0}, {0, -1, 0}};

// t2m_kinematic_chain; every chain restarts from the root rotation (as the released IK does).
constexpr int kChainLengths[5] = {5, 5, 6, 5, 5};
constexpr int kChains[5][6] = {{0, 2, 5, 8, 11, -1},
                               {0, 1, 4, 7, 10, -1},
                               {0, 3, 6, 9, 12, 15},
                               {9, 14, 17, 19, 21, -1},
                               {9, 13, 16, 18, 20, -1}};

constexpr int kLeftHip = 1, kRightHip = 2, kLeftShoulder = 16, kRightShoulder = 17;

using Joints = float[kHumanMl3dJoints][3];

float yaw_of_forward(const double f[3]) {
  return static_cast<float>(std::atan2(f[0], f[2]));
}

// forward = up x across = (across_z, 0, -across_x).
void forward_from_across(const double across[3], double forward[3]) {
  forward[0] = across[2];
  forward[1] = 0.0;
  forward[2] = -across[0];
}

void across_of(const Joints& p, bool released, double out[3]) {
  const int a = released ? kLeftHip : kRightHip;
  const int b = released ? kRightHip : kLeftHip;
  for (int i = 0; i < 3; ++i) {
    out[i] = (double(p[a][i]) - p[b][i]) + (double(p[kRightShoulder][i]) - p[kLeftShoulder][i]);
  }
  const double n = std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2]);
  if (n > 1e-12) {
    for (int i = 0; i < 3; ++i) out[i] /= n;
  }
}

// scipy.ndimage.gaussian_filter1d(x, sigma, mode='nearest', truncate=4.0) along frames.
void gaussian_filter_nearest(std::vector<double>* values, int count, int stride, double sigma) {
  const int radius = static_cast<int>(4.0 * sigma + 0.5);
  std::vector<double> weights(2 * radius + 1);
  double sum = 0.0;
  for (int k = -radius; k <= radius; ++k) {
    weights[k + radius] = std::exp(-0.5 * k * k / (sigma * sigma));
    sum += weights[k + radius];
  }
  for (double& w : weights) w /= sum;
  const std::vector<double> input = *values;
  for (int t = 0; t < count; ++t) {
    for (int c = 0; c < stride; ++c) {
      double acc = 0.0;
      for (int k = -radius; k <= radius; ++k) {
        int s = t + k;
        s = s < 0 ? 0 : (s >= count ? count - 1 : s);
        acc += weights[k + radius] * input[static_cast<size_t>(s) * stride + c];
      }
      (*values)[static_cast<size_t>(t) * stride + c] = acc;
    }
  }
}

Status check_input(const float* data, int num_frames, int min_frames, const char* what) {
  if (data == nullptr) {
    return Status::error(StatusCode::kInvalidArgument, "%s is null", what);
  }
  if (num_frames < min_frames) {
    return Status::error(StatusCode::kInvalidArgument, "%s: num_frames is %d, need at least %d",
                         what, num_frames, min_frames);
  }
  return Status::success();
}

}  // namespace

int humanml3d_feature_frames(int num_position_frames) {
  return num_position_frames > 1 ? num_position_frames - 1 : 0;
}

Status humanml3d_from_positions(const float* positions_in, int num_frames,
                                const HumanMl3dOptions& options, float* features) {
  T2MX_RETURN_IF_ERROR(
      check_input(positions_in, num_frames, 2, "humanml3d_from_positions: positions"));
  if (features == nullptr) {
    return Status::error(StatusCode::kInvalidArgument,
                         "humanml3d_from_positions: features is null");
  }
  const int n = num_frames;
  std::vector<Joints> p(static_cast<size_t>(n));
  for (int t = 0; t < n; ++t) {
    for (int j = 0; j < kHumanMl3dJoints; ++j) {
      for (int i = 0; i < 3; ++i) {
        const float v = positions_in[(static_cast<size_t>(t) * kHumanMl3dJoints + j) * 3 + i];
        if (!std::isfinite(v)) {
          return Status::error(StatusCode::kInvalidArgument,
                               "humanml3d_from_positions: positions[%d][%d][%d] is not finite", t,
                               j, i);
        }
        p[t][j][i] = v;
      }
    }
  }

  // Put on the floor, move frame 0's root to the origin, turn frame 0 to face +Z (its correct
  // right-minus-left across vector, as process_file does).
  float floor = INFINITY;
  for (int t = 0; t < n; ++t) {
    for (int j = 0; j < kHumanMl3dJoints; ++j) floor = std::fmin(floor, p[t][j][1]);
  }
  const float origin_x = p[0][0][0], origin_z = p[0][0][2];
  double across0[3], forward0[3];
  across_of(p[0], /*released=*/false, across0);
  forward_from_across(across0, forward0);
  float face_z[9];
  yaw_to_matrix(-yaw_of_forward(forward0), face_z);
  for (int t = 0; t < n; ++t) {
    for (int j = 0; j < kHumanMl3dJoints; ++j) {
      const float v[3] = {p[t][j][0] - origin_x, p[t][j][1] - floor, p[t][j][2] - origin_z};
      rotate(face_z, v, p[t][j]);
    }
  }

  // IK heading per frame (r_rot = the inverse heading), optionally smoothed; frame 0 is forced
  // to face +Z exactly, as the released code sets root_quat[0] to identity.
  std::vector<double> forward(static_cast<size_t>(n) * 3);
  for (int t = 0; t < n; ++t) {
    double across[3];
    across_of(p[t], options.released_face_direction, across);
    forward_from_across(across, &forward[static_cast<size_t>(t) * 3]);
  }
  if (options.smooth_forward) gaussian_filter_nearest(&forward, n, 3, 20.0);
  std::vector<float> heading(static_cast<size_t>(n));
  for (int t = 0; t < n; ++t) heading[t] = yaw_of_forward(&forward[static_cast<size_t>(t) * 3]);
  heading[0] = 0.0f;

  const int rows = humanml3d_feature_frames(n);
  for (int t = 0; t < rows; ++t) {
    float* out = features + static_cast<size_t>(t) * kHumanMl3dDim;
    float to_heading[9], to_heading_next[9];
    yaw_to_matrix(-heading[t], to_heading);
    yaw_to_matrix(-heading[t + 1], to_heading_next);
    const float* root = p[t][0];
    const float* root_next = p[t + 1][0];

    out[0] = -0.5f * wrap_angle(heading[t + 1] - heading[t]);
    const float step[3] = {root_next[0] - root[0], root_next[1] - root[1], root_next[2] - root[2]};
    float step_heading[3];
    rotate(to_heading_next, step, step_heading);
    out[1] = step_heading[0];
    out[2] = step_heading[2];
    out[3] = root[1];

    for (int j = 1; j < kHumanMl3dJoints; ++j) {
      const float rel[3] = {p[t][j][0] - root[0], p[t][j][1], p[t][j][2] - root[2]};
      rotate(to_heading, rel, out + kHumanMl3dPositionsSegment.offset + 3 * (j - 1));
    }
    for (int j = 0; j < kHumanMl3dJoints; ++j) {
      const float d[3] = {p[t + 1][j][0] - p[t][j][0], p[t + 1][j][1] - p[t][j][1],
                          p[t + 1][j][2] - p[t][j][2]};
      rotate(to_heading, d, out + kHumanMl3dVelocitiesSegment.offset + 3 * j);
    }

    // HumanML3D's IK: each joint's rotation takes its raw offset onto its bone, relative to the
    // previous bone of its chain (the root rotation r_rot for a chain's first bone).
    float local[kHumanMl3dJoints][9];
    for (int j = 0; j < kHumanMl3dJoints; ++j) set_identity(local[j]);
    for (int c = 0; c < 5; ++c) {
      float previous[9];
      for (int i = 0; i < 9; ++i) previous[i] = to_heading[i];
      for (int k = 1; k < kChainLengths[c]; ++k) {
        const int a = kChains[c][k - 1], b = kChains[c][k];
        const float bone[3] = {p[t][b][0] - p[t][a][0], p[t][b][1] - p[t][a][1],
                               p[t][b][2] - p[t][a][2]};
        float global[9];
        if (bone[0] * bone[0] + bone[1] * bone[1] + bone[2] * bone[2] < 1e-20f) {
          set_identity(global);
        } else {
          rotation_between(kRawOffsets[b], bone, global);
        }
        multiply_transposed_left(previous, global, local[b]);
        for (int i = 0; i < 9; ++i) previous[i] = global[i];
      }
    }
    for (int j = 1; j < kHumanMl3dJoints; ++j) {
      matrix_to_rotation_6d(local[j], out + kHumanMl3dRotationsSegment.offset + 6 * (j - 1));
    }

    for (int c = 0; c < 4; ++c) {
      const int j = kFootContactJoints[c];
      const float dx = p[t + 1][j][0] - p[t][j][0], dy = p[t + 1][j][1] - p[t][j][1],
                  dz = p[t + 1][j][2] - p[t][j][2];
      out[kHumanMl3dContactsSegment.offset + c] =
          (dx * dx + dy * dy + dz * dz < kFootContactThreshold) ? 1.0f : 0.0f;
    }
  }
  return Status::success();
}

Status humanml3d_recover_from_ric(const float* features, int num_frames, float* positions,
                                  float* headings) {
  T2MX_RETURN_IF_ERROR(
      check_input(features, num_frames, 1, "humanml3d_recover_from_ric: features"));
  if (positions == nullptr) {
    return Status::error(StatusCode::kInvalidArgument,
                         "humanml3d_recover_from_ric: positions is null");
  }
  for (long i = 0; i < static_cast<long>(num_frames) * kHumanMl3dDim; ++i) {
    if (!std::isfinite(features[i])) {
      return Status::error(StatusCode::kInvalidArgument,
                           "humanml3d_recover_from_ric: features[%ld][%ld] is not finite",
                           i / kHumanMl3dDim, i % kHumanMl3dDim);
    }
  }
  RootIntegrator root;
  for (int t = 0; t < num_frames; ++t) {
    float heading = 0.0f;
    humanml3d_recover_frame(
        features + static_cast<size_t>(t) * kHumanMl3dDim, &root,
        reinterpret_cast<float(*)[3]>(positions + static_cast<size_t>(t) * kHumanMl3dJoints * 3),
        &heading);
    if (headings != nullptr) headings[t] = heading;
  }
  return Status::success();
}

int humanml3d_body_frames_at_30fps(int num_frames_263) {
  if (num_frames_263 < 2) return 0;
  // Frames at 30 fps inside [0, (n - 1) / 20 s], minus the one the last feature looks ahead to.
  const int resampled = (num_frames_263 - 1) * 3 / 2 + 1;
  return resampled - 1;
}

Status humanml3d_to_body_features(const float* features, int num_frames, float* body) {
  T2MX_RETURN_IF_ERROR(
      check_input(features, num_frames, 2, "humanml3d_to_body_features: features"));
  if (body == nullptr) {
    return Status::error(StatusCode::kInvalidArgument, "humanml3d_to_body_features: body is null");
  }
  // The streamed conversion over the whole sequence (the two are one code path).
  struct Writer {
    float* next;
    static void row(void* context, const float* row) {
      auto* w = static_cast<Writer*>(context);
      std::copy(row, row + kBodyFeatureDim, w->next);
      w->next += kBodyFeatureDim;
    }
  } writer{body};
  Humanml3dBodyStream stream;
  for (int t = 0; t < num_frames; ++t) {
    T2MX_RETURN_IF_ERROR(
        stream.push(features + static_cast<size_t>(t) * kHumanMl3dDim, &Writer::row, &writer)
            .with_context("humanml3d_to_body_features"));
  }
  stream.finish(&Writer::row, &writer);
  return Status::success();
}

}  // namespace t2mx::motion
