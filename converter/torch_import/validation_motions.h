// The validation motions of a packed dataset, tokenised by a run's own experts (LibTorch, eval
// mode, whole motions as the GPT stage tokenises them): what the accuracy report decodes with
// the float and the int8 file to measure the decoders on real motion (`--report --data`).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "runtime/core/result.h"

namespace t2mx::converter {

struct ValidationMotions {
  // Per motion: body, hand and face codes (empty for a part the motion lacks or the run has no
  // expert for). Only motions with a body.
  std::vector<std::array<std::vector<int>, 3>> motions;
  std::string source;  // e.g. "40 validation motions of synth.t2mxdata"
};

// Up to `limit` body-bearing samples of the val split, in file order. Errors: the dataset's or
// the checkpoints' (named), a dataset whose feature sizes are not the experts', no validation
// motion.
Result<ValidationMotions> validation_motions(const std::string& run_dir,
                                             const std::string& data_path, int limit);

}  // namespace t2mx::converter
