// Static int8 input scales for the GPT's and text encoder's dense layers, calibrated on the
// float model's own activations (issue "int8 accuracy"): the --fp32 file is run greedily on
// calibration texts by the runtime, every dense layer's input is histogrammed, and a range rule
// turns each histogram into one scale and zero point (real = scale * (q - zero_point)).
//
// Range rules, compared by the converter on end-to-end token agreement:
// - minmax: the observed range, so nothing is clipped;
// - percentile: the 0.01 % and 99.99 % quantiles, so rare outliers are clipped;
// - mse: the range with the least expected squared error (clipping plus rounding) over the
//   histogram, searched on a grid of fractions of the observed range.
// Every range is widened to hold 0, so zero (padding, ReLU/GELU's floor) is exact.
//
// The decoders' convolutions are calibrated the same way on real motions (the validation split
// as the run's experts tokenise them): each convolution's input over the float file's
// reference decode, zero padding left out.
//
// Deterministic: the texts and motions are run in order on one thread, so the same inputs give
// the same scales and the same file.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "converter/model_writer/model_file_builder.h"
#include "runtime/core/result.h"
#include "runtime/model/model.h"

namespace t2mx::converter {

enum class RangeMethod { kMinMax, kPercentile, kMse };
const char* range_method_name(RangeMethod method);  // "minmax", "percentile", "mse"
bool parse_range_method(const std::string& text, RangeMethod* out);

// One layer's observed inputs: kBins equal bins over [lo, hi] (lo <= 0 <= hi).
struct ActivationHistogram {
  static constexpr int kBins = 2048;
  float lo = 0.0f, hi = 0.0f;
  std::vector<double> counts;  // kBins entries
  long long values = 0;
};

// The scale and zero point that map [lo, hi] (lo <= 0 <= hi; widened to hold 0 otherwise) onto
// [-128, 127] with 0 exact.
StaticInput static_scale_for_range(float lo, float hi);

// Expected squared error per value of quantizing the histogram's values with [lo, hi]:
// clipping error outside, scale^2 / 12 of rounding inside.
double expected_quantization_mse(const ActivationHistogram& histogram, float lo, float hi);

// The range `method` picks from `histogram`.
void choose_range(const ActivationHistogram& histogram, RangeMethod method, float* lo, float* hi);

// Every dense layer's input histogram (by converter layer path), from greedy generation of
// `texts` by `float_model` (the run converted --fp32). Errors: no texts, a model the runtime
// cannot run, a text it refuses (named).
struct ActivationStatistics {
  int samples = 0;  // texts or motions observed
  std::map<std::string, ActivationHistogram> inputs;
};
Result<ActivationStatistics> observe_layer_inputs(const model::Model& float_model,
                                                  const std::vector<std::string>& texts);

// Every decoder convolution's input histogram (by converter layer path), from the float file's
// reference decode of `motions` (per motion: body, hand, face codes; empty parts skipped).
// Errors: no motions, a model the runtime cannot run, a token out of range (named).
Result<ActivationStatistics> observe_conv_inputs(
    const model::Model& float_model, const std::vector<std::array<std::vector<int>, 3>>& motions);

// The static input scale of every observed layer by `method`.
std::map<std::string, StaticInput> static_input_scales(const ActivationStatistics& stats,
                                                       RangeMethod method);

// Calibration texts from a file: one per line, blank lines and lines starting with '#' skipped,
// at most `limit`. Errors: unreadable file, no text in it (both name the path).
Result<std::vector<std::string>> read_calibration_texts(const std::string& path, int limit);

}  // namespace t2mx::converter
