// AMASS / Motion-X / t2mx SMPL-X motion files <-> motion::SmplxSequence.
#include "runtime/export/smplx_motion_files.h"

#include <cstddef>
#include <cstring>

#include "runtime/export/bvh.h"
#include "runtime/export/file_suffix.h"
#include "runtime/motion/motion_limits.h"
#include "runtime/motion/rotation.h"

namespace t2mx::exporter {
namespace {

using motion::kNumJoints;
using motion::SmplxFrame;
using motion::SmplxSequence;

// Z up -> Y up: (x, y, z) -> (x, z, -y), a -90 degree turn about X.
constexpr float kZUpToYUp[9] = {1, 0, 0, 0, 0, 1, 0, -1, 0};
constexpr float kYUpToZUp[9] = {1, 0, 0, 0, 0, -1, 0, 1, 0};

std::string shape_text(const std::vector<std::int64_t>& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

// "key 'x' is missing", or why it is there but unread (Python objects).
Status missing_key(const NpzArchive& archive, const char* key, const char* what) {
  if (const std::string* reason = archive.skip_reason(key)) {
    return Status::error(StatusCode::kInvalidFile, "%s: key '%s' was not read: %s", what, key,
                         reason->c_str());
  }
  return Status::error(StatusCode::kInvalidFile, "%s: key '%s' is missing", what, key);
}

// In the archive, read or not (an object array is there, only unreadable).
bool has_key(const NpzArchive& archive, const char* key) {
  return archive.find(key) != nullptr || archive.skip_reason(key) != nullptr;
}

// A (rows, cols) numeric array as doubles; rows < 0 accepts any row count (reported back).
Result<std::vector<double>> matrix(const NpzArchive& archive, const char* key, std::int64_t* rows,
                                   std::int64_t cols, const char* what) {
  const NpyArray* a = archive.find(key);
  if (a == nullptr) return missing_key(archive, key, what);
  bool ok = a->shape.size() == 2 && a->shape[1] == cols && (*rows < 0 || a->shape[0] == *rows);
  if (!ok) {
    return Status::error(StatusCode::kInvalidFile, "%s: key '%s' has shape %s, expected (%s, %lld)",
                         what, key, shape_text(a->shape).c_str(),
                         *rows < 0 ? "frames" : std::to_string(*rows).c_str(),
                         static_cast<long long>(cols));
  }
  *rows = a->shape[0];
  Result<std::vector<double>> values = a->to_float64();
  if (!values.ok()) return values.status().with_context("%s: key '%s'", what, key);
  return values;
}

Result<double> scalar(const NpzArchive& archive, const char* key, const char* what) {
  const NpyArray* a = archive.find(key);
  if (a == nullptr) return missing_key(archive, key, what);
  if (a->element_count() != 1) {
    return Status::error(StatusCode::kInvalidFile, "%s: key '%s' has shape %s, expected a scalar",
                         what, key, shape_text(a->shape).c_str());
  }
  Result<std::vector<double>> v = a->to_float64();
  if (!v.ok()) return v.status().with_context("%s: key '%s'", what, key);
  return v.value()[0];
}

// 1-D (or (1, B)) betas, at most kMaxBetas.
Status read_betas(const NpzArchive& archive, const char* key, const char* what,
                  std::vector<float>* betas) {
  const NpyArray* a = archive.find(key);
  if (a == nullptr) return Status::success();  // no shape: the template
  bool ok = a->shape.size() == 1 || (a->shape.size() == 2 && a->shape[0] == 1);
  if (!ok || a->element_count() > static_cast<std::size_t>(motion::kMaxBetas)) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: key '%s' has shape %s, expected (B,) with B <= %d", what, key,
                         shape_text(a->shape).c_str(), motion::kMaxBetas);
  }
  Result<std::vector<float>> v = a->to_float32();
  if (!v.ok()) return v.status().with_context("%s: key '%s'", what, key);
  *betas = std::move(v).value();
  return Status::success();
}

std::vector<float> column_block(const SmplxSequence& s, int width,
                                void (*fill)(const SmplxFrame&, float*)) {
  std::vector<float> out(s.frames.size() * static_cast<std::size_t>(width));
  for (std::size_t f = 0; f < s.frames.size(); ++f)
    fill(s.frames[f], &out[f * static_cast<std::size_t>(width)]);
  return out;
}

std::vector<double> to_double(const std::vector<float>& v) {
  return std::vector<double>(v.begin(), v.end());
}

std::int64_t frames_of(const SmplxSequence& s) {
  return static_cast<std::int64_t>(s.frames.size());
}

// The frame rate in `key` within motion_limits.h's bounds, the message naming file and key.
Status check_file_fps(double fps, const char* key, const char* what) {
  const std::string field = std::string(what) + ": key '" + key + "'";
  Status status = motion::check_fps(fps, field.c_str());
  return status.is_ok() ? status : Status::error(StatusCode::kInvalidFile, "%s", status.message());
}

// At most kMaxFrames frames (`field` says where the count came from), checked before any frame
// is allocated.
Status check_file_frames(std::int64_t frames, const char* field_name, const char* what) {
  const std::string field = std::string(what) + ": " + field_name;
  Status status = motion::check_frame_count(static_cast<double>(frames), field.c_str());
  return status.is_ok() ? status : Status::error(StatusCode::kInvalidFile, "%s", status.message());
}

Status check_sequence(const SmplxSequence& s, const char* what) {
  Status status = motion::validate_sequence(s.view());
  if (!status.is_ok()) return status.with_context("%s", what);
  return Status::success();
}

}  // namespace

