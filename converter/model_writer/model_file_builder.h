// FloatModel -> the .t2mx object tree (fb::ModelT): checks every size and value, quantizes each
// layer's weights to int8 per output channel and packs them for the runtime's kernels (or keeps
// them float where asked), and records what was done in the provenance. No LibTorch; the
// converter's `model` and `example` commands both end here, so one set of rules decides what a
// file holds.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "converter/model_writer/float_model.h"
#include "runtime/core/result.h"
#include "schemas/t2mx_model_generated.h"

namespace t2mx::converter {

// Layers that stay float: a glob over layer paths ('*' any run of characters, '?' one), e.g.
// "gpt.branches.*.head" or "modalities.body.decoder.conv_out", and the dtype they keep.
struct KeepFloat {
  std::string pattern;
  fb::DType dtype = fb::DType::FP32;  // FP32 or FP16
};

// A calibrated static input quantization for one int8 dense layer: real = scale * (q - zero_point).
struct StaticInput {
  float scale = 1.0f;
  std::int32_t zero_point = 0;
};

struct WriteOptions {
  // Every weight and table stays fp32: the file computes what the float model computes.
  bool fp32 = false;
  std::vector<KeepFloat> keep_float;
  // Int8 linear and conv layers (by path) that take a static input scale instead of dynamic
  // per-row ones. A path naming no linear or conv layer is an error.
  std::map<std::string, StaticInput> static_inputs;
  // What calibrated them, for the provenance (e.g. "mse ranges over 64 texts from FILE").
  std::string calibration;
};

// One weight tensor as written, for the summary and the accuracy report.
struct WrittenLayer {
  std::string path;  // e.g. "gpt.base_blocks.0.attn.query"
  fb::DType dtype = fb::DType::INT8;
  std::uint64_t parameters = 0;
};

struct BuiltModel {
  std::unique_ptr<fb::ModelT> model;
  std::vector<WrittenLayer> layers;
};

// Checks `source` (every vector's length against the sizes it states, values finite, heads
// dividing widths, a body modality and branch, K the same everywhere) and builds the file's tree.
// Errors: kInvalidArgument naming the tensor path at fault; a --keep-float pattern that matches
// no layer is an error too (a typo would otherwise keep nothing float, silently).
Result<BuiltModel> build_model_file(const FloatModel& source, const WriteOptions& options);

// CLIP's byte symbol `index` (0..255) as UTF-8: vocabulary entry `index` of a CLIP tokenizer.
std::string clip_byte_symbol(std::uint32_t index);

// The glob rule of KeepFloat::pattern (exposed for tests).
bool glob_matches(const std::string& pattern, const std::string& text);

}  // namespace t2mx::converter
