// Calibration of static activation scales (see activation_calibration.h).
#include "converter/activation_calibration.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <unordered_map>

#include "converter/dense_layer_paths.h"
#include "runtime/gpt/gpt_session.h"
#include "runtime/gpt/token_sampler.h"
#include "runtime/session/motion_session.h"
#include "runtime/vq/streaming_decoder.h"

namespace t2mx::converter {
namespace {

// Pass 1 widens `h`'s range over x[0, n), pass 2 (`counting`) fills its bins.
void observe(ActivationHistogram& h, const float* x, std::size_t n, bool counting) {
  if (!counting) {
    for (std::size_t i = 0; i < n; ++i) {
      h.lo = std::min(h.lo, x[i]);
      h.hi = std::max(h.hi, x[i]);
    }
    return;
  }
  const double per_bin = ActivationHistogram::kBins / (double(h.hi) - h.lo);
  for (std::size_t i = 0; i < n; ++i) {
    const int bin = static_cast<int>((double(x[i]) - h.lo) * per_bin);
    h.counts[static_cast<std::size_t>(std::clamp(bin, 0, ActivationHistogram::kBins - 1))] += 1;
  }
  h.values += static_cast<long long>(n);
}

// Between the passes: a range that saw nothing or only zeros gets a width.
void start_counting(std::vector<ActivationHistogram>* histograms) {
  for (ActivationHistogram& h : *histograms) {
    if (!(h.hi > h.lo)) h.hi = h.lo + 1.0f;
  }
}

// The histograms that saw values, by path.
std::map<std::string, ActivationHistogram> by_path(const std::vector<std::string>& paths,
                                                   std::vector<ActivationHistogram>* histograms) {
  std::map<std::string, ActivationHistogram> out;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    if ((*histograms)[i].values > 0) out[paths[i]] = std::move((*histograms)[i]);
  }
  return out;
}

// Pass 1 records each layer's range, pass 2 fills the histograms over it: two greedy passes over
// the texts cost less than keeping every activation.
class InputObserver : public gpt::LayerObserver {
 public:
  explicit InputObserver(const gpt::GptModel& model) {
    for (const NamedDenseLayer& l : named_dense_layers(model)) {
      index_[l.layer] = paths_.size();
      paths_.push_back(l.path);
    }
    histograms_.resize(paths_.size());
    for (ActivationHistogram& h : histograms_) h.counts.assign(ActivationHistogram::kBins, 0.0);
  }

  void start_histograms() {
    counting_ = true;
    start_counting(&histograms_);
  }

  void on_layer(const gpt::DenseLayer& layer, const float* x, int rows, const float*) override {
    const auto found = index_.find(&layer);
    if (found == index_.end()) return;
    observe(histograms_[found->second], x, static_cast<std::size_t>(rows) * layer.in(), counting_);
  }

  std::map<std::string, ActivationHistogram> take() { return by_path(paths_, &histograms_); }

 private:
  std::unordered_map<const gpt::DenseLayer*, std::size_t> index_;
  std::vector<std::string> paths_;
  std::vector<ActivationHistogram> histograms_;
  bool counting_ = false;
};

// The same two passes over the decoders' convolutions, padding frames left out.
class ConvInputObserver : public vq::ConvObserver {
 public:
  ConvInputObserver(const vq::DecoderModel& decoder, const std::string& modality)
      : decoder_(decoder), paths_(decoder_conv_paths(decoder, modality)) {
    histograms_.resize(paths_.size());
    for (ActivationHistogram& h : histograms_) h.counts.assign(ActivationHistogram::kBins, 0.0);
  }
  void start_histograms() {
    counting_ = true;
    start_counting(&histograms_);
  }
  void on_conv(int conv, const float* x, int frames, const float*) override {
    const vq::DecoderConv& c = decoder_.convs()[static_cast<std::size_t>(conv)];
    observe(histograms_[static_cast<std::size_t>(conv)],
            x + static_cast<std::size_t>(c.left()) * c.in(),
            static_cast<std::size_t>(frames) * c.in(), counting_);
  }
  std::map<std::string, ActivationHistogram> take() { return by_path(paths_, &histograms_); }