void rotate_sequence_up_axis(SmplxSequence* sequence, const float pelvis_rest[3], bool to_z_up) {
  const float* q = to_z_up ? kYUpToZUp : kZUpToYUp;
  for (SmplxFrame& frame : sequence->frames) {
    float r[9], rotated[9];
    motion::axis_angle_to_matrix(frame.global_orient, r);
    motion::multiply(q, r, rotated);
    motion::matrix_to_axis_angle(rotated, frame.global_orient);
    // The posed pelvis p = J0 + t turns into q p = J0 + t'.
    float p[3], qp[3];
    for (int k = 0; k < 3; ++k) p[k] = pelvis_rest[k] + frame.translation[k];
    motion::rotate(q, p, qp);
    for (int k = 0; k < 3; ++k) frame.translation[k] = qp[k] - pelvis_rest[k];
  }
}

void move_z_up_to_y_up_pivot(SmplxSequence* sequence, const float applied_pivot[3],
                             const float pivot[3]) {
  // Turning about pivot c gives q (c + t) - c; the difference between two pivots is
  // (q - I)(c1 - c0), the same on every frame.
  float d[3], qd[3];
  for (int k = 0; k < 3; ++k) d[k] = pivot[k] - applied_pivot[k];
  motion::rotate(kZUpToYUp, d, qd);
  for (SmplxFrame& frame : sequence->frames) {
    for (int k = 0; k < 3; ++k) frame.translation[k] += qd[k] - d[k];
  }
}

