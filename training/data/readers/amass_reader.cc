// AMASS-style SMPL-X npz reader (see amass_reader.h). Files with `poses` go through
// runtime/export's amass_from_npz (smplx_motion_files.h); files with only AMASS's split keys
// are assembled here and turned to Y up by the same rotate_sequence_up_axis.
#include "training/data/readers/amass_reader.h"

#include <algorithm>
#include <utility>

#include "runtime/export/npz.h"
#include "runtime/export/smplx_motion_files.h"
#include "training/data/readers/npz_fields.h"
#include "training/data/readers/smplx_sample.h"

namespace t2mx::data {
namespace {

// The split-key form (root_orient, pose_body, optional pose_jaw / pose_eye / pose_hand, trans,
// optional betas / expression), still Z up.
Result<motion::SmplxSequence> sequence_from_split_keys(const exporter::NpzArchive& npz,
                                                       const std::string& path) {
  const char* rate_key =
      npz.find("mocap_frame_rate") != nullptr ? "mocap_frame_rate" : "mocap_framerate";
  if (npz.find(rate_key) == nullptr) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: key 'mocap_frame_rate' (or 'mocap_framerate') is missing",
                         path.c_str());
  }
  T2MX_ASSIGN_OR_RETURN(double fps, npz_scalar(npz, path, rate_key));
  T2MX_RETURN_IF_ERROR(check_npz_fps(fps, path, rate_key));
  int frames = 0;
  T2MX_ASSIGN_OR_RETURN(std::vector<float> root, npz_matrix(npz, path, "root_orient", 3, &frames));
  std::vector<float> full(static_cast<size_t>(frames) * 165, 0.0f);
  struct Part {
    const char* key;
    int width;
    int offset;  // in the full pose
    bool required;
  };
  for (const Part& part : {Part{"root_orient", 3, 0, true}, Part{"pose_body", 63, 3, true},
                           Part{"pose_jaw", 3, 66, false}, Part{"pose_eye", 6, 69, false},
                           Part{"pose_hand", 90, 75, false}}) {
    if (!part.required && npz.find(part.key) == nullptr) continue;
    int rows = 0;
    T2MX_ASSIGN_OR_RETURN(std::vector<float> values,
                          npz_matrix(npz, path, part.key, part.width, &rows));
    if (rows != frames) {
      return Status::error(StatusCode::kInvalidFile, "%s: key '%s' has %d rows, want %d",
                           path.c_str(), part.key, rows, frames);
    }
    for (int f = 0; f < frames; ++f) {
      std::copy(values.begin() + static_cast<size_t>(part.width) * f,
                values.begin() + static_cast<size_t>(part.width) * (f + 1),
                full.begin() + 165 * static_cast<size_t>(f) + part.offset);
    }
  }
  int rows = 0;
  T2MX_ASSIGN_OR_RETURN(std::vector<float> trans, npz_matrix(npz, path, "trans", 3, &rows));
  if (rows != frames) {
    return Status::error(StatusCode::kInvalidFile, "%s: key 'trans' has %d rows, want %d",
                         path.c_str(), rows, frames);
  }
  motion::SmplxSequence s;
  s.fps = static_cast<float>(fps);
  s.num_expression = 0;
  std::vector<float> expression;
  if (npz.find("expression") != nullptr) {
    T2MX_ASSIGN_OR_RETURN(expression,
                          npz_matrix(npz, path, "expression", 0, &rows, &s.num_expression));
    if (rows != frames || s.num_expression > motion::kMaxExpression) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: key 'expression' must be (%d, <= 100), got (%d, %d)", path.c_str(),
                           frames, rows, s.num_expression);
    }
  }
  if (npz.find("betas") != nullptr) {
    T2MX_ASSIGN_OR_RETURN(s.betas, npz_vector(npz, path, "betas"));
    if (s.betas.size() > static_cast<size_t>(motion::kMaxBetas)) s.betas.resize(motion::kMaxBetas);
  }
  s.frames.resize(frames);
  for (int f = 0; f < frames; ++f) {
    motion::SmplxFrame& frame = s.frames[f];
    motion::full_pose_to_frame(
        reinterpret_cast<const float(*)[3]>(full.data() + static_cast<size_t>(f) * 165), &frame);
    std::copy(trans.begin() + 3 * f, trans.begin() + 3 * f + 3, frame.translation);
    for (int e = 0; e < s.num_expression; ++e) {
      frame.expression[e] = expression[static_cast<size_t>(f) * s.num_expression + e];
    }
  }
  return s;
}

}  // namespace

Status read_amass_file(const std::string& path, const std::string& id,
                       const std::vector<std::string>& texts, const ReaderContext& context,
                       std::vector<MotionSample>* out) {
  T2MX_ASSIGN_OR_RETURN(exporter::NpzArchive npz, read_dataset_npz(path));
  return read_amass_archive(npz, path, id, texts, context, out);
}

Status read_amass_archive(const exporter::NpzArchive& npz, const std::string& path,
                          const std::string& id, const std::vector<std::string>& texts,
                          const ReaderContext& context, std::vector<MotionSample>* out) {
  const float no_pelvis[3] = {0.0f, 0.0f, 0.0f};
  const float* pelvis =
      context.canonical != nullptr ? context.canonical->rest_joints[0] : no_pelvis;
  motion::SmplxSequence sequence;
  if (npz.find("poses") != nullptr || npz.find("root_orient") == nullptr) {
    T2MX_ASSIGN_OR_RETURN(sequence, exporter::amass_from_npz(npz, pelvis, path.c_str()));
  } else {
    T2MX_ASSIGN_OR_RETURN(sequence, sequence_from_split_keys(npz, path));
    exporter::rotate_sequence_up_axis(&sequence, pelvis, /*to_z_up=*/false);
  }
  return append_smplx_sample(std::move(sequence), path, id, texts, context, out);
}

}  // namespace t2mx::data
