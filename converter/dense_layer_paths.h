// The GPT's and text encoder's dense layers with the converter's paths for them (the paths
// `--keep-float` matches and the report prints, e.g. "gpt.base_blocks.0.attn.query"), in the
// model's order: one list the accuracy report and the calibration both walk.
#pragma once

#include <string>
#include <vector>

#include "runtime/gpt/gpt_model.h"

namespace t2mx::converter {

struct NamedDenseLayer {
  std::string path;
  const gpt::DenseLayer* layer = nullptr;
};

std::vector<NamedDenseLayer> named_dense_layers(const gpt::GptModel& model);

// The layers that read one tensor and so must share one input quantization (the verifier's
// rule): a block's query, key and value read ln1's output. The group of `path` is its path with
// the last component cut for those three, the path itself for every other layer.
std::string input_group(const std::string& path);

}  // namespace t2mx::converter