Result<NpzArchive> make_amass_npz(const SmplxSequence& input, const std::string& gender,
                                  const float pelvis_rest[3]) {
  T2MX_RETURN_IF_ERROR(check_sequence(input, "AMASS export"));
  SmplxSequence s = input;
  rotate_sequence_up_axis(&s, pelvis_rest, /*to_z_up=*/true);
  const std::int64_t frames = frames_of(s);
  std::vector<double> poses(static_cast<std::size_t>(frames) * kAmassPoseDims);
  for (std::size_t f = 0; f < s.frames.size(); ++f) {
    float full[kNumJoints][3];
    motion::frame_to_full_pose(s.frames[f], full);
    for (int j = 0; j < kNumJoints; ++j) {
      for (int k = 0; k < 3; ++k)
        poses[f * kAmassPoseDims + static_cast<std::size_t>(j * 3 + k)] = full[j][k];
    }
  }
  auto slice = [&](int begin, int end) {
    std::vector<double> out;
    for (std::size_t f = 0; f < s.frames.size(); ++f) {
      out.insert(out.end(),
                 poses.begin() + static_cast<std::ptrdiff_t>(f * kAmassPoseDims +
                                                             static_cast<std::size_t>(begin)),
                 poses.begin() + static_cast<std::ptrdiff_t>(f * kAmassPoseDims +
                                                             static_cast<std::size_t>(end)));
    }
    return make_float64_array({frames, end - begin}, out);
  };
  NpzArchive a;
  a.set("gender", make_string_scalar(gender));
  a.set("surface_model_type", make_string_scalar("smplx"));
  a.set("mocap_frame_rate", make_float64_scalar(s.fps));
  a.set("betas",
        make_float64_array({static_cast<std::int64_t>(s.betas.size())}, to_double(s.betas)));
  a.set("num_betas", make_int64_array({}, {static_cast<std::int64_t>(s.betas.size())}));
  a.set("poses", make_float64_array({frames, kAmassPoseDims}, poses));
  a.set("trans", make_float64_array(
                     {frames, 3}, to_double(column_block(s, 3, [](const SmplxFrame& fr, float* o) {
                       std::memcpy(o, fr.translation, 3 * sizeof(float));
                     }))));
  a.set("root_orient", slice(0, 3));
  a.set("pose_body", slice(3, 66));
  a.set("pose_jaw", slice(66, 69));
  a.set("pose_eye", slice(69, 75));
  a.set("pose_hand", slice(75, 165));
  if (s.num_expression > 0) {
    const int e = s.num_expression;
    std::vector<double> expression;
    for (const SmplxFrame& fr : s.frames)
      expression.insert(expression.end(), fr.expression, fr.expression + e);
    a.set("expression", make_float64_array({frames, e}, expression));
  }
  return a;
}

Result<SmplxSequence> amass_from_npz(const NpzArchive& archive, const float pelvis_rest[3],
                                     const char* what) {
  const NpyArray* poses_array = archive.find("poses");
  if (poses_array == nullptr) {
    if (archive.skip_reason("poses") != nullptr) return missing_key(archive, "poses", what);
    return Status::error(StatusCode::kInvalidFile, "%s: key 'poses' is missing (not an AMASS file)",
                         what);
  }
  const std::int64_t width = poses_array->shape.size() == 2 ? poses_array->shape[1] : -1;
  if (width != kAmassPoseDims && width != kAmassSmplhPoseDims) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: key 'poses' has shape %s, expected (frames, 165) for SMPL-X or "
                         "(frames, 156) for SMPL+H",
                         what, shape_text(poses_array->shape).c_str());
  }
  std::int64_t frames = -1;
  T2MX_RETURN_IF_ERROR(
      check_file_frames(poses_array->shape[0], "the row count of key 'poses'", what));
  T2MX_ASSIGN_OR_RETURN(std::vector<double> poses, matrix(archive, "poses", &frames, width, what));
  T2MX_ASSIGN_OR_RETURN(std::vector<double> trans, matrix(archive, "trans", &frames, 3, what));
  const char* rate_key = archive.find("mocap_frame_rate") != nullptr  ? "mocap_frame_rate"
                         : archive.find("mocap_framerate") != nullptr ? "mocap_framerate"
                                                                      : nullptr;
  if (rate_key == nullptr) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: neither 'mocap_frame_rate' nor 'mocap_framerate' is present", what);
  }
  T2MX_ASSIGN_OR_RETURN(double fps, scalar(archive, rate_key, what));
  T2MX_RETURN_IF_ERROR(check_file_fps(fps, rate_key, what));
  SmplxSequence s;
  s.fps = static_cast<float>(fps);
  T2MX_RETURN_IF_ERROR(read_betas(archive, "betas", what, &s.betas));
  s.num_expression = 0;
  std::vector<double> expression;
  if (archive.find("expression") != nullptr) {
    const NpyArray* e = archive.find("expression");
    std::int64_t e_frames = frames;
    std::int64_t e_width = e->shape.size() == 2 ? e->shape[1] : -1;
    if (e_width < 0 || e_width > motion::kMaxExpression) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: key 'expression' has shape %s, expected (%lld, E <= %d)", what,
                           shape_text(e->shape).c_str(), static_cast<long long>(frames),
                           motion::kMaxExpression);
    }
    T2MX_ASSIGN_OR_RETURN(expression, matrix(archive, "expression", &e_frames, e_width, what));
    s.num_expression = static_cast<int>(e_width);
  }
  s.frames.resize(static_cast<std::size_t>(frames));
  for (std::size_t f = 0; f < s.frames.size(); ++f) {
    const double* p = &poses[f * static_cast<std::size_t>(width)];
    float full[kNumJoints][3] = {};
    // SMPL-X: joints in order. SMPL+H: global, 21 body, then 30 hand joints (no jaw, eyes).
    for (int j = 0; j < kNumJoints; ++j) {
      int source = j;
      if (width == kAmassSmplhPoseDims) {
        if (j >= motion::kJawJoint && j <= motion::kRightEyeJoint) continue;
        source = j < motion::kJawJoint ? j : j - 3;
      }
      for (int k = 0; k < 3; ++k) full[j][k] = static_cast<float>(p[source * 3 + k]);
    }
    motion::full_pose_to_frame(full, &s.frames[f]);
    for (int k = 0; k < 3; ++k)
      s.frames[f].translation[k] = static_cast<float>(trans[f * 3 + static_cast<std::size_t>(k)]);
    for (int e = 0; e < s.num_expression; ++e) {
      s.frames[f].expression[e] = static_cast<float>(
          expression[f * static_cast<std::size_t>(s.num_expression) + static_cast<std::size_t>(e)]);
    }
  }
  rotate_sequence_up_axis(&s, pelvis_rest, /*to_z_up=*/false);
  T2MX_RETURN_IF_ERROR(check_sequence(s, what));
  return s;
}