 private:
  const vq::DecoderModel& decoder_;
  std::vector<std::string> paths_;
  std::vector<ActivationHistogram> histograms_;
  bool counting_ = false;
};

// Greedy generation of `text` with `observer` watching every layer the float session runs.
Status run_greedy(const gpt::GptModel& model, const std::string& text,
                  gpt::LayerObserver* observer) {
  T2MX_ASSIGN_OR_RETURN(gpt::GptSession session, gpt::GptSession::create(model, nullptr));
  session.set_layer_observer(observer);
  T2MX_RETURN_IF_ERROR(session.begin(text, nullptr));
  int input = -1;
  for (int t = 0; t < model.max_tokens(); ++t) {
    gpt::StepLogits logits;
    T2MX_RETURN_IF_ERROR(session.step(input, &logits));
    input = gpt::argmax_token(logits.branch[0], model.logits_count());
    if (input == model.end_token()) break;
  }
  return Status::success();
}

double bin_width(const ActivationHistogram& h) {
  return (double(h.hi) - h.lo) / ActivationHistogram::kBins;
}

}  // namespace

const char* range_method_name(RangeMethod method) {
  switch (method) {
    case RangeMethod::kMinMax:
      return "minmax";
    case RangeMethod::kPercentile:
      return "percentile";
    case RangeMethod::kMse:
      return "mse";
  }
  return "?";
}

bool parse_range_method(const std::string& text, RangeMethod* out) {
  for (RangeMethod m : {RangeMethod::kMinMax, RangeMethod::kPercentile, RangeMethod::kMse}) {
    if (text == range_method_name(m)) {
      *out = m;
      return true;
    }
  }
  return false;
}

StaticInput static_scale_for_range(float lo, float hi) {
  lo = std::min(lo, 0.0f);
  hi = std::max(hi, 0.0f);
  if (!(hi > lo)) hi = lo + 1.0f;
  StaticInput s;
  s.scale = static_cast<float>((double(hi) - lo) / 255.0);
  const double zero_point = std::nearbyint(-128.0 - double(lo) / s.scale);
  s.zero_point = static_cast<std::int32_t>(std::clamp(zero_point, -128.0, 127.0));
  return s;
}

double expected_quantization_mse(const ActivationHistogram& h, float lo, float hi) {
  const StaticInput s = static_scale_for_range(lo, hi);
  // The range the quantizer really represents, after the zero point's rounding.
  const double q_lo = s.scale * (-128.0 - s.zero_point), q_hi = s.scale * (127.0 - s.zero_point);
  const double rounding = double(s.scale) * s.scale / 12.0;
  const double width = bin_width(h);
  double error = 0.0, total = 0.0;
  for (int b = 0; b < ActivationHistogram::kBins; ++b) {
    const double n = h.counts[static_cast<std::size_t>(b)];
    if (n == 0.0) continue;
    const double centre = h.lo + (b + 0.5) * width;
    const double clip = centre < q_lo ? q_lo - centre : centre > q_hi ? centre - q_hi : 0.0;
    error += n * (clip > 0.0 ? clip * clip : rounding);
    total += n;
  }
  return total > 0.0 ? error / total : 0.0;
}

void choose_range(const ActivationHistogram& h, RangeMethod method, float* lo, float* hi) {
  *lo = h.lo;
  *hi = h.hi;
  double total = 0.0;
  for (double c : h.counts) total += c;
  if (total == 0.0) return;
  const double width = bin_width(h);
  if (method == RangeMethod::kPercentile) {
    constexpr double kTail = 1e-4;  // 0.01 % on each side
    double seen = 0.0;
    int first = 0, last = ActivationHistogram::kBins - 1;
    for (int b = 0; b < ActivationHistogram::kBins; ++b) {
      seen += h.counts[static_cast<std::size_t>(b)];
      if (seen > kTail * total) {
        first = b;
        break;
      }
    }
    seen = 0.0;
    for (int b = ActivationHistogram::kBins - 1; b >= 0; --b) {
      seen += h.counts[static_cast<std::size_t>(b)];
      if (seen > kTail * total) {
        last = b;
        break;
      }
    }
    *lo = std::min(0.0f, static_cast<float>(h.lo + first * width));
    *hi = std::max(0.0f, static_cast<float>(h.lo + (last + 1) * width));
  } else if (method == RangeMethod::kMse) {
    // Each end shrinks independently, so a one-sided distribution (after GELU) clips only where
    // it has a tail.
    constexpr int kSteps = 40;
    double best = expected_quantization_mse(h, h.lo, h.hi);
    for (int a = 0; a < kSteps; ++a) {
      for (int b = 0; b < kSteps; ++b) {
        const float l = static_cast<float>(h.lo * (1.0 - a / double(kSteps)));
        const float u = static_cast<float>(h.hi * (1.0 - b / double(kSteps)));
        const double e = expected_quantization_mse(h, l, u);
        if (e < best) {
          best = e;
          *lo = l;
          *hi = u;
        }
      }
    }
  }
}

