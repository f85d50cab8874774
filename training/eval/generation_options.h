// How the host generator samples (generate.h), torch-free so command-line code can fill it in
// without LibTorch headers.
#pragma once

#include <cstdint>

#include "runtime/gpt/token_sampler.h"

namespace t2mx::eval {

struct GenerationOptions {
  gpt::SamplingOptions sampling;  // the device's rules (min_tokens 1: no empty motion)
  std::uint64_t seed = 0;
  int max_tokens = 0;  // 0: block_size - 1
};

}  // namespace t2mx::eval