Result<NpyArray> make_motionx_npy(const SmplxSequence& s) {
  T2MX_RETURN_IF_ERROR(check_sequence(s, "Motion-X export"));
  std::vector<float> out(s.frames.size() * kMotionXDims, 0.0f);
  for (std::size_t f = 0; f < s.frames.size(); ++f) {
    const SmplxFrame& fr = s.frames[f];
    float* row = &out[f * kMotionXDims];
    std::memcpy(row + 0, fr.global_orient, 3 * sizeof(float));
    std::memcpy(row + 3, fr.body_pose, 63 * sizeof(float));
    std::memcpy(row + 66, fr.left_hand_pose, 45 * sizeof(float));
    std::memcpy(row + 111, fr.right_hand_pose, 45 * sizeof(float));
    std::memcpy(row + 156, fr.jaw_pose, 3 * sizeof(float));
    int e = s.num_expression < 50 ? s.num_expression : 50;
    std::memcpy(row + 159, fr.expression, static_cast<std::size_t>(e) * sizeof(float));
    std::memcpy(row + 309, fr.translation, 3 * sizeof(float));
    for (std::size_t b = 0; b < 10 && b < s.betas.size(); ++b) row[312 + b] = s.betas[b];
  }
  return make_float32_array({frames_of(s), kMotionXDims}, out);
}

Result<SmplxSequence> motionx_from_npy(const NpyArray& array, const char* what) {
  std::int64_t frames = array.shape.size() == 2 ? array.shape[0] : array.shape.size() == 1 ? 1 : -1;
  std::int64_t width = array.shape.empty() ? -1 : array.shape.back();
  if (frames < 0 || width != kMotionXDims || array.shape.size() > 2) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: array has shape %s, expected (frames, 322) (Motion-X)", what,
                         shape_text(array.shape).c_str());
  }
  T2MX_RETURN_IF_ERROR(check_file_frames(frames, "the row count of the (frames, 322) array", what));
  Result<std::vector<float>> values = array.to_float32();
  if (!values.ok()) return values.status().with_context("%s", what);
  const std::vector<float>& v = values.value();
  SmplxSequence s;
  s.fps = kMotionXFps;
  s.num_expression = 50;
  s.frames.resize(static_cast<std::size_t>(frames));
  if (frames > 0) s.betas.assign(v.begin() + 312, v.begin() + 322);
  for (std::size_t f = 0; f < s.frames.size(); ++f) {
    SmplxFrame& fr = s.frames[f];
    const float* row = &v[f * kMotionXDims];
    std::memcpy(fr.global_orient, row + 0, 3 * sizeof(float));
    std::memcpy(fr.body_pose, row + 3, 63 * sizeof(float));
    std::memcpy(fr.left_hand_pose, row + 66, 45 * sizeof(float));
    std::memcpy(fr.right_hand_pose, row + 111, 45 * sizeof(float));
    std::memcpy(fr.jaw_pose, row + 156, 3 * sizeof(float));
    std::memcpy(fr.expression, row + 159, 50 * sizeof(float));
    std::memcpy(fr.translation, row + 309, 3 * sizeof(float));
  }
  T2MX_RETURN_IF_ERROR(check_sequence(s, what));
  return s;
}

