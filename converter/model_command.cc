// `t2mx-convert model --run RUN_DIR -o MODEL.t2mx [...]`: a trained run folder (t2mx-train all,
// or t2mx-train import-t2mgpt) -> one .t2mx the runtime loads. Reads the checkpoints with
// LibTorch (converter/torch_import), quantizes and packs (converter/model_writer), verifies the
// bytes with the runtime's own loader, and only then writes the file (atomically: nothing is
// left behind on failure, an existing file stays as it was).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "converter/accuracy_report.h"
#include "converter/activation_calibration.h"
#include "converter/dense_layer_paths.h"
#include "converter/model_writer/model_file_builder.h"
#include "converter/model_writer/model_serializer.h"
#include "converter/torch_import/run_reader.h"
#include "converter/torch_import/validation_motions.h"
#include "platform/atomic_file.h"
#include "runtime/export/json_text.h"
#include "runtime/model/model.h"
#include "runtime/model/tensor_view.h"
#include "training/data/packed/packed_dataset.h"

namespace t2mx::converter {
namespace {

void print_help() {
  std::printf(
      "usage: t2mx-convert model --run RUN_DIR -o MODEL.t2mx [options]\n"
      "Converts a trained run folder (t2mx-train all / gpt, or t2mx-train import-t2mgpt) into\n"
      "one .t2mx model file: the VQ decoders, codebooks and normalisation statistics of the\n"
      "experts, the GPT (input table folded, base and branches), the text encoder and its\n"
      "tokenizer merges. Weights int8 per output channel, packed for the runtime's kernels;\n"
      "activations quantized per row at run time (no calibration needed), or with static\n"
      "scales calibrated on texts (--activations).\n"
      "\n"
      "  --run DIR               the run folder (vq_body.ckpt, vq_hand/face.ckpt, gpt.ckpt)\n"
      "  -o, --output FILE       the model file to write\n"
      "  --clip FILE             CLIP text tower as TorchScript, for runs without a trained\n"
      "                          text encoder (frozen CLIP, imported T2M-GPT)\n"
      "  --fp32                  keep every weight fp32 (the float model's values exactly)\n"
      "  --keep-float PATTERN    keep the layers matching PATTERN (glob over layer paths such\n"
      "                          as gpt.branches.*.head) in fp32; PATTERN=fp16 keeps them fp16;\n"
      "                          repeatable\n"
      "  --skeleton S            canonical skeleton the features were computed on:\n"
      "                          standin-design (default; t2mx-train data synth) or a\n"
      "                          .t2mxrig (t2mx-train data import --rig)\n"
      "  --merges FILE           CLIP merge file the text encoder was trained with (default:\n"
      "                          the shipped assets/clip/bpe_simple_vocab_16e6.txt.gz)\n"
      "  --threads N             LibTorch threads (the file does not depend on them)\n"
      "  --report FILE           measure what int8 costs against the float model (the run\n"
      "                          converted --fp32), both on the runtime's kernels: per GPT\n"
      "                          branch greedy-token agreement and KL (first 16 steps, whole\n"
      "                          sequences), per decoder MPJPE and rotation error; writes\n"
      "                          FILE (JSON) and prints a table\n"
      "  --report-prompts N      prompts the report runs, in the synthetic benchmark's\n"
      "                          phrasing (default 120)\n"
      "  --min-sqnr DB           with --report: int8 layers (dense and decoder convolutions)\n"
      "                          whose output SQNR is below DB\n"
      "                          (default 30) are kept fp16, and named in the report\n"
      "  --sensitivity           with --report: each int8 dense layer's end-to-end effect,\n"
      "                          measured on a file with only that layer int8 (greedy-token\n"
      "                          agreement over the first 16 steps); one conversion per layer\n"
      "  --activations A         dynamic (default): every int8 layer scales its input per row\n"
      "                          at run time; static: the GPT's and text encoder's int8 layers\n"
      "                          take one calibrated scale and zero point each; auto: static\n"
      "                          only for the layers where it measures at least as accurate\n"
      "                          (SQNR) as dynamic. static and auto need calibration texts and\n"
      "                          keep the range rule (and, for auto, dynamic) with the best\n"
      "                          greedy-token agreement over the --report-prompts prompts\n"
      "  --calib FILE            calibration texts, one per line ('#' lines skipped)\n"
      "  --data PACKED           a packed dataset (t2mx-train data synth / import) whose\n"
      "                          validation split the run holds none of: its captions\n"
      "                          calibrate (without --calib), its motions, tokenised by the\n"
      "                          run's experts, are what --report measures the decoders on\n"
      "  --report-motions N      validation motions the report decodes (default 100)\n"
      "  --calib-texts N         at most N calibration texts (default 64)\n"
      "  --calib-method M        minmax, percentile (0.01 %% / 99.99 %%), mse, or best\n"
      "                          (default: try the three, keep the best agreement)\n"
      "  --json                  print a JSON summary on stdout\n"
      "Exit status: 0 written, 1 conversion failed (nothing written), 2 usage error (also\n"
      "when the run needs an option: --clip for a frozen-CLIP run).\n");
}

int usage_error(const std::string& message) {
  std::fprintf(stderr, "t2mx-convert model: %s (see --help)\n", message.c_str());
  return 2;
}

std::string summary_json(const std::string& output, std::size_t bytes, const FloatModel& model,
                         const BuiltModel& built, double seconds) {
  using exporter::json_string;
  std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> per_dtype;  // layers, params
  std::string layers = "[";
  for (const WrittenLayer& l : built.layers) {
    auto& t = per_dtype[model::dtype_name(l.dtype)];
    t.first += 1;
    t.second += l.parameters;
    if (layers.size() > 1) layers += ",";
    layers += "{\"path\":" + json_string(l.path) +
              ",\"dtype\":" + json_string(model::dtype_name(l.dtype)) +
              ",\"parameters\":" + std::to_string(l.parameters) + "}";
  }
  layers += "]";
  std::string totals = "{";
  for (const auto& [dtype, t] : per_dtype) {
    if (totals.size() > 1) totals += ",";
    totals += json_string(dtype) + ":{\"layers\":" + std::to_string(t.first) +
              ",\"parameters\":" + std::to_string(t.second) + "}";
  }
  totals += "}";
  std::string sources = "[";
  for (const FloatSource& s : model.sources) {
    if (sources.size() > 1) sources += ",";
    sources += "{\"role\":" + json_string(s.role) + ",\"path\":" + json_string(s.path) +
               ",\"sha256\":" + json_string(s.sha256) + "}";
  }
  sources += "]";
  std::string modalities = "[";
  for (const FloatModality& m : model.modalities) {
    if (modalities.size() > 1) modalities += ",";
    modalities += "{\"kind\":" + json_string(model::modality_name(m.kind)) +
                  ",\"feature_dim\":" + std::to_string(m.feature_dim) +
                  ",\"codebook_size\":" + std::to_string(m.codebook_size) + "}";
  }
  modalities += "]";
  std::string branches = "[";
  for (const FloatGptBranch& b : model.gpt.branches) {
    if (branches.size() > 1) branches += ",";
    branches += json_string(b.name);
  }
  branches += "]";
  char timing[64];
  std::snprintf(timing, sizeof timing, "%.3f", seconds);
  return "{\"output\":" + json_string(output) + ",\"bytes\":" + std::to_string(bytes) +
         ",\"fps\":" + std::to_string(model.fps) +
         ",\"max_tokens\":" + std::to_string(model.max_tokens) + ",\"modalities\":" + modalities +
         ",\"branches\":" + branches + ",\"totals_per_dtype\":" + totals + ",\"layers\":" + layers +
         ",\"sources\":" + sources + ",\"seconds\":" + timing + "}\n";
}

// `text` as a whole decimal integer in [low, high], or false.
bool parse_int_in(const std::string& text, long low, long high, int* out) {
  char* end = nullptr;
  const long n = std::strtol(text.c_str(), &end, 10);
  if (end == text.c_str() || *end != '\0' || n < low || n > high) return false;
  *out = static_cast<int>(n);
  return true;
}

// The bytes in a 64-byte aligned copy (weights are used in place), loaded and verified.
struct VerifiedCopy {
  explicit VerifiedCopy(const std::vector<std::uint8_t>& bytes)
      : storage(bytes.size() + 64),
        model(model::Model::load_from_bytes(aligned(bytes), bytes.size())) {}
  const std::uint8_t* aligned(const std::vector<std::uint8_t>& bytes) {
    std::uint8_t* at =
        storage.data() + (64 - reinterpret_cast<std::uintptr_t>(storage.data()) % 64) % 64;
    std::memcpy(at, bytes.data(), bytes.size());
    return at;
  }
  std::vector<std::uint8_t> storage;
  Result<model::Model> model;
};

// A model file built from `source`: the builder's result, its bytes, and those bytes loaded
// and verified by the runtime's own loader (which judges them before anything reaches the disk).
struct BuiltFile {
  std::unique_ptr<BuiltModel> built;
  std::vector<std::uint8_t> bytes;
  std::unique_ptr<VerifiedCopy> loaded;
};

// Builds, serializes and verifies; on failure says why on stderr (`what` names the model).
bool build_verified(const FloatModel& source, const WriteOptions& write, const char* what,
                    BuiltFile* out) {
  Result<BuiltModel> built = build_model_file(source, write);
  if (!built.ok()) {
    std::fprintf(stderr, "t2mx-convert model: %s%s\n", what, built.status().message());
    return false;
  }
  out->built = std::make_unique<BuiltModel>(std::move(built).value());
  out->bytes = serialize_model(*out->built->model);
  out->loaded = std::make_unique<VerifiedCopy>(out->bytes);
  if (!out->loaded->model.ok()) {
    std::fprintf(stderr, "t2mx-convert model: %sthe converted model is invalid: %s\n", what,
                 out->loaded->model.status().message());
    return false;
  }
  return true;
}

WriteOptions float_fp32_options() {
  WriteOptions w;
  w.fp32 = true;
  return w;
}

// Builds, verifies and measures one candidate file against the float model; on failure says
// why on stderr, prefixed by `what`.
bool measure_file(const FloatModel& source, const model::Model& float_model,
                  const WriteOptions& write, const AccuracyOptions& options,
                  const std::string& what, AccuracyReport* out) {
  BuiltFile f;
  if (!build_verified(source, write, what.c_str(), &f)) return false;
  Result<AccuracyReport> r = measure_accuracy(float_model, *f.loaded->model, options);
  if (!r.ok()) {
    std::fprintf(stderr, "t2mx-convert model: %s%s\n", what.c_str(), r.status().message());
    return false;
  }
  *out = std::move(r).value();
  return true;
}

// The lowest SQNR of each input group (a block's query, key and value read one tensor).
std::map<std::string, double> group_sqnr(const AccuracyReport& report) {
  std::map<std::string, double> out;
  for (const LayerSqnr& l : report.layers) {
    if (!l.int8 || l.values == 0) continue;
    const std::string group = input_group(l.path);
    const auto found = out.find(group);
    out[group] = found == out.end() ? l.sqnr_db : std::min(found->second, l.sqnr_db);
  }
  return out;
}

// One half of --activations static|auto: the text encoder and GPT ("gpt": candidates measured
// by greedy agreement on the report's prompts), or the decoders ("decoders": by body + hand
// MPJPE on the validation motions).
struct CalibrationScope {
  const char* name;
  AccuracyOptions options;  // what a candidate is measured on
  // A beats b (ties go to the earlier candidate).
  bool (*better)(const CalibrationCandidate& a, const CalibrationCandidate& b);
};

bool better_agreement(const CalibrationCandidate& a, const CalibrationCandidate& b) {
  return a.agreement_first > b.agreement_first ||
         (a.agreement_first == b.agreement_first && a.agreement_whole > b.agreement_whole);
}

bool lower_decoder_error(const CalibrationCandidate& a, const CalibrationCandidate& b) {
  return a.decoder_error_mm < b.decoder_error_mm;
}

// A candidate's figures: its static layers among the scope's (`stats`), and the report's.
CalibrationCandidate summarize(const CalibrationScope& scope, const std::string& method,
                               const ActivationStatistics& stats, const WriteOptions& write,
                               const AccuracyReport& report) {
  CalibrationCandidate c;
  c.scope = scope.name;
  c.method = method;
  for (const auto& [path, input] : write.static_inputs) c.static_layers += stats.inputs.count(path);
  c.min_sqnr_db = min_layer_sqnr(report);
  if (c.scope == "decoders") {  // measured on one prompt: its agreement says nothing
    c.decoder_error_mm = 0.0;
    for (const DecoderAccuracy& d : report.decoders) {
      if (d.mpjpe_mm > 0) c.decoder_error_mm += d.mpjpe_mm;
    }
  } else {
    c.agreement_first = mean_agreement_first(report);
    c.agreement_whole = mean_agreement_whole(report);
  }
  return c;
}

// Calibrates the layers of `stats` (one scope): one candidate file per range rule (auto:
// static only for the input groups whose SQNR it does not lower, and dynamic everywhere as a
// candidate too), each measured, the best (scope.better) left in `write` on top of what it
// already holds. False after saying why on stderr.
bool choose_scales(const FloatModel& source, const model::Model& float_model,
                   const ActivationStatistics& stats, const CalibrationScope& scope, bool per_layer,
                   const std::vector<RangeMethod>& methods, bool terminal, WriteOptions* write,
                   std::vector<CalibrationCandidate>* candidates) {
  const std::size_t first = candidates->size();
  std::vector<WriteOptions> writes;
  AccuracyReport dynamic;
  auto add = [&](const std::string& method, WriteOptions w, const AccuracyReport& report) {
    candidates->push_back(summarize(scope, method, stats, w, report));
    writes.push_back(std::move(w));
  };
  if (per_layer) {
    if (!measure_file(source, float_model, *write, scope.options, "calibration: ", &dynamic))
      return false;
    add("dynamic", *write, dynamic);
  }
  for (RangeMethod m : methods) {
    if (terminal) {
      std::fprintf(stderr, "t2mx-convert model: measuring %s ranges (%s)\n", range_method_name(m),
                   scope.name);
    }
    WriteOptions w = *write;
    for (const auto& [path, input] : static_input_scales(stats, m)) w.static_inputs[path] = input;
    AccuracyReport r;
    if (!measure_file(source, float_model, w, scope.options, "calibration: ", &r)) return false;
    if (per_layer) {
      const std::map<std::string, double> before = group_sqnr(dynamic), after = group_sqnr(r);
      WriteOptions mixed = *write;
      for (const auto& [path, input] : w.static_inputs) {
        if (write->static_inputs.count(path)) continue;  // the other scope's choice
        const auto d = before.find(input_group(path)), q = after.find(input_group(path));
        if (d != before.end() && q != after.end() && q->second >= d->second) {
          mixed.static_inputs[path] = input;
        }
      }
      w = std::move(mixed);
      if (!measure_file(source, float_model, w, scope.options, "calibration: ", &r)) return false;
    }
    add(range_method_name(m), std::move(w), r);
  }
  std::size_t best = first;
  for (std::size_t i = first + 1; i < candidates->size(); ++i) {
    if (scope.better((*candidates)[i], (*candidates)[best])) best = i;
  }
  (*candidates)[best].chosen = true;
  *write = writes[best - first];
  return true;
}

// The provenance's calibration line: the GPT's and the decoders' choices and what they beat.
std::string calibration_provenance(const std::string& activations, const std::string& texts,
                                   const std::string& motions, int prompts,
                                   const std::vector<CalibrationCandidate>& candidates) {
  std::string gpt, decoders, gpt_figures, decoder_figures;
  for (const CalibrationCandidate& c : candidates) {
    char figure[96];
    const bool dec = c.scope == "decoders";
    std::string& figures = dec ? decoder_figures : gpt_figures;
    std::snprintf(figure, sizeof figure, "%s%s %.3g%s", figures.empty() ? "" : ", ",
                  c.method.c_str(), dec ? c.decoder_error_mm : 100.0 * c.agreement_first,
                  dec ? " mm" : " %");
    figures += figure;
    if (!c.chosen) continue;
    (dec ? decoders : gpt) = c.method + " (" + std::to_string(c.static_layers) + " static layers)";
  }
  std::string out = "--activations " + activations + ": text encoder and GPT " + gpt + " on " +
                    texts + ", kept for the best greedy agreement over the first 16 steps of " +
                    std::to_string(prompts) + " prompts (" + gpt_figures + "); decoders ";
  if (decoders.empty()) return out + "dynamic per frame (no validation motions: --data)";
  return out + decoders + " on " + motions + ", kept for the lowest body + hand MPJPE (" +
         decoder_figures + ")";
}

// --activations static|auto: the text encoder's and GPT's input scales calibrated on `texts`
// and chosen by greedy agreement on the report's prompts, then, when the report options hold
// validation motions, the decoders' on those motions, chosen by MPJPE. The choices are left in
// `write`. False after saying why on stderr.
bool choose_activations(const FloatModel& source, const model::Model& float_model,
                        const std::vector<std::string>& texts, const std::string& activations,
                        const std::string& method_name, const AccuracyOptions& report_options,
                        bool terminal, WriteOptions* write,
                        std::vector<CalibrationCandidate>* candidates) {
  const bool per_layer = activations == "auto";
  std::vector<RangeMethod> methods = {RangeMethod::kMinMax, RangeMethod::kPercentile,
                                      RangeMethod::kMse};
  RangeMethod one;
  if (parse_range_method(method_name, &one)) methods = {one};

  Result<ActivationStatistics> layers = observe_layer_inputs(float_model, texts);
  if (!layers.ok()) {
    std::fprintf(stderr, "t2mx-convert model: %s\n", layers.status().message());
    return false;
  }
  CalibrationScope gpt{"gpt", report_options, &better_agreement};
  gpt.options.decoders = false;  // the decoders do not change with the GPT's activation scales
  if (!choose_scales(source, float_model, *layers, gpt, per_layer, methods, terminal, write,
                     candidates))
    return false;
  if (report_options.validation_motions.empty()) return true;

  Result<ActivationStatistics> convs =
      observe_conv_inputs(float_model, report_options.validation_motions);
  if (!convs.ok()) {
    std::fprintf(stderr, "t2mx-convert model: %s\n", convs.status().message());
    return false;
  }
  CalibrationScope decoders{"decoders", report_options, &lower_decoder_error};
  decoders.options.prompts.resize(1);  // the GPT's figures are the GPT half's; one prompt runs it
  return choose_scales(source, float_model, *convs, decoders, per_layer, methods, terminal, write,
                       candidates);
}

// --sensitivity: for each int8 dense layer of `built`, a file with only that layer int8 (every
// other layer kept fp32, the same activation quantization for it), measured on the report's
// prompts; the agreement goes into `report`'s layer entry. False after saying why on stderr.
bool measure_sensitivity(const FloatModel& source, const model::Model& float_model,
                         const WriteOptions& write, const BuiltModel& built,
                         const AccuracyOptions& report_options, bool terminal,
                         AccuracyReport* report) {
  AccuracyOptions options = report_options;
  options.decoders = false;
  // The GPT's and text encoder's layers: a decoder's convolution changes no token.
  const auto dense = [](const LayerSqnr& l) {
    return l.int8 && l.path.rfind("modalities.", 0) != 0;
  };
  std::size_t done = 0, total = 0;
  for (const LayerSqnr& l : report->layers) total += dense(l);
  for (LayerSqnr& layer : report->layers) {
    if (!dense(layer)) continue;
    WriteOptions alone = write;
    alone.keep_float.clear();
    for (const WrittenLayer& w : built.layers) {
      if (w.path != layer.path) alone.keep_float.push_back({w.path, fb::DType::FP32});
    }
    AccuracyReport r;
    if (!measure_file(source, float_model, alone, options, "sensitivity of " + layer.path + ": ",
                      &r))
      return false;
    layer.alone_agreement_first = mean_agreement_first(r);
    if (terminal) {
      std::fprintf(stderr, "\rt2mx-convert model: sensitivity %zu/%zu", ++done, total);
      if (done == total) std::fprintf(stderr, "\n");
    }
  }
  return true;
}

// Up to `limit` distinct captions of the validation split of a packed dataset, in file order.
Result<std::vector<std::string>> validation_captions(const std::string& path, int limit) {
  T2MX_ASSIGN_OR_RETURN(data::PackedDataset dataset, data::PackedDataset::open(path));
  std::vector<std::string> texts;
  for (std::size_t i = 0; i < dataset.num_samples() && static_cast<int>(texts.size()) < limit;
       ++i) {
    const data::PackedSampleView sample = dataset.sample(i);
    if (sample.split != data::Split::kVal) continue;
    for (std::string_view text : sample.texts) {
      if (static_cast<int>(texts.size()) == limit) break;
      if (std::find(texts.begin(), texts.end(), text) == texts.end()) texts.emplace_back(text);
    }
  }
  if (texts.empty()) {
    return Status::error(StatusCode::kInvalidArgument,
                         "%s: no captions in its validation split to calibrate on", path.c_str());
  }
  return texts;
}

// One calibration candidate, built, verified and measured.
struct Candidate {
  CalibrationCandidate summary;
  WriteOptions write;
};

}  // namespace

int run_model(int argc, char** argv) {
  RunReadOptions read;
  WriteOptions write;
  std::string output;
  std::string report_path;
  int report_prompts = 120;
  double min_sqnr = 30.0;
  bool min_sqnr_given = false;
  bool json = false;
  std::string activations = "dynamic";
  std::string calib_path, data_path, calib_method = "best";
  int calib_texts = 64;
  bool calib_option_given = false;
  bool sensitivity = false;
  int report_motions = 100;
  bool report_motions_given = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](std::string* out) {
      if (i + 1 >= argc) return false;
      *out = argv[++i];
      return true;
    };
    std::string v;
    if (arg == "--help" || arg == "-h") {
      print_help();
      return 0;
    } else if (arg == "--run") {
      if (!value(&read.run_dir)) return usage_error("--run needs a folder");
    } else if (arg == "-o" || arg == "--output") {
      if (!value(&output)) return usage_error("-o needs a file");
    } else if (arg == "--clip") {
      if (!value(&read.clip_path)) return usage_error("--clip needs a file");
    } else if (arg == "--merges") {
      if (!value(&read.merges_path)) return usage_error("--merges needs a file");
    } else if (arg == "--skeleton") {
      if (!value(&read.skeleton)) return usage_error("--skeleton needs a value");
    } else if (arg == "--fp32") {
      write.fp32 = true;
    } else if (arg == "--json") {
      json = true;
    } else if (arg == "--keep-float") {
      if (!value(&v) || v.empty()) return usage_error("--keep-float needs a pattern");
      KeepFloat keep;
      keep.pattern = v;
      const std::size_t eq = v.rfind('=');
      if (eq != std::string::npos) {
        const std::string dtype = v.substr(eq + 1);
        if (dtype != "fp16" && dtype != "fp32")
          return usage_error("--keep-float '" + v + "': the dtype after '=' is fp16 or fp32");
        keep.pattern = v.substr(0, eq);
        keep.dtype = dtype == "fp16" ? fb::DType::FP16 : fb::DType::FP32;
      }
      write.keep_float.push_back(keep);
    } else if (arg == "--report") {
      if (!value(&report_path) || report_path.empty()) return usage_error("--report needs a file");
    } else if (arg == "--report-prompts") {
      if (!value(&v)) return usage_error("--report-prompts needs a number");
      if (!parse_int_in(v, 1, 100000, &report_prompts))
        return usage_error("--report-prompts '" + v + "' is not a number in 1..100000");
    } else if (arg == "--min-sqnr") {
      char* end = nullptr;
      if (!value(&v)) return usage_error("--min-sqnr needs a number of dB");
      min_sqnr = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0' || !std::isfinite(min_sqnr) || min_sqnr < 0.0 ||
          min_sqnr > 1000.0)
        return usage_error("--min-sqnr '" + v + "' is not a number of dB in 0..1000");
      min_sqnr_given = true;
    } else if (arg == "--sensitivity") {
      sensitivity = true;
    } else if (arg == "--activations") {
      if (!value(&activations)) return usage_error("--activations needs dynamic, static or auto");
      if (activations != "dynamic" && activations != "static" && activations != "auto")
        return usage_error("--activations '" + activations + "': expected dynamic, static or auto");
    } else if (arg == "--calib") {
      if (!value(&calib_path) || calib_path.empty()) return usage_error("--calib needs a file");
      calib_option_given = true;
    } else if (arg == "--data") {
      if (!value(&data_path) || data_path.empty()) return usage_error("--data needs a file");
    } else if (arg == "--report-motions") {
      if (!value(&v)) return usage_error("--report-motions needs a number");
      if (!parse_int_in(v, 1, 100000, &report_motions))
        return usage_error("--report-motions '" + v + "' is not a number in 1..100000");
      report_motions_given = true;
    } else if (arg == "--calib-texts") {
      if (!value(&v)) return usage_error("--calib-texts needs a number");
      if (!parse_int_in(v, 1, 100000, &calib_texts))
        return usage_error("--calib-texts '" + v + "' is not a number in 1..100000");
      calib_option_given = true;
    } else if (arg == "--calib-method") {
      RangeMethod m;
      if (!value(&calib_method)) return usage_error("--calib-method needs a method");
      if (calib_method != "best" && !parse_range_method(calib_method, &m))
        return usage_error("--calib-method '" + calib_method +
                           "': expected minmax, percentile, mse or best");
      calib_option_given = true;
    } else if (arg == "--threads") {
      if (!value(&v)) return usage_error("--threads needs a number");
      if (!parse_int_in(v, 1, 256, &read.threads))
        return usage_error("--threads '" + v + "' is not a number in 1..256");
    } else {
      return usage_error("unexpected argument '" + arg + "'");
    }
  }
  if (read.run_dir.empty()) return usage_error("--run RUN_DIR is required");
  if (output.empty()) return usage_error("-o MODEL.t2mx is required");
  if (write.fp32 && !write.keep_float.empty())
    return usage_error("--fp32 keeps everything float already; drop --keep-float");
  if (!report_path.empty() && report_path == output)
    return usage_error("--report and -o name the same file");
  if (min_sqnr_given && report_path.empty())
    return usage_error("--min-sqnr needs --report (the SQNR is measured by the report)");
  if (min_sqnr_given && write.fp32) return usage_error("--min-sqnr with --fp32: nothing is int8");
  if (sensitivity && report_path.empty())
    return usage_error("--sensitivity needs --report (it adds to the report)");
  if (sensitivity && write.fp32) return usage_error("--sensitivity with --fp32: nothing is int8");
  const bool calibrate = activations != "dynamic";
  if (calibrate && write.fp32)
    return usage_error("--activations " + activations + " with --fp32: nothing is int8");
  if (calibrate && calib_path.empty() && data_path.empty())
    return usage_error("--activations " + activations +
                       " needs calibration texts: --calib PROMPTS.txt or --data PACKED (a run "
                       "folder holds none)");
  if (!calibrate && calib_option_given)
    return usage_error(
        "--calib, --calib-texts and --calib-method need --activations static or "
        "auto");
  if (!data_path.empty() && !calibrate && report_path.empty())
    return usage_error("--data is read by --activations static|auto and --report; neither given");
  if (report_motions_given && (report_path.empty() || data_path.empty()))
    return usage_error("--report-motions needs --report and --data");

  const auto start = std::chrono::steady_clock::now();
  const bool terminal = ::isatty(STDERR_FILENO) != 0;
  if (terminal) {
    read.progress = [](const std::string& step) {
      std::fprintf(stderr, "t2mx-convert model: %s\n", step.c_str());
    };
  }
  Result<FloatModel> source = read_run(read);
  if (!source.ok()) {
    std::fprintf(stderr, "t2mx-convert model: %s\n", source.status().message());
    // An option the run needs (or contradicts) is the caller's to fix: a usage error.
    return source.status().code() == StatusCode::kInvalidArgument ? 2 : 1;
  }
  if (terminal) std::fprintf(stderr, "t2mx-convert model: quantizing and packing\n");
  BuiltFile file;
  if (!build_verified(*source, write, "", &file)) return 1;
  // The float side (the run converted --fp32): what calibration observes and the report compares.
  BuiltFile float_file;
  if ((calibrate || !report_path.empty()) &&
      !build_verified(*source, float_fp32_options(), "the float model: ", &float_file))
    return 1;
  AccuracyOptions accuracy;
  accuracy.prompts = benchmark_prompts(report_prompts);
  // --data: its validation motions, for the decoders' calibration and the report.
  if (!data_path.empty()) {
    if (terminal) std::fprintf(stderr, "t2mx-convert model: tokenising validation motions\n");
    Result<ValidationMotions> motions = validation_motions(read.run_dir, data_path, report_motions);
    if (!motions.ok()) {
      std::fprintf(stderr, "t2mx-convert model: %s\n", motions.status().message());
      return 1;
    }
    accuracy.validation_motions = std::move(motions->motions);
    accuracy.validation_source = motions->source;
  }
  std::vector<CalibrationCandidate> candidates;
  std::string calibration_source;
  if (calibrate) {
    Result<std::vector<std::string>> texts = !calib_path.empty()
                                                 ? read_calibration_texts(calib_path, calib_texts)
                                                 : validation_captions(data_path, calib_texts);
    if (!texts.ok()) {
      std::fprintf(stderr, "t2mx-convert model: calibration: %s\n", texts.status().message());
      return 1;
    }
    calibration_source = std::to_string(texts->size()) + " texts from " +
                         (!calib_path.empty() ? calib_path : data_path + " (validation captions)");
    if (terminal) {
      std::fprintf(stderr, "t2mx-convert model: calibrating on %s\n", calibration_source.c_str());
    }
    if (!choose_activations(*source, *float_file.loaded->model, *texts, activations, calib_method,
                            accuracy, terminal, &write, &candidates))
      return 1;
    write.calibration = calibration_provenance(
        activations, calibration_source, accuracy.validation_source, report_prompts, candidates);
    if (!build_verified(*source, write, "", &file)) return 1;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::string report_json;
  if (!report_path.empty()) {
    if (terminal) std::fprintf(stderr, "t2mx-convert model: measuring int8 against float\n");
    const model::Model& float_model = *float_file.loaded->model;
    Result<AccuracyReport> report = measure_accuracy(float_model, *file.loaded->model, accuracy);
    if (!report.ok()) {
      std::fprintf(stderr, "t2mx-convert model: accuracy report: %s\n", report.status().message());
      return 1;
    }
    // Layers int8 costs too much stay fp16: convert again with them kept, and measure that file.
    std::vector<std::string> kept;
    for (const LayerSqnr& l : report->layers) {
      if (l.int8 && l.values > 0 && l.sqnr_db < min_sqnr) kept.push_back(l.path);
    }
    if (!kept.empty()) {
      if (terminal) {
        std::fprintf(stderr, "t2mx-convert model: keeping %zu layer(s) under %.1f dB in fp16\n",
                     kept.size(), min_sqnr);
      }
      for (const std::string& path : kept) write.keep_float.push_back({path, fb::DType::FP16});
      if (!build_verified(*source, write, "", &file)) return 1;
      Result<AccuracyReport> final_report =
          measure_accuracy(float_model, *file.loaded->model, accuracy);
      if (!final_report.ok()) {
        std::fprintf(stderr, "t2mx-convert model: accuracy report: %s\n",
                     final_report.status().message());
        return 1;
      }
      final_report->layers = report->layers;  // each layer's SQNR as int8: why it was kept
      *report = std::move(final_report).value();
    }
    if (sensitivity && !measure_sensitivity(*source, float_model, write, *file.built, accuracy,
                                            terminal, &*report))
      return 1;
    report->kept_float = kept;
    report->min_sqnr_db = min_sqnr;
    report->activations = activations;
    report->calibration_source = calibration_source;
    report->calibration = candidates;
    report_json = accuracy_json(*report, file.bytes.size(), seconds);
    if (!json) std::fputs(accuracy_table(*report, file.bytes.size(), seconds).c_str(), stdout);
  }
  const Status written =
      platform::write_file_atomically(output, file.bytes.data(), file.bytes.size());
  if (!written.is_ok()) {
    std::fprintf(stderr, "t2mx-convert model: %s\n", written.message());
    return 1;
  }
  if (!report_json.empty()) {
    const Status report_written =
        platform::write_file_atomically(report_path, report_json.data(), report_json.size());
    if (!report_written.is_ok()) {
      std::fprintf(stderr, "t2mx-convert model: %s\n", report_written.message());
      return 1;
    }
  }
  std::fprintf(stderr, "t2mx-convert model: wrote %s (%zu bytes, %zu layers, %.1f s)\n",
               output.c_str(), file.bytes.size(), file.built->layers.size(), seconds);
  if (json)
    std::fputs(summary_json(output, file.bytes.size(), *source, *file.built, seconds).c_str(),
               stdout);
  return 0;
}

}  // namespace t2mx::converter
