// Invariant checks of the exporters' plain inputs.
#include "runtime/export/export_inputs.h"

#include <cmath>

namespace t2mx::exporter {
namespace {

bool all_finite(const std::vector<float>& values, std::size_t* bad) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      *bad = i;
      return false;
    }
  }
  return true;
}

}  // namespace

Status validate_skeleton(const ExportSkeleton& s) {
  std::size_t n = s.names.size();
  if (n == 0) return Status::error(StatusCode::kInvalidArgument, "skeleton has no joints");
  if (s.parents.size() != n || s.rest_positions.size() != n) {
    return Status::error(StatusCode::kInvalidArgument,
                         "skeleton has %zu names but %zu parents and %zu rest_positions", n,
                         s.parents.size(), s.rest_positions.size());
  }
  for (std::size_t j = 0; j < n; ++j) {
    const std::string& name = s.names[j];
    if (name.empty() || name.find_first_of(" \t\r\n{}") != std::string::npos) {
      return Status::error(StatusCode::kInvalidArgument,
                           "skeleton joint %zu: name '%s' is empty or has whitespace/braces", j,
                           name.c_str());
    }
    for (std::size_t k = 0; k < j; ++k) {
      if (s.names[k] == name) {
        return Status::error(StatusCode::kInvalidArgument,
                             "skeleton joint %zu: name '%s' repeats joint %zu", j, name.c_str(), k);
      }
    }
    int p = s.parents[j];
    if ((j == 0 && p != -1) || (j > 0 && (p < 0 || static_cast<std::size_t>(p) >= j))) {
      return Status::error(StatusCode::kInvalidArgument,
                           "skeleton joint %zu (%s): parent %d must be -1 for joint 0 and "
                           "earlier than the joint otherwise",
                           j, name.c_str(), p);
    }
    for (float v : s.rest_positions[j]) {
      if (!std::isfinite(v)) {
        return Status::error(StatusCode::kInvalidArgument,
                             "skeleton joint %zu (%s): rest_positions is not finite", j,
                             name.c_str());
      }
    }
  }
  return Status::success();
}

Status validate_animation(const ExportSkeleton& skeleton, const ExportAnimation& a) {
  std::size_t joints = skeleton.names.size();
  if (!(a.fps > 0.0f) || !std::isfinite(a.fps)) {
    return Status::error(StatusCode::kInvalidArgument, "animation fps %g is not positive", a.fps);
  }
  if (a.num_frames < 1) {
    return Status::error(StatusCode::kInvalidArgument, "animation has %d frames (needs >= 1)",
                         a.num_frames);
  }
  std::size_t frames = static_cast<std::size_t>(a.num_frames);
  if (a.local_rotations.size() != frames * joints * 9) {
    return Status::error(StatusCode::kInvalidArgument,
                         "animation local_rotations holds %zu floats, %zu frames x %zu joints x "
                         "9 need %zu",
                         a.local_rotations.size(), frames, joints, frames * joints * 9);
  }
  if (a.root_translations.size() != frames * 3) {
    return Status::error(StatusCode::kInvalidArgument,
                         "animation root_translations holds %zu floats, %zu frames need %zu",
                         a.root_translations.size(), frames, frames * 3);
  }
  std::size_t bad = 0;
  if (!all_finite(a.local_rotations, &bad)) {
    return Status::error(StatusCode::kInvalidArgument,
                         "animation local_rotations: frame %zu joint %zu is not finite",
                         bad / (joints * 9), bad / 9 % joints);
  }
  if (!all_finite(a.root_translations, &bad)) {
    return Status::error(StatusCode::kInvalidArgument,
                         "animation root_translations: frame %zu is not finite", bad / 3);
  }
  return Status::success();
}

Status validate_mesh(const ExportSkeleton& skeleton, const ExportMesh& m, int num_frames) {
  std::size_t v = m.num_vertices();
  if (v == 0 || m.positions.size() != v * 3) {
    return Status::error(StatusCode::kInvalidArgument,
                         "mesh positions holds %zu floats (needs a positive multiple of 3)",
                         m.positions.size());
  }
  if (!m.normals.empty() && m.normals.size() != v * 3) {
    return Status::error(StatusCode::kInvalidArgument, "mesh normals holds %zu floats, needs %zu",
                         m.normals.size(), v * 3);
  }
  if (m.indices.empty() || m.indices.size() % 3 != 0) {
    return Status::error(StatusCode::kInvalidArgument,
                         "mesh indices holds %zu entries (needs a positive multiple of 3)",
                         m.indices.size());
  }
  for (std::size_t i = 0; i < m.indices.size(); ++i) {
    if (m.indices[i] >= v) {
      return Status::error(StatusCode::kInvalidArgument,
                           "mesh indices[%zu] = %u is past %zu vertices", i, m.indices[i], v);
    }
  }
  if (m.joints.size() != v * 4 || m.weights.size() != v * 4) {
    return Status::error(StatusCode::kInvalidArgument,
                         "mesh joints/weights hold %zu/%zu entries, %zu vertices need %zu each",
                         m.joints.size(), m.weights.size(), v, v * 4);
  }
  std::size_t bad = 0;
  if (!all_finite(m.positions, &bad)) {
    return Status::error(StatusCode::kInvalidArgument, "mesh positions: vertex %zu is not finite",
                         bad / 3);
  }
  for (std::size_t i = 0; i < v; ++i) {
    float sum = 0.0f;
    for (int k = 0; k < 4; ++k) {
      float w = m.weights[i * 4 + static_cast<std::size_t>(k)];
      if (!(w >= 0.0f)) {
        return Status::error(StatusCode::kInvalidArgument,
                             "mesh weights: vertex %zu has a negative or NaN weight", i);
      }
      if (m.joints[i * 4 + static_cast<std::size_t>(k)] >= skeleton.names.size()) {
        return Status::error(StatusCode::kInvalidArgument,
                             "mesh joints: vertex %zu names joint %u of %zu", i,
                             m.joints[i * 4 + static_cast<std::size_t>(k)], skeleton.names.size());
      }
      sum += w;
    }
    if (std::fabs(sum - 1.0f) > 1e-3f) {
      return Status::error(StatusCode::kInvalidArgument,
                           "mesh weights: vertex %zu sums to %g, not 1", i, sum);
    }
  }
  for (std::size_t t = 0; t < m.morph_targets.size(); ++t) {
    if (m.morph_targets[t].deltas.size() != v * 3 || !all_finite(m.morph_targets[t].deltas, &bad)) {
      return Status::error(StatusCode::kInvalidArgument,
                           "mesh morph target %zu (%s): deltas must be %zu finite floats", t,
                           m.morph_targets[t].name.c_str(), v * 3);
    }
  }
  if (!m.morph_weights.empty() &&
      m.morph_weights.size() != static_cast<std::size_t>(num_frames) * m.morph_targets.size()) {
    return Status::error(StatusCode::kInvalidArgument,
                         "mesh morph_weights holds %zu floats, %d frames x %zu targets need %zu",
                         m.morph_weights.size(), num_frames, m.morph_targets.size(),
                         static_cast<std::size_t>(num_frames) * m.morph_targets.size());
  }
  if (!all_finite(m.morph_weights, &bad)) {
    return Status::error(StatusCode::kInvalidArgument, "mesh morph_weights[%zu] is not finite",
                         bad);
  }
  return Status::success();
}

}  // namespace t2mx::exporter
