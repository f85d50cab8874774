// Fixtures for the data tests: a scratch folder per test, and writers of small files in the
// real dataset formats (Motion-X 322 npy, AMASS npz, HumanML3D folder, Mixamo-style BVH,
// face-only npz) made from the motion suite's generated SMPL-X motions, using runtime/export's
// npy/npz/BVH writers.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/export/bvh.h"
#include "runtime/motion/skeleton.h"
#include "runtime/motion/smplx_sequence.h"

namespace t2mx::data::testing {

// A fresh empty folder in the test's scratch folder (tests/support/scratch_files.h), removed by
// the destructor.
class ScratchFolder {
 public:
  ScratchFolder();
  ~ScratchFolder();
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& relative) const;  // creates parent folders

 private:
  std::string path_;
};

// Whole-body motion (walk, arms, fingers, jaw, expression) from the motion suite's generator.
motion::SmplxSequence whole_body_motion(int frames, float fps, std::uint32_t seed);

void write_text(const std::string& path, const std::string& text);

// (T, 322) float32 in Motion-X's layout.
void write_motionx_npy(const std::string& path, const motion::SmplxSequence& sequence);

// AMASS npz of a Y-up sequence by runtime/export's make_amass_npz (turned to Z up about
// `pelvis_rest`), with the frame rate under `rate_key`.
void write_amass_npz(const std::string& path, const motion::SmplxSequence& sequence,
                     const float pelvis_rest[3], const char* rate_key = "mocap_framerate");

// Face-only npz (jaw_pose, expression, fps, optional label).
void write_face_npz(const std::string& path, const motion::SmplxSequence& sequence,
                    const std::string& label);

// HumanML3D 263-dim features at 20 fps of a sequence (positions by FK on `skeleton`).
std::vector<float> humanml3d_features(const motion::SmplxSequence& sequence_20fps,
                                      const motion::Skeleton& skeleton, int* frames);

// A Mixamo-style BVH ("mixamorig:" names, centimetres, Hips with 6 channels) whose rest offsets
// are `skeleton`'s, except that every finger bone is turned by `finger_offset_turn` radians
// about +Y (Mixamo's hands do not rest like SMPL-X's), with random rotations per frame.
exporter::BvhMotion mixamo_bvh(const motion::Skeleton& skeleton, int frames, float fps,
                               float finger_offset_turn, std::uint32_t seed);

}  // namespace t2mx::data::testing