Result<NpzArchive> make_t2mx_motion_npz(const SmplxSequence& s) {
  T2MX_RETURN_IF_ERROR(check_sequence(s, "t2mx motion export"));
  const std::int64_t frames = frames_of(s);
  NpzArchive a;
  a.set("format", make_string_scalar(kT2mxMotionFormat));
  a.set("fps", make_float32_array({}, {s.fps}));
  a.set("betas", make_float32_array({static_cast<std::int64_t>(s.betas.size())}, s.betas));
  auto block = [&](const char* key, int width, std::size_t offset_in_frame) {
    std::vector<float> out;
    for (const SmplxFrame& fr : s.frames) {
      const float* p =
          reinterpret_cast<const float*>(reinterpret_cast<const char*>(&fr) + offset_in_frame);
      out.insert(out.end(), p, p + width);
    }
    a.set(key, make_float32_array({frames, width}, out));
  };
  block("global_orient", 3, offsetof(SmplxFrame, global_orient));
  block("transl", 3, offsetof(SmplxFrame, translation));
  block("body_pose", 63, offsetof(SmplxFrame, body_pose));
  block("jaw_pose", 3, offsetof(SmplxFrame, jaw_pose));
  block("leye_pose", 3, offsetof(SmplxFrame, left_eye_pose));
  block("reye_pose", 3, offsetof(SmplxFrame, right_eye_pose));
  block("left_hand_pose", 45, offsetof(SmplxFrame, left_hand_pose));
  block("right_hand_pose", 45, offsetof(SmplxFrame, right_hand_pose));
  block("expression", s.num_expression, offsetof(SmplxFrame, expression));
  return a;
}

