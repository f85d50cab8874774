// HumanML3D 263 at 20 fps -> our 260-dim body feature at 30 fps, one source frame at a time:
// what humanml3d_to_body_features (humanml3d.h) does to a whole sequence, streamed so a T2M-GPT
// model's body can be generated on the device. A row is released as soon as no later source
// frame can change it (the resampling needs the source frames around row m + 1, the feature
// encoder the next row); finish() releases the rest. The rows are exactly the whole-sequence
// function's (it is this stream run over the sequence). No heap: the state is a few frames.
#pragma once

#include "runtime/core/status.h"
#include "runtime/motion/feature_layout.h"
#include "runtime/motion/humanml3d.h"
#include "runtime/motion/root_integrator.h"
#include "runtime/motion/rotation.h"

namespace t2mx::motion {

// One frame of recover_from_ric: the 22 joint positions (world, metres) and the root heading
// of `features` (263 values) from the root's state, which then advances to the next frame.
void humanml3d_recover_frame(const float* features, RootIntegrator* root,
                             float positions[kHumanMl3dJoints][3], float* heading);

class Humanml3dBodyStream {
 public:
  // Receives each released row (kBodyFeatureDim floats) in order.
  using RowSink = void (*)(void* context, const float* row);
  // The most rows one push() releases (30 / 20 fps rounds up to 2), and finish() (a source
  // frame's worth plus the one the last push held back).
  static constexpr int kMaxRowsPerPush = 2;
  static constexpr int kMaxRowsPerFinish = 3;

  Humanml3dBodyStream() { reset(); }
  // A new motion at the origin, facing +Z.
  void reset();
  // One source frame (263 raw, denormalised values). Errors: kInvalidArgument for a null or
  // non-finite frame (nothing is consumed).
  Status push(const float* features, RowSink sink, void* context);
  // The motion's end: releases the rows the last source frames still held (none with fewer
  // than 2 source frames in all). Pushing again continues the same timeline (a next
  // sentence), the root where it was.
  void finish(RowSink sink, void* context);

  long long frames_in() const { return frames_in_; }
  long long rows_out() const { return rows_out_; }

 private:
  struct Source {
    float positions[kHumanMl3dJoints][3];
    float heading;
    Quat rotations[kHumanMl3dJoints];  // [0] unused
  };
  struct Resampled {
    float positions[kHumanMl3dJoints][3];
    float local[kHumanMl3dJoints][9];
    float heading;
  };
  static constexpr int kRing = 4;
  const Source& source(long long t) const { return ring_[t % kRing]; }
  // Row m's joints at source time m * 20 / 30, between frames a and a + 1 (a at most `last_a`).
  void resample(long long m, long long last_a, Resampled* out) const;
  // Releases every row whose source frames are in (a at most last_a), or one row.
  void emit(long long last_a, RowSink sink, void* context);
  void release_row(long long last_a, RowSink sink, void* context);

  Source ring_[kRing];
  RootIntegrator root_;
  long long frames_in_ = 0;
  long long rows_out_ = 0;
  long long finished_at_ = -1;  // frames_in_ when finish() last ran (its rows are out)
};

}  // namespace t2mx::motion
