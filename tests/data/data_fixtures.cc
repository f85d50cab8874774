// Fixtures in the real dataset formats (see data_fixtures.h).
#include "tests/data/data_fixtures.h"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "runtime/export/npy.h"
#include "runtime/export/npz.h"
#include "runtime/export/smplx_motion_files.h"
#include "runtime/motion/forward_kinematics.h"
#include "runtime/motion/humanml3d.h"
#include "runtime/motion/rotation.h"
#include "tests/motion/motion_fixtures.h"
#include "tests/support/scratch_files.h"
#include "training/data/readers/mixamo_joint_map.h"

namespace t2mx::data::testing {
namespace fs = std::filesystem;

ScratchFolder::ScratchFolder() {
  static int counter = 0;
  path_ = test_support::scratch_folder("scratch_" + std::to_string(counter++));
}

ScratchFolder::~ScratchFolder() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

std::string ScratchFolder::file(const std::string& relative) const {
  const fs::path p = fs::path(path_) / relative;
  fs::create_directories(p.parent_path());
  return p.string();
}

motion::SmplxSequence whole_body_motion(int frames, float fps, std::uint32_t seed) {
  motion::testing::MotionRecipe recipe;
  return motion::testing::make_motion(recipe, frames, fps, seed);
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

void write_motionx_npy(const std::string& path, const motion::SmplxSequence& s) {
  const int t = static_cast<int>(s.frames.size());
  std::vector<float> v(static_cast<size_t>(t) * 322, 0.0f);
  for (int f = 0; f < t; ++f) {
    float* row = &v[static_cast<size_t>(f) * 322];
    const motion::SmplxFrame& fr = s.frames[f];
    for (int k = 0; k < 3; ++k) {
      row[k] = fr.global_orient[k];
      row[156 + k] = fr.jaw_pose[k];
      row[309 + k] = fr.translation[k];
    }
    for (int j = 0; j < 21; ++j) {
      for (int k = 0; k < 3; ++k) row[3 + 3 * j + k] = fr.body_pose[j][k];
    }
    for (int j = 0; j < 15; ++j) {
      for (int k = 0; k < 3; ++k) {
        row[66 + 3 * j + k] = fr.left_hand_pose[j][k];
        row[111 + 3 * j + k] = fr.right_hand_pose[j][k];
      }
    }
    for (int e = 0; e < 50; ++e) row[159 + e] = fr.expression[e];
    for (int b = 0; b < 10 && b < static_cast<int>(s.betas.size()); ++b) row[312 + b] = s.betas[b];
  }
  const Status st =
      exporter::write_npy_file(path.c_str(), exporter::make_float32_array({t, 322}, v));
  if (!st.is_ok()) std::abort();
}

void write_amass_npz(const std::string& path, const motion::SmplxSequence& s,
                     const float pelvis_rest[3], const char* rate_key) {
  Result<exporter::NpzArchive> npz = exporter::make_amass_npz(s, "neutral", pelvis_rest);
  if (!npz.ok()) std::abort();
  if (std::string(rate_key) != "mocap_frame_rate") {
    npz->set(rate_key, exporter::make_float64_scalar(s.fps));
    exporter::NpzArchive renamed;
    for (const exporter::NpzEntry& e : npz->entries) {
      if (e.name != "mocap_frame_rate") renamed.set(e.name, e.array);
    }
    *npz = std::move(renamed);
  }
  if (!exporter::write_npz_file(path.c_str(), npz.value(), exporter::NpzCompression::kDeflate)
           .is_ok()) {
    std::abort();
  }
}

void write_face_npz(const std::string& path, const motion::SmplxSequence& s,
                    const std::string& label) {
  const int t = static_cast<int>(s.frames.size());
  std::vector<float> jaw(static_cast<size_t>(t) * 3);
  std::vector<float> expression(static_cast<size_t>(t) * 50);
  for (int f = 0; f < t; ++f) {
    for (int k = 0; k < 3; ++k) jaw[3 * f + k] = s.frames[f].jaw_pose[k];
    for (int e = 0; e < 50; ++e) expression[50 * f + e] = s.frames[f].expression[e];
  }
  exporter::NpzArchive npz;
  npz.set("jaw_pose", exporter::make_float32_array({t, 3}, jaw));
  npz.set("expression", exporter::make_float32_array({t, 50}, expression));
  npz.set("fps", exporter::make_float64_scalar(s.fps));
  if (!label.empty()) npz.set("label", exporter::make_string_scalar(label));
  if (!exporter::write_npz_file(path.c_str(), npz, exporter::NpzCompression::kStored).is_ok()) {
    std::abort();
  }
}

std::vector<float> humanml3d_features(const motion::SmplxSequence& s,
                                      const motion::Skeleton& skeleton, int* frames) {
  const int t = static_cast<int>(s.frames.size());
  std::vector<float> positions(static_cast<size_t>(t) * 22 * 3);
  for (int f = 0; f < t; ++f) {
    float all[motion::kNumJoints][3];
    float local[motion::kNumJoints][9];
    motion::testing::pose_positions(skeleton, s.frames[f], all, local);
    for (int j = 0; j < 22; ++j) {
      for (int k = 0; k < 3; ++k) positions[(static_cast<size_t>(f) * 22 + j) * 3 + k] = all[j][k];
    }
  }
  *frames = motion::humanml3d_feature_frames(t);
  std::vector<float> features(static_cast<size_t>(*frames) * 263);
  if (!motion::humanml3d_from_positions(positions.data(), t, {}, features.data()).is_ok()) {
    std::abort();
  }
  return features;
}

exporter::BvhMotion mixamo_bvh(const motion::Skeleton& skeleton, int frames, float fps,
                               float finger_offset_turn, std::uint32_t seed) {
  using exporter::BvhChannel;
  exporter::BvhMotion bvh;
  // BVH joints in depth-first order of the SMPL-X tree (as a BVH file lists them).
  std::vector<int> order;
  std::vector<int> stack = {0};
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    order.push_back(j);
    for (int c = motion::kNumJoints - 1; c > j; --c) {
      if (motion::kSmplxParents[c] == j) stack.push_back(c);
    }
  }
  int smplx_of_bvh[motion::kNumJoints];
  int count = 0;
  float turn[9];
  motion::yaw_to_matrix(finger_offset_turn, turn);
  for (int j : order) {
    const MixamoJoint* entry = nullptr;
    for (int i = 0; i < kNumMixamoJoints; ++i) {
      if (kMixamoJoints[i].smplx_joint == j) entry = &kMixamoJoints[i];
    }
    if (entry == nullptr) continue;  // jaw, eyes
    exporter::BvhJoint joint;
    joint.name = std::string("mixamorig:") + entry->mixamo_name;
    const int parent = motion::kSmplxParents[j];
    joint.parent = -1;
    for (int b = 0; b < count; ++b) {
      if (smplx_of_bvh[b] == parent) joint.parent = b;
    }
    float offset[3];
    for (int k = 0; k < 3; ++k) {
      offset[k] = skeleton.rest_joints[j][k] - (parent >= 0 ? skeleton.rest_joints[parent][k] : 0);
    }
    // Finger bones (their parent is a finger joint or the wrist) rest turned.
    if (j >= motion::kLeftHandFirstJoint) motion::rotate(turn, offset, offset);
    for (int k = 0; k < 3; ++k) joint.offset[k] = offset[k] * 100.0f;
    if (joint.parent < 0) {
      joint.channels = {BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition};
    }
    for (BvhChannel c : {BvhChannel::kZrotation, BvhChannel::kXrotation, BvhChannel::kYrotation}) {
      joint.channels.push_back(c);
    }
    smplx_of_bvh[count++] = j;
    bvh.joints.push_back(joint);
  }
  bvh.num_frames = frames;
  bvh.frame_time = 1.0 / fps;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(-30.0, 30.0);
  for (int f = 0; f < frames; ++f) {
    for (size_t b = 0; b < bvh.joints.size(); ++b) {
      if (b == 0) {
        bvh.values.push_back(10.0 * f);
        bvh.values.push_back(95.0 + 2.0 * std::sin(f * 0.3));
        bvh.values.push_back(5.0 * f);
      }
      for (int k = 0; k < 3; ++k) bvh.values.push_back(angle(rng));
    }
  }
  return bvh;
}

}  // namespace t2mx::data::testing
