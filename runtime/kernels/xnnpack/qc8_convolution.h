// XnnpackQc8Convolution: XNNPACK's per-channel int8 convolution (convolution2d_nhwc_qc8,
// the only per-channel int8 operator of Debian's 2022-02-16 XNNPACK) serving as a conv1d
// (height 1, width = time) and as a linear layer (a 1x1 convolution, batch = rows).
// Static per-tensor input, int8 output only: that is all the operator supports.
//
// Owns the XNNPACK operator (which holds its own packed copy of the weights). run() sets
// the operator up and runs it, so one instance must not run on two threads at once. Setup
// allocates only when the input width (time) differs from the last run (XNNPACK rebuilds
// its indirection buffer); a linear layer never needs one.
#pragma once

#include <cstdint>

#include "platform/thread_pool.h"
#include "runtime/core/result.h"
#include "runtime/kernels/int8_layer_spec.h"

struct xnn_operator;

namespace t2mx::kernels::xnnpack {

class XnnpackQc8Convolution {
 public:
  static Result<XnnpackQc8Convolution> create(const Conv1dInt8Spec& spec);
  XnnpackQc8Convolution(XnnpackQc8Convolution&& other) noexcept : op_(other.op_) {
    other.op_ = nullptr;
  }
  XnnpackQc8Convolution& operator=(XnnpackQc8Convolution&& other) noexcept {
    if (this != &other) {
      release();
      op_ = other.op_;
      other.op_ = nullptr;
    }
    return *this;
  }
  XnnpackQc8Convolution(const XnnpackQc8Convolution&) = delete;
  ~XnnpackQc8Convolution();

  // x [batch][width][in] -> y [batch][out_width][out]; x needs kInt8InputPaddingBytes of
  // readable slack. A linear layer: batch = rows, width = 1. Counts one dispatch on `pool`
  // (XNNPACK parallelizes an operator run in one pthreadpool call).
  Status run(const std::int8_t* x, int batch, int width, std::int8_t* y,
             platform::ThreadPool* pool) const;

 private:
  explicit XnnpackQc8Convolution(xnn_operator* op) : op_(op) {}
  void release();
  xnn_operator* op_ = nullptr;
};

}  // namespace t2mx::kernels::xnnpack
