// `t2mx-convert model --run RUN_DIR -o MODEL.t2mx [...]`: a trained run folder (t2mx-train all,
// or t2mx-train import-t2mgpt) -> one .t2mx the runtime loads. Reads the checkpoints with
// LibTorch (converter/torch_import), quantizes and packs (converter/model_writer), verifies the
// bytes with the runtime's own loader, and only then writes the file (atomically: nothing is
// left behind on failure, an existing file stays as it was).
#include <unistd.h>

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
#include "converter/model_writer/model_file_builder.h"
#include "converter/model_writer/model_serializer.h"
#include "converter/torch_import/run_reader.h"
#include "platform/atomic_file.h"
#include "runtime/export/json_text.h"
#include "runtime/model/model.h"
#include "runtime/model/tensor_view.h"

namespace t2mx::converter {
namespace {

void print_help() {
  std::printf(
      "usage: t2mx-convert model --run RUN_DIR -o MODEL.t2mx [options]\n"
      "Converts a trained run folder (t2mx-train all / gpt, or t2mx-train import-t2mgpt) into\n"
      "one .t2mx model file: the VQ decoders, codebooks and normalisation statistics of the\n"
      "experts, the GPT (input table folded, base and branches), the text encoder and its\n"
      "tokenizer merges. Weights int8 per output channel, packed for the runtime's kernels;\n"
      "activations quantized per row at run time (no calibration needed).\n"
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
      "  --min-sqnr DB           with --report: int8 layers whose output SQNR is below DB\n"
      "                          (default 30) are kept fp16, and named in the report\n"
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
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::string report_json;
  if (!report_path.empty()) {
    if (terminal) std::fprintf(stderr, "t2mx-convert model: measuring int8 against float\n");
    WriteOptions float_write;
    float_write.fp32 = true;
    BuiltFile float_file;
    if (!build_verified(*source, float_write, "the float model: ", &float_file)) return 1;
    const model::Model& float_model = *float_file.loaded->model;
    AccuracyOptions accuracy;
    accuracy.prompts = benchmark_prompts(report_prompts);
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
    report->kept_float = kept;
    report->min_sqnr_db = min_sqnr;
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
