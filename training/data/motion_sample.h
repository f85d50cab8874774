// The one training sample type every reader produces and every later stage (preprocessing, the
// packed dataset, the synthetic benchmark, the trainers) consumes: a motion at 30 fps, its texts,
// which modalities it truly has, where it came from, its split, and optional ground-truth labels.
//
// A motion comes in one of two forms (ARCHITECTURE.md Conventions):
// - kSmplx: SMPL-X parameters (runtime/motion/smplx_sequence.h) at 30 fps. Motion-X, AMASS,
//   BVH, face-only and synthetic samples. Features are computed from it by runtime/motion.
// - kHumanMl3dBody: HumanML3D samples enter as our 260-dim body features already computed from
//   their 263-dim vectors (runtime/motion/humanml3d.h). Their rotation block is HumanML3D's own
//   IK, not SMPL-X parameters, and their positions are on HumanML3D's skeleton, so such samples
//   carry this flag all the way to the trainers. They have no hand or face.
//
// Host-side type: owns its storage (std::vector / std::string); copy or move freely.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/core/status.h"
#include "runtime/motion/smplx_sequence.h"

namespace t2mx::data {

// Which parts of the body a sample truly carries (paper Table 1: partially annotated sources).
// A modality that is false has placeholder values (zeros / rest pose) that must be masked.
struct ModalitySet {
  bool body = false;
  bool hand = false;
  bool face = false;

  bool operator==(const ModalitySet& o) const {
    return body == o.body && hand == o.hand && face == o.face;
  }
  bool operator!=(const ModalitySet& o) const { return !(*this == o); }
};

enum class MotionForm : std::uint8_t {
  kSmplx = 0,          // `smplx` holds the motion (30 fps)
  kHumanMl3dBody = 1,  // `body_features` holds num_body_frames x 260 at 30 fps
};

// The paper's quality tag: high-quality mocap vs lower-quality (e.g. IDEA400, video-derived).
enum class Quality : std::uint8_t { kHigh = 0, kLower = 1 };

enum class Split : std::uint8_t { kUnassigned = 0, kTrain = 1, kVal = 2, kTest = 3 };

// What a ground-truth label describes (filled by the synthetic benchmark; real sources leave
// `labels` empty).
enum class LabelTrack : std::uint8_t { kBodyAction = 0, kHandGesture = 1, kFaceExpression = 2 };

// A label over frames [begin_frame, end_frame) of the 30 fps motion.
struct LabelSpan {
  LabelTrack track = LabelTrack::kBodyAction;
  std::string label;  // e.g. "walk", "wave", "smile"
  int begin_frame = 0;
  int end_frame = 0;
  // How strongly the label was performed, in [0, 1] (the synthetic benchmark's rendering
  // amplitude); 1 for sources that do not say.
  float intensity = 1.0f;

  bool operator==(const LabelSpan& o) const {
    return track == o.track && label == o.label && begin_frame == o.begin_frame &&
           end_frame == o.end_frame && intensity == o.intensity;
  }
};

struct MotionSample {
  std::string id;      // unique within its source, e.g. the file's path relative to the root
  std::string source;  // dataset name, e.g. "humanml3d", "motionx/idea400", "grab", "synth"
  Quality quality = Quality::kHigh;
  Split split = Split::kUnassigned;
  bool mirrored = false;           // made by mirror augmentation (preprocess/mirror_sample.h)
  std::vector<std::string> texts;  // one or more descriptions (UTF-8); may be empty for face
  ModalitySet modalities;
  MotionForm form = MotionForm::kSmplx;
  motion::SmplxSequence smplx;       // form == kSmplx: fps must be 30 for a finished sample
  std::vector<float> body_features;  // form == kHumanMl3dBody: num_body_frames * 260
  int num_body_frames = 0;           // form == kHumanMl3dBody
  std::vector<LabelSpan> labels;

  // Frames of the motion at its own rate (SMPL-X frames, or body feature frames).
  int num_frames() const;
  // Seconds covered (num_frames / fps).
  double duration_seconds() const;
};

const char* quality_name(Quality quality);       // "high", "lower"
const char* split_name(Split split);             // "unassigned", "train", "val", "test"
const char* label_track_name(LabelTrack track);  // "body_action", "hand_gesture", ...
const char* motion_form_name(MotionForm form);   // "smplx", "humanml3d_body"

// Checks a finished sample: non-empty id and source, no NUL byte in any string, fps 30 (kSmplx) and
// a valid sequence, a body feature buffer of the stated size with finite values (kHumanMl3dBody,
// body only), at least one modality, labels inside the motion. The message names the field at
// fault.
Status validate_sample(const MotionSample& sample);

}  // namespace t2mx::data
