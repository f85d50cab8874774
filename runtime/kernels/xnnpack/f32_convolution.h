// XnnpackF32Convolution: XNNPACK's f32 convolution (convolution2d_nhwc_f32) serving as a stride-1
// conv1d without padding: height 1, width = time; the caller's input already holds whatever
// zero frames the convolution reads. XNNPACK's operator lifecycle as it is: create (packs its
// own copy of the weights), setup (binds the input, the output and the width; may allocate its
// indirection buffer), run (any number of times on the bound buffers; allocates nothing).
//
// The streaming decoders make one per convolution per session, inside an XnnpackArenaScope
// (xnnpack_memory.h), set it up once on the session's history buffer and then only run it.
#pragma once

#include "platform/thread_pool.h"
#include "runtime/core/result.h"

struct xnn_operator;

namespace t2mx::kernels::xnnpack {

struct F32Conv1dSpec {
  int in_channels = 0, out_channels = 0, kernel_size = 1, dilation = 1;
  const float* weights = nullptr;  // [out][kernel][in]: XNNPACK's OHWI with height 1
  const float* bias = nullptr;     // [out] or null
  // Frames of input one output reads.
  int span() const { return (kernel_size - 1) * dilation + 1; }
};

class XnnpackF32Convolution {
 public:
  // kInvalidArgument for a bad spec; XNNPACK's own failures (e.g. out of memory in a full
  // arena scope: kArenaExhausted) name the operator.
  static Result<XnnpackF32Convolution> create(const F32Conv1dSpec& spec);
  XnnpackF32Convolution(XnnpackF32Convolution&& other) noexcept;
  XnnpackF32Convolution& operator=(XnnpackF32Convolution&& other) noexcept;
  XnnpackF32Convolution(const XnnpackF32Convolution&) = delete;
  XnnpackF32Convolution& operator=(const XnnpackF32Convolution&) = delete;
  // Deletes the operator (a no-op for the memory of one made in an arena scope).
  ~XnnpackF32Convolution();

  // Binds x [width][in] -> y [width - span + 1][out]; width >= span. `pool` (may be null) is
  // the one run() will get.
  Status setup(const float* x, int width, float* y, platform::ThreadPool* pool);
  // Computes y from the current contents of x. Counts one dispatch on `pool`.
  Status run(platform::ThreadPool* pool) const;

 private:
  explicit XnnpackF32Convolution(xnn_operator* op, const F32Conv1dSpec& spec)
      : op_(op), spec_(spec) {}
  void release();
  xnn_operator* op_ = nullptr;
  F32Conv1dSpec spec_;
  bool set_up_ = false;
};

}  // namespace t2mx::kernels::xnnpack