Result<SmplxSequence> t2mx_motion_from_npz(const NpzArchive& archive, const char* what) {
  const NpyArray* format = archive.find("format");
  bool known = false;
  if (format != nullptr && format->element_count() == 1) {
    Result<std::string> name = format->string_at(0);
    known = name.ok() && name.value() == kT2mxMotionFormat;
  }
  if (!known) {
    return Status::error(StatusCode::kInvalidFile, "%s: key 'format' is not '%s'", what,
                         kT2mxMotionFormat);
  }
  SmplxSequence s;
  T2MX_ASSIGN_OR_RETURN(double fps, scalar(archive, "fps", what));
  T2MX_RETURN_IF_ERROR(check_file_fps(fps, "fps", what));
  s.fps = static_cast<float>(fps);
  T2MX_RETURN_IF_ERROR(read_betas(archive, "betas", what, &s.betas));
  std::int64_t frames = -1;
  T2MX_ASSIGN_OR_RETURN(std::vector<double> global_orient,
                        matrix(archive, "global_orient", &frames, 3, what));
  T2MX_RETURN_IF_ERROR(check_file_frames(frames, "the row count of key 'global_orient'", what));
  // Every key must have as many rows before the frames (1 KiB each) are made: a long
  // global_orient alone would otherwise cost 89 times its own size.
  for (const char* key : {"transl", "body_pose", "jaw_pose", "leye_pose", "reye_pose",
                          "left_hand_pose", "right_hand_pose", "expression"}) {
    const NpyArray* a = archive.find(key);
    if (a == nullptr) return missing_key(archive, key, what);
    if (a->shape.size() != 2 || a->shape[0] != frames) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: key '%s' has shape %s, expected %lld rows as 'global_orient'", what,
                           key, shape_text(a->shape).c_str(), static_cast<long long>(frames));
    }
  }
  s.frames.resize(static_cast<std::size_t>(frames));
  auto fill = [&](const char* key, int width, std::size_t offset_in_frame) -> Status {
    std::int64_t rows = frames;
    Result<std::vector<double>> v = matrix(archive, key, &rows, width, what);
    if (!v.ok()) return v.status();
    for (std::size_t f = 0; f < s.frames.size(); ++f) {
      float* p = reinterpret_cast<float*>(reinterpret_cast<char*>(&s.frames[f]) + offset_in_frame);
      for (int k = 0; k < width; ++k)
        p[k] = static_cast<float>(
            v.value()[f * static_cast<std::size_t>(width) + static_cast<std::size_t>(k)]);
    }
    return Status::success();
  };
  T2MX_RETURN_IF_ERROR(fill("global_orient", 3, offsetof(SmplxFrame, global_orient)));
  T2MX_RETURN_IF_ERROR(fill("transl", 3, offsetof(SmplxFrame, translation)));
  T2MX_RETURN_IF_ERROR(fill("body_pose", 63, offsetof(SmplxFrame, body_pose)));
  T2MX_RETURN_IF_ERROR(fill("jaw_pose", 3, offsetof(SmplxFrame, jaw_pose)));
  T2MX_RETURN_IF_ERROR(fill("leye_pose", 3, offsetof(SmplxFrame, left_eye_pose)));
  T2MX_RETURN_IF_ERROR(fill("reye_pose", 3, offsetof(SmplxFrame, right_eye_pose)));
  T2MX_RETURN_IF_ERROR(fill("left_hand_pose", 45, offsetof(SmplxFrame, left_hand_pose)));
  T2MX_RETURN_IF_ERROR(fill("right_hand_pose", 45, offsetof(SmplxFrame, right_hand_pose)));
  const NpyArray* e = archive.find("expression");
  std::int64_t e_width = e != nullptr && e->shape.size() == 2 ? e->shape[1] : -1;
  if (e_width < 0 || e_width > motion::kMaxExpression) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: key 'expression' is missing or wider than %d", what,
                         motion::kMaxExpression);
  }
  s.num_expression = static_cast<int>(e_width);
  T2MX_RETURN_IF_ERROR(fill("expression", s.num_expression, offsetof(SmplxFrame, expression)));
  T2MX_RETURN_IF_ERROR(check_sequence(s, what));
  return s;
}

Result<SmplxSequence> smplx_from_bvh(const BvhMotion& bvh, float units_per_metre,
                                     const char* what) {
  if (!(units_per_metre > 0.0f)) {
    return Status::error(StatusCode::kInvalidArgument, "%s: units_per_metre %g is not positive",
                         what, static_cast<double>(units_per_metre));
  }
  int index[kNumJoints];
  for (int j = 0; j < kNumJoints; ++j) {
    index[j] = bvh.find_joint(motion::kSmplxJointNames[j]);
    if (index[j] < 0) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: BVH has no joint named '%s' (not a SMPL-X skeleton)", what,
                           motion::kSmplxJointNames[j]);
    }
  }
  if (index[0] != 0) {
    return Status::error(StatusCode::kInvalidFile, "%s: the BVH root is '%s', not 'pelvis'", what,
                         bvh.joints[0].name.c_str());
  }
  T2MX_RETURN_IF_ERROR(check_file_frames(bvh.num_frames, "Frames", what));
  const double fps = 1.0 / bvh.frame_time;
  if (!(fps >= motion::kMinFps && fps <= motion::kMaxFps)) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: Frame Time %g s is %g fps, expected a frame rate in [%g, %g]", what,
                         bvh.frame_time, fps, motion::kMinFps, motion::kMaxFps);
  }
  SmplxSequence s;
  s.fps = static_cast<float>(fps);
  s.num_expression = 0;
  s.frames.resize(static_cast<std::size_t>(bvh.num_frames));
  const BvhChannelLayout channel_layout = bvh_channel_layout(bvh);
  for (int f = 0; f < bvh.num_frames; ++f) {
    float full[kNumJoints][3];
    for (int j = 0; j < kNumJoints; ++j) {
      float r[9];
      bvh_local_rotation(bvh, channel_layout, f, index[j], r);
      motion::matrix_to_axis_angle(r, full[j]);
    }
    SmplxFrame& frame = s.frames[static_cast<std::size_t>(f)];
    motion::full_pose_to_frame(full, &frame);
    float position[3];
    bvh_local_translation(bvh, channel_layout, f, 0, position);
    for (int k = 0; k < 3; ++k)
      frame.translation[k] = (position[k] - bvh.joints[0].offset[k]) / units_per_metre;
  }
  T2MX_RETURN_IF_ERROR(check_sequence(s, what));
  return s;
}

