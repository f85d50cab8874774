// Conv1dInt8: an int8 1-D convolution over time as an operator (create -> run), for the VQ
// decoders. Activations [time][channels], weights [out][kernel][in]; semantics in
// int8_layer_spec.h. Ownership, allocation and threading as LinearInt8 (linear_int8.h).
#pragma once

#include <cstdint>
#include <optional>

#include "platform/thread_pool.h"
#include "runtime/core/result.h"
#include "runtime/kernels/dispatch.h"
#include "runtime/kernels/int8_layer_core.h"
#include "runtime/kernels/int8_layer_spec.h"

namespace t2mx::kernels {

class Conv1dInt8 {
 public:
  static Result<Conv1dInt8> create(const Conv1dInt8Spec& spec,
                                   Int8Backend backend = Int8Backend::kAuto);

  // Output rows for in_time input rows (conv1d_output_length); <= 0: input too short.
  int output_length(int in_time) const { return conv1d_output_length(spec_, in_time); }

  // x [in_time][in_channels] (+ kInt8InputPaddingBytes readable after the end);
  // y [output_length(in_time)][out_channels]. The output type must match spec.output.
  Status run(const std::int8_t* x, int in_time, float* y, platform::ThreadPool* pool) const;
  Status run(const std::int8_t* x, int in_time, std::int8_t* y, platform::ThreadPool* pool) const;

  const Conv1dInt8Spec& spec() const { return spec_; }
  Int8Backend backend() const { return backend_; }

 private:
  Conv1dInt8() = default;
  Status check(const std::int8_t* x, int in_time, const void* y, OutputType output) const;

  Conv1dInt8Spec spec_;
  Int8Backend backend_ = Int8Backend::kReference;
  std::optional<Int8LayerCore> core_;  // absent for the reference backend
};

}  // namespace t2mx::kernels
