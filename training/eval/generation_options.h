// How the host generator samples (generate.h), torch-free so command-line code can fill it in
// without LibTorch headers.
#pragma once

#include <cstdint>

#include "training/eval/token_sampler.h"

namespace t2mx::eval {

struct GenerationOptions {
  SamplingOptions sampling;
  std::uint64_t seed = 0;
  int max_tokens = 0;  // 0: block_size - 1
};

}  // namespace t2mx::eval
