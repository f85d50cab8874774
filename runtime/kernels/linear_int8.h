// LinearInt8: an int8 linear layer as an operator, in XNNPACK's lifecycle. create() checks
// the spec, picks a backend through the dispatch point (dispatch.h) and packs the weights
// (allocation happens here only); run() computes over caller buffers with NO heap
// allocation and returns a Status for bad arguments. Semantics: int8_layer_spec.h.
//
// Ownership: the operator owns its packed weights; the spec's pointers (weights, scales,
// biases) are borrowed and must outlive it (the reference backend reads them directly).
// run() is const and safe to call from several threads at once, except with the kXnnpack
// backend (XNNPACK's setup writes into the operator).
#pragma once

#include <cstdint>
#include <optional>

#include "platform/thread_pool.h"
#include "runtime/core/result.h"
#include "runtime/kernels/dispatch.h"
#include "runtime/kernels/int8_layer_core.h"
#include "runtime/kernels/int8_layer_spec.h"

namespace t2mx::kernels {

class LinearInt8 {
 public:
  // backend kAuto: choose_linear_backend(spec). A named backend that this CPU, build or
  // mode cannot serve is an error (kFailedPrecondition / kInvalidArgument).
  static Result<LinearInt8> create(const LinearInt8Spec& spec,
                                   Int8Backend backend = Int8Backend::kAuto);

  // fp32 output. x [rows][in_features] (+ kInt8InputPaddingBytes readable after the end);
  // row_scales [rows] for dynamic input, null for static input; y [rows][out_features].
  // pool: null runs on the calling thread.
  Status run(const std::int8_t* x, const float* row_scales, int rows, float* y,
             platform::ThreadPool* pool) const;
  // int8 output (static input, spec.output == kInt8).
  Status run(const std::int8_t* x, int rows, std::int8_t* y, platform::ThreadPool* pool) const;

  // Output blocks of 16 channels (the unit run_blocks splits work in).
  int blocks() const { return (spec_.out_features + 15) / 16; }
  // fp32 output channels [16 * block_begin, 16 * block_end) of every row, on the calling thread,
  // so a caller can run several layers' blocks in one dispatch (a GPT step's query, key and
  // value). Arguments as run(); not for the XNNPACK backend (kFailedPrecondition).
  Status run_blocks(const std::int8_t* x, const float* row_scales, int rows, float* y,
                    int block_begin, int block_end) const;

  const LinearInt8Spec& spec() const { return spec_; }
  Int8Backend backend() const { return backend_; }

 private:
  LinearInt8() = default;
  Status check(const std::int8_t* x, const float* row_scales, int rows, const void* y,
               OutputType output) const;

  LinearInt8Spec spec_;
  Int8Backend backend_ = Int8Backend::kReference;
  std::optional<Int8LayerCore> core_;  // absent for the reference backend
};

}  // namespace t2mx::kernels
