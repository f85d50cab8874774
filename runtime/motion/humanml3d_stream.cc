// The streamed HumanML3D 263 -> 260 body conversion (see humanml3d_stream.h).
#include "runtime/motion/humanml3d_stream.h"

#include <cmath>

#include "runtime/motion/body_feature.h"

namespace t2mx::motion {

void humanml3d_recover_frame(const float* in, RootIntegrator* root,
                             float positions[kHumanMl3dJoints][3], float* heading) {
  *heading = root->heading();
  float to_world[9];
  yaw_to_matrix(root->heading(), to_world);
  positions[0][0] = root->x();
  positions[0][1] = in[3];
  positions[0][2] = root->z();
  for (int j = 1; j < kHumanMl3dJoints; ++j) {
    rotate(to_world, in + kHumanMl3dPositionsSegment.offset + 3 * (j - 1), positions[j]);
    positions[j][0] += root->x();
    positions[j][2] += root->z();
  }
  root->advance(in);
}

void Humanml3dBodyStream::reset() {
  root_.reset();
  frames_in_ = rows_out_ = 0;
  finished_at_ = -1;
}

Status Humanml3dBodyStream::push(const float* in, RowSink sink, void* context) {
  if (in == nullptr) {
    return Status::error(StatusCode::kInvalidArgument, "humanml3d stream: frame is null");
  }
  for (int c = 0; c < kHumanMl3dDim; ++c) {
    if (!std::isfinite(in[c])) {
      return Status::error(StatusCode::kInvalidArgument,
                           "humanml3d stream: frame %lld, feature %d is not finite", frames_in_, c);
    }
  }
  Source& s = ring_[frames_in_ % kRing];
  humanml3d_recover_frame(in, &root_, s.positions, &s.heading);
  for (int j = 1; j < kHumanMl3dJoints; ++j) {
    float r[9];
    rotation_6d_to_matrix(in + kHumanMl3dRotationsSegment.offset + 6 * (j - 1), r);
    s.rotations[j] = matrix_to_quat(r);
  }
  ++frames_in_;
  // While frames keep coming, interpolation never needs to clamp: a <= frames_in_ - 2.
  emit(frames_in_ - 2, sink, context);
  return Status::success();
}

void Humanml3dBodyStream::finish(RowSink sink, void* context) {
  if (frames_in_ < 2 || finished_at_ == frames_in_) return;
  finished_at_ = frames_in_;
  // humanml3d_body_frames_at_30fps of the frames so far: rows whose next row still lies in
  // [0, (n - 1) / 20 s].
  const long long rows = (frames_in_ - 1) * 3 / 2;
  while (rows_out_ < rows) release_row(frames_in_ - 2, sink, context);
}

void Humanml3dBodyStream::emit(long long last_a, RowSink sink, void* context) {
  // Row m needs rows m and m + 1 resampled, each from frames a and a + 1 of its time.
  while (static_cast<long long>(std::floor((rows_out_ + 1) * (kHumanMl3dFps / kFeatureFps))) <=
         last_a) {
    release_row(last_a, sink, context);
  }
}

void Humanml3dBodyStream::release_row(long long last_a, RowSink sink, void* context) {
  Resampled now, next;
  resample(rows_out_, last_a, &now);
  resample(rows_out_ + 1, last_a, &next);
  const BodyFrameJoints a{now.positions, now.heading, now.local};
  const BodyFrameJoints b{next.positions, next.heading, next.local};
  float row[kBodyFeatureDim];
  encode_body_frame(a, b, row);
  sink(context, row);
  ++rows_out_;
}

void Humanml3dBodyStream::resample(long long m, long long last_a, Resampled* out) const {
  const double u = m * (kHumanMl3dFps / kFeatureFps);
  long long a = static_cast<long long>(std::floor(u));
  if (a > last_a) a = last_a;
  const float w = static_cast<float>(u - a);
  const Source& sa = source(a);
  const Source& sb = source(a + 1);
  for (int j = 0; j < kHumanMl3dJoints; ++j) {
    for (int i = 0; i < 3; ++i) {
      out->positions[j][i] = sa.positions[j][i] + w * (sb.positions[j][i] - sa.positions[j][i]);
    }
    if (j == 0) {
      set_identity(out->local[0]);
    } else {
      quat_to_matrix(quat_slerp(sa.rotations[j], sb.rotations[j], w), out->local[j]);
    }
  }
  out->heading = sa.heading + w * (sb.heading - sa.heading);
}

}  // namespace t2mx::motion
