// AMASS-style SMPL-X npz reader (see amass_reader.h).
#include "training/data/readers/amass_reader.h"

#include <algorithm>

#include "runtime/export/npz.h"
#include "runtime/motion/rotation.h"
#include "training/data/readers/modality_detection.h"
#include "training/data/readers/npz_fields.h"

namespace t2mx::data {
namespace {

// Z up -> Y up: rotation by -90 degrees about X, (x, y, z) -> (x, z, -y).
constexpr float kZUpToYUp[9] = {1, 0, 0, 0, 0, 1, 0, -1, 0};

void copy3(const float* src, float* dst) {
  std::copy(src, src + 3, dst);
}

}  // namespace

Status read_amass_file(const std::string& path, const std::string& id,
                       const std::vector<std::string>& texts, const ReaderContext& context,
                       std::vector<MotionSample>* out) {
  T2MX_ASSIGN_OR_RETURN(exporter::NpzArchive npz, exporter::read_npz_file(path.c_str()));
  return read_amass_archive(npz, path, id, texts, context, out);
}

Status read_amass_archive(const exporter::NpzArchive& npz, const std::string& path,
                          const std::string& id, const std::vector<std::string>& texts,
                          const ReaderContext& context, std::vector<MotionSample>* out) {
  double fps = 0.0;
  const char* rate_key =
      npz.find("mocap_framerate") != nullptr ? "mocap_framerate" : "mocap_frame_rate";
  if (npz.find(rate_key) == nullptr) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: key 'mocap_framerate' (or 'mocap_frame_rate') is missing",
                         path.c_str());
  }
  T2MX_ASSIGN_OR_RETURN(fps, npz_scalar(npz, path, rate_key));
  if (!(fps > 0.0) || fps > 1000.0) {
    return Status::error(StatusCode::kInvalidFile, "%s: key '%s' is %g, want (0, 1000] fps",
                         path.c_str(), rate_key, fps);
  }

  int frames = 0;
  std::vector<float> full;  // (T, 55 * 3), SMPL-X order, zeros where the file has nothing
  if (npz.find("poses") != nullptr) {
    int width = 0;
    T2MX_ASSIGN_OR_RETURN(std::vector<float> poses,
                          npz_matrix(npz, path, "poses", 0, &frames, &width));
    if (width != 165 && width != 156) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: key 'poses' has %d columns, want 165 (SMPL-X) or 156 (SMPL+H)",
                           path.c_str(), width);
    }
    full.assign(static_cast<size_t>(frames) * 165, 0.0f);
    for (int f = 0; f < frames; ++f) {
      const float* src = poses.data() + static_cast<size_t>(f) * width;
      float* dst = full.data() + static_cast<size_t>(f) * 165;
      if (width == 165) {
        std::copy(src, src + 165, dst);
      } else {  // SMPL+H: global + 21 body, then the hands (SMPL-X joints 25..54)
        std::copy(src, src + 66, dst);
        std::copy(src + 66, src + 156, dst + 75);
      }
    }
  } else {
    T2MX_ASSIGN_OR_RETURN(std::vector<float> root,
                          npz_matrix(npz, path, "root_orient", 3, &frames));
    int rows = 0;
    T2MX_ASSIGN_OR_RETURN(std::vector<float> body, npz_matrix(npz, path, "pose_body", 63, &rows));
    if (rows != frames) {
      return Status::error(StatusCode::kInvalidFile, "%s: key 'pose_body' has %d rows, want %d",
                           path.c_str(), rows, frames);
    }
    full.assign(static_cast<size_t>(frames) * 165, 0.0f);
    for (int f = 0; f < frames; ++f) {
      std::copy(root.begin() + 3 * f, root.begin() + 3 * f + 3, full.begin() + 165 * f);
      std::copy(body.begin() + 63 * f, body.begin() + 63 * f + 63, full.begin() + 165 * f + 3);
    }
    struct Optional {
      const char* key;
      int width;
      int offset;  // in the full pose
    };
    for (const Optional& o : {Optional{"pose_jaw", 3, 66}, Optional{"pose_eye", 6, 69},
                              Optional{"pose_hand", 90, 75}}) {
      if (npz.find(o.key) == nullptr) continue;
      T2MX_ASSIGN_OR_RETURN(std::vector<float> part, npz_matrix(npz, path, o.key, o.width, &rows));
      if (rows != frames) {
        return Status::error(StatusCode::kInvalidFile, "%s: key '%s' has %d rows, want %d",
                             path.c_str(), o.key, rows, frames);
      }
      for (int f = 0; f < frames; ++f) {
        std::copy(part.begin() + static_cast<size_t>(o.width) * f,
                  part.begin() + static_cast<size_t>(o.width) * (f + 1),
                  full.begin() + 165 * f + o.offset);
      }
    }
  }
  if (frames < 2) {
    return Status::error(StatusCode::kInvalidFile, "%s: %d frames, need at least 2", path.c_str(),
                         frames);
  }
  int rows = 0;
  T2MX_ASSIGN_OR_RETURN(std::vector<float> trans, npz_matrix(npz, path, "trans", 3, &rows));
  if (rows != frames) {
    return Status::error(StatusCode::kInvalidFile, "%s: key 'trans' has %d rows, want %d",
                         path.c_str(), rows, frames);
  }
  std::vector<float> expression;
  int num_expression = 0;
  if (npz.find("expression") != nullptr) {
    T2MX_ASSIGN_OR_RETURN(expression,
                          npz_matrix(npz, path, "expression", 0, &rows, &num_expression));
    if (rows != frames || num_expression > motion::kMaxExpression) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: key 'expression' must be (%d, <= 100), got (%d, %d)", path.c_str(),
                           frames, rows, num_expression);
    }
  }

  MotionSample sample;
  sample.id = id;
  sample.source = context.source;
  sample.quality = context.quality;
  sample.texts = texts;
  sample.smplx.fps = static_cast<float>(fps);
  sample.smplx.num_expression = num_expression > 0 ? num_expression : motion::kDefaultExpression;
  if (npz.find("betas") != nullptr) {
    T2MX_ASSIGN_OR_RETURN(sample.smplx.betas, npz_vector(npz, path, "betas"));
    if (sample.smplx.betas.size() > static_cast<size_t>(motion::kMaxBetas)) {
      return Status::error(StatusCode::kInvalidFile, "%s: key 'betas' has %zu values, max 300",
                           path.c_str(), sample.smplx.betas.size());
    }
  }
  sample.smplx.frames.resize(frames);
  for (int f = 0; f < frames; ++f) {
    motion::SmplxFrame& frame = sample.smplx.frames[f];
    motion::full_pose_to_frame(
        reinterpret_cast<const float(*)[3]>(full.data() + static_cast<size_t>(f) * 165), &frame);
    // Z up -> Y up on the root: R' = W R, t' = W t.
    float root[9];
    float turned[9];
    motion::axis_angle_to_matrix(frame.global_orient, root);
    motion::multiply(kZUpToYUp, root, turned);
    motion::matrix_to_axis_angle(turned, frame.global_orient);
    float t[3];
    copy3(trans.data() + 3 * f, t);
    motion::rotate(kZUpToYUp, t, frame.translation);
    for (int e = 0; e < num_expression; ++e) {
      frame.expression[e] = expression[static_cast<size_t>(f) * num_expression + e];
    }
  }
  sample.modalities = detect_moving_modalities(sample.smplx);
  sample.modalities.body = true;
  out->push_back(std::move(sample));
  return Status::ok();
}

}  // namespace t2mx::data
