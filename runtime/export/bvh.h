// Biovision BVH: a joint hierarchy (offsets, channels) and per-frame channel values.
// The reader takes any channel count and order per joint (Mixamo, CMU, ours); the writer
// makes t2mx's own layout from an ExportSkeleton + ExportAnimation.
//
// Semantics (the common reading, as Blender's importer uses):
// - Rotation channels are degrees; a joint's local rotation is the product of its rotation
//   channels in the order listed: "Zrotation Xrotation Yrotation" means R = Rz * Rx * Ry
//   (column vectors, v' = R v).
// - A joint's local translation is its OFFSET, except that each axis with a position
//   channel takes that channel's value instead (so the root's position channels are its
//   position in the parent space / world).
// - Units are whatever the file uses; t2mx writes metres unless told otherwise
//   (BvhWriteOptions::units_per_metre, e.g. 100 for centimetres as Mixamo uses), Y up.
//
// What t2mx writes: every joint "Zrotation Xrotation Yrotation"; the root first
// "Xposition Yposition Zposition" = rest_positions[0] + translation; OFFSET of joint j =
// rest[j] - rest[parent] (the root's OFFSET = rest[0]); a leaf gets an End Site half as
// long as its own bone, in the same direction. Frame Time = 1 / fps.
//
// Host-side: BvhMotion owns its data; parsing allocates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/core/result.h"
#include "runtime/export/export_inputs.h"

namespace t2mx::exporter {

enum class BvhChannel : std::uint8_t {
  kXposition,
  kYposition,
  kZposition,
  kXrotation,
  kYrotation,
  kZrotation,
};

// "Xposition", "Zrotation", ...
const char* bvh_channel_name(BvhChannel channel);

struct BvhJoint {
  std::string name;
  int parent = -1;  // index into BvhMotion::joints; -1 for the root
  float offset[3] = {};
  std::vector<BvhChannel> channels;
  bool has_end_site = false;
  float end_site[3] = {};
};

struct BvhMotion {
  // In file order (depth first); parents precede children; joint 0 is the root.
  std::vector<BvhJoint> joints;
  int num_frames = 0;
  double frame_time = 1.0 / 30.0;  // seconds per frame
  // (num_frames, channel_count()), channels in joint order, each joint's in listed order.
  std::vector<double> values;

  int channel_count() const;
  // Index of joint `joint`'s first channel within a frame's values.
  int channel_offset(int joint) const;
  // -1 when absent.
  int find_joint(const std::string& name) const;
};

// What a BVH may hold (refused past these, with the line at fault): the file's bytes, the
// joints (SMPL-X has 55, Mixamo about 65) and each joint's name; Frames at most
// motion::kMaxFrames (runtime/motion/motion_limits.h). Parsing keeps no copy of the text: its
// memory is the joints plus one double per value, at most 4 times the file's size (a value
// takes at least 2 bytes of text).
constexpr std::size_t kMaxBvhBytes = std::size_t{1} << 30;
constexpr std::size_t kMaxBvhJoints = 1024;
constexpr std::size_t kMaxBvhJointNameBytes = 256;

// Parses BVH text. `what` names the file in messages. Errors (kInvalidFile) give the line
// and the token at fault: missing HIERARCHY/ROOT/OFFSET/CHANNELS/MOTION/Frames/Frame Time,
// unknown channel names, a channel count that disagrees with the names, unbalanced
// braces, more than one ROOT, bad numbers, a value count that is not frames x channels,
// and anything past the limits above.
Result<BvhMotion> parse_bvh(const char* text, std::size_t size, const char* what);
Result<BvhMotion> read_bvh_file(const char* path);

// Where each joint's channels start within a frame's values, computed once (O(joints)) so that
// evaluating J joints over F frames costs F x J, not F x J x joints.
struct BvhChannelLayout {
  std::vector<int> first_channel;  // per joint
  int channels_per_frame = 0;
};
BvhChannelLayout bvh_channel_layout(const BvhMotion& motion);

// Local rotation (3x3 row-major) of `joint` at `frame`, composed from its rotation channels
// (identity when it has none). Arguments must be in range (checked by the caller); `layout`
// is bvh_channel_layout(motion).
void bvh_local_rotation(const BvhMotion& motion, const BvhChannelLayout& layout, int frame,
                        int joint, float rotation[9]);
// Local translation of `joint` at `frame` (OFFSET, with position channels replacing axes).
void bvh_local_translation(const BvhMotion& motion, const BvhChannelLayout& layout, int frame,
                           int joint, float translation[3]);
// The same, computing the layout on each call (for one-off evaluations and tests).
void bvh_local_rotation(const BvhMotion& motion, int frame, int joint, float rotation[9]);
void bvh_local_translation(const BvhMotion& motion, int frame, int joint, float translation[3]);

struct BvhWriteOptions {
  float units_per_metre = 1.0f;  // 1: metres; 100: centimetres
  int decimals = 6;              // digits after the point for offsets and values
};

// Builds t2mx's BVH layout (above) from plain inputs. Errors: validate_skeleton /
// validate_animation.
Result<BvhMotion> make_bvh_motion(const ExportSkeleton& skeleton, const ExportAnimation& animation,
                                  const BvhWriteOptions& options = {});

// BVH text of `motion`, numbers printed with `decimals` digits after the point.
std::string serialize_bvh(const BvhMotion& motion, int decimals = 6);
Status write_bvh_file(const char* path, const BvhMotion& motion, int decimals = 6);

// Decomposes a rotation into the angles (degrees) of "Zrotation Xrotation Yrotation":
// R = Rz(z) Rx(x) Ry(y). At gimbal lock (|x| = 90 degrees) y is 0.
void matrix_to_euler_zxy_degrees(const float rotation[9], double* z, double* x, double* y);

}  // namespace t2mx::exporter