std::vector<std::string> smplx_motion_keys() {
  return {// t2mx
          "format", "fps", "global_orient", "transl", "body_pose", "jaw_pose", "leye_pose",
          "reye_pose", "left_hand_pose", "right_hand_pose",
          // AMASS
          "poses", "trans", "mocap_frame_rate", "mocap_framerate",
          // both
          "betas", "expression"};
}

Result<SmplxSequence> read_smplx_motion_file(const char* path, const float pelvis_rest[3],
                                             SmplxFileLayout* layout) {
  std::string p = path != nullptr ? path : "";
  if (ends_with(p, ".bvh")) {
    T2MX_ASSIGN_OR_RETURN(BvhMotion bvh, read_bvh_file(path));
    if (layout != nullptr) *layout = SmplxFileLayout::kBvh;
    return smplx_from_bvh(bvh, 1.0f, path);
  }
  if (ends_with(p, ".npy")) {
    T2MX_ASSIGN_OR_RETURN(NpyArray array, read_npy_file(path));
    if (layout != nullptr) *layout = SmplxFileLayout::kMotionX;
    return motionx_from_npy(array, path);
  }
  if (!ends_with(p, ".npz")) {
    return Status::error(
        StatusCode::kInvalidArgument,
        "'%s': unknown motion file type (expected .npz: AMASS or t2mx, .npy: Motion-X, .bvh)",
        p.c_str());
  }
  NpzReadOptions options;
  options.keys = smplx_motion_keys();
  T2MX_ASSIGN_OR_RETURN(NpzArchive archive, read_npz_file(path, options));
  if (has_key(archive, "format")) {
    if (layout != nullptr) *layout = SmplxFileLayout::kT2mx;
    return t2mx_motion_from_npz(archive, path);
  }
  if (has_key(archive, "poses")) {
    if (layout != nullptr) *layout = SmplxFileLayout::kAmass;
    return amass_from_npz(archive, pelvis_rest, path);
  }
  std::string keys;
  for (const NpzEntry& e : archive.entries) keys += (keys.empty() ? "" : ", ") + e.name;
  for (const std::string& name : archive.not_read) keys += (keys.empty() ? "" : ", ") + name;
  return Status::error(
      StatusCode::kInvalidFile,
      "%s: not a SMPL-X motion (no 'poses' for AMASS, no 'format' for t2mx); keys: %s", path,
      keys.empty() ? "none" : keys.c_str());
}

Status write_smplx_motion_file(const char* path, const SmplxSequence& sequence,
                               SmplxFileLayout layout, const float pelvis_rest[3],
                               const std::string& gender) {
  switch (layout) {
    case SmplxFileLayout::kAmass: {
      T2MX_ASSIGN_OR_RETURN(NpzArchive a, make_amass_npz(sequence, gender, pelvis_rest));
      return write_npz_file(path, a, NpzCompression::kDeflate);
    }
    case SmplxFileLayout::kMotionX: {
      T2MX_ASSIGN_OR_RETURN(NpyArray a, make_motionx_npy(sequence));
      return write_npy_file(path, a);
    }
    case SmplxFileLayout::kT2mx: {
      T2MX_ASSIGN_OR_RETURN(NpzArchive a, make_t2mx_motion_npz(sequence));
      return write_npz_file(path, a, NpzCompression::kDeflate);
    }
    case SmplxFileLayout::kBvh:
      return Status::error(
          StatusCode::kInvalidArgument,
          "'%s': BVH needs a skeleton; write it with export_motion (motion_export.h)", path);
  }
  return Status::error(StatusCode::kInvalidArgument, "unknown SMPL-X file layout");
}

}  // namespace t2mx::exporter