Result<ActivationStatistics> observe_layer_inputs(const model::Model& float_model,
                                                  const std::vector<std::string>& texts) {
  if (texts.empty()) {
    return Status::error(StatusCode::kInvalidArgument, "calibration: no texts");
  }
  T2MX_ASSIGN_OR_RETURN(std::unique_ptr<session::MotionModel> motion,
                        session::MotionModel::prepare(float_model));
  InputObserver observer(motion->gpt());
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) observer.start_histograms();
    for (const std::string& text : texts) {
      T2MX_RETURN_IF_ERROR(run_greedy(motion->gpt(), text, &observer)
                               .with_context("calibration text '%s'", text.c_str()));
    }
  }
  ActivationStatistics stats;
  stats.samples = static_cast<int>(texts.size());
  stats.inputs = observer.take();
  return stats;
}

Result<ActivationStatistics> observe_conv_inputs(
    const model::Model& float_model, const std::vector<std::array<std::vector<int>, 3>>& motions) {
  if (motions.empty()) {
    return Status::error(StatusCode::kInvalidArgument, "calibration: no motions");
  }
  T2MX_ASSIGN_OR_RETURN(std::unique_ptr<session::MotionModel> motion,
                        session::MotionModel::prepare(float_model));
  const char* names[session::kParts] = {"body", "hand", "face"};
  ActivationStatistics stats;
  for (int p = 0; p < session::kParts; ++p) {
    const vq::DecoderModel* decoder = motion->decoder(static_cast<session::Part>(p));
    if (decoder == nullptr) continue;
    ConvInputObserver observer(*decoder, names[p]);
    for (int pass = 0; pass < 2; ++pass) {
      if (pass == 1) observer.start_histograms();
      for (std::size_t m = 0; m < motions.size(); ++m) {
        const std::vector<int>& tokens = motions[m][static_cast<std::size_t>(p)];
        if (tokens.empty()) continue;
        T2MX_RETURN_IF_ERROR(vq::reference_decode(*decoder, tokens.data(),
                                                  static_cast<int>(tokens.size()), &observer)
                                 .status()
                                 .with_context("calibration motion %zu (%s)", m, names[p]));
      }
    }
    for (auto& [path, h] : observer.take()) stats.inputs[path] = std::move(h);
  }
  stats.samples = static_cast<int>(motions.size());
  return stats;
}

std::map<std::string, StaticInput> static_input_scales(const ActivationStatistics& stats,
                                                       RangeMethod method) {
  std::map<std::string, StaticInput> out;
  for (const auto& [path, histogram] : stats.inputs) {
    float lo = 0.0f, hi = 0.0f;
    choose_range(histogram, method, &lo, &hi);
    out[path] = static_scale_for_range(lo, hi);
  }
  return out;
}

Result<std::vector<std::string>> read_calibration_texts(const std::string& path, int limit) {
  std::ifstream in(path);
  if (!in) return Status::error(StatusCode::kNotFound, "%s: cannot be read", path.c_str());
  std::vector<std::string> texts;
  std::string line;
  while (static_cast<int>(texts.size()) < limit && std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    texts.push_back(line);
  }
  if (in.bad()) return Status::error(StatusCode::kIoError, "%s: read failed", path.c_str());
  if (texts.empty()) {
    return Status::error(StatusCode::kInvalidArgument, "%s: no calibration text in it",
                         path.c_str());
  }
  return texts;
}

}  // namespace t2mx::converter
