// `t2mx-train data jitter SRC [--clean CLEAN] [--sweep]`: measures jitter (energy share above
// 6 Hz) of every SMPL-X motion in SRC before and after the zero-phase low-pass, at one cutoff or
// over a sweep of cutoffs, with the joint distance to clean twins (same sample id in CLEAN), and
// names the cutoff that meets the goal (>= 5x less jitter, <= 5 mm further from clean).
// `--synth N` measures instead on the synthetic benchmark's noisy subset (whole_body_lq),
// generated in memory with its clean twins (training/data/synth).
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "runtime/export/json_text.h"
#include "training/cli/arguments.h"
#include "training/cli/canonical_skeleton.h"
#include "training/data/import/source_format.h"
#include "training/data/preprocess/frame_rate.h"
#include "training/data/preprocess/jitter.h"
#include "training/data/preprocess/jitter_sweep.h"
#include "training/data/synth/synth_generator.h"

namespace t2mx::train_cli {
namespace {

constexpr const char* kUsage =
    "usage: t2mx-train data jitter SRC [--clean CLEAN] [--sweep | --cutoff HZ] [--json]\n"
    "       t2mx-train data jitter --synth N [--seed S] [--sweep | --cutoff HZ] [--json]\n"
    "\n"
    "Measures the jitter of the SMPL-X motions in SRC (share of joint-position energy above\n"
    "6 Hz) before and after the zero-phase low-pass filter.\n"
    "\n"
    "  --clean CLEAN   clean twins of SRC's motions (same relative paths): report the mean joint\n"
    "                  distance to them before and after filtering\n"
    "  --sweep         try cutoffs 2, 3, ..., 10 Hz and name the highest one that lowers\n"
    "                  jitter >= 5x while the distance to clean grows <= 5 mm\n"
    "  --cutoff HZ     one cutoff (default 8)\n"
    "  --synth N       instead of SRC: N sequences of the synthetic benchmark's noisy subset\n"
    "                  (whole_body_lq) with their clean twins, generated in memory\n"
    "  --seed S        seed of the --synth run (default 0)\n"
    "  --format NAME   as for import (default auto)\n"
    "  --rig PATH      .t2mxrig giving the canonical skeleton (default: the stand-in rig)\n"
    "  --json          machine-readable output\n"
    "  -h, --help      this help\n"
    "\n"
    "Exit status: 0 measured, 1 nothing measurable, 2 usage error.\n";

// Every SMPL-X sample of `src` with a body, at 30 fps, by id. Unreadable files go to stderr.
std::map<std::string, motion::SmplxSequence> read_motions(const std::string& src,
                                                          data::SourceFormat format,
                                                          const motion::Skeleton& canonical) {
  std::map<std::string, motion::SmplxSequence> out;
  Result<data::SourceScan> scan = data::scan_source(src, format);
  if (!scan.ok()) {
    std::fprintf(stderr, "t2mx-train data jitter: %s\n", scan.status().message());
    return out;
  }
  data::ReaderContext context;
  context.canonical = &canonical;
  context.source = scan->default_source;
  for (const data::SourceItem& item : scan->items) {
    std::vector<data::MotionSample> samples;
    Status status = data::read_source_item(scan.value(), item, context, &samples);
    for (data::MotionSample& s : samples) {
      if (!status.is_ok()) break;
      if (s.form != data::MotionForm::kSmplx || !s.modalities.body) continue;
      status = data::resample_sample_to_30fps(&s);
      if (status.is_ok()) out[s.id] = std::move(s.smplx);
    }
    if (!status.is_ok()) std::fprintf(stderr, "skipped %s\n", status.message());
  }
  return out;
}

}  // namespace

int run_data_jitter(int argc, char** argv) {
  Arguments args;
  std::string error;
  const std::vector<OptionSpec> specs = {
      {"--clean", nullptr, true},  {"--sweep", nullptr, false}, {"--cutoff", nullptr, true},
      {"--format", nullptr, true}, {"--rig", nullptr, true},    {"--json", nullptr, false},
      {"--synth", nullptr, true},  {"--seed", nullptr, true},   {"--help", "-h", false}};
  if (!parse_arguments(argc, argv, specs, &args, &error)) {
    std::fprintf(stderr, "t2mx-train data jitter: %s\n\n%s", error.c_str(), kUsage);
    return 2;
  }
  if (args.has("--help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  const bool synth = args.has("--synth");
  if (args.positional.size() != (synth ? 0u : 1u) ||
      (args.has("--sweep") && args.has("--cutoff"))) {
    std::fprintf(stderr, "t2mx-train data jitter: need one SRC, and --sweep or --cutoff\n\n%s",
                 kUsage);
    return 2;
  }
  Result<data::SourceFormat> format = data::parse_source_format(args.get("--format", "auto"));
  if (!format.ok()) {
    std::fprintf(stderr, "t2mx-train data jitter: %s\n", format.status().message());
    return 2;
  }
  std::vector<float> cutoffs;
  if (args.has("--sweep")) {
    cutoffs.assign(std::begin(data::kSweepCutoffsHz), std::end(data::kSweepCutoffsHz));
  } else {
    float cutoff = data::kDefaultSmoothingCutoffHz;
    if (args.has("--cutoff") &&
        (!parse_float(args.get("--cutoff"), &cutoff) || !(cutoff > 0.0f) || !(cutoff < 15.0f))) {
      std::fprintf(stderr, "t2mx-train data jitter: --cutoff must be a number in (0, 15) Hz\n");
      return 2;
    }
    cutoffs.push_back(cutoff);
  }
  Result<motion::Skeleton> canonical =
      load_canonical_skeleton(args.get("--rig", default_rig_path()));
  if (!canonical.ok()) {
    std::fprintf(stderr, "t2mx-train data jitter: %s\n", canonical.status().message());
    return 1;
  }
  std::map<std::string, motion::SmplxSequence> noisy;
  std::map<std::string, motion::SmplxSequence> clean;
  if (synth) {
    unsigned long long count = 0;
    unsigned long long seed = 0;
    if (!parse_uint64(args.get("--synth"), &count) || count == 0 || count > 100000 ||
        (args.has("--seed") && !parse_uint64(args.get("--seed"), &seed))) {
      std::fprintf(stderr, "t2mx-train data jitter: --synth N (1..100000), --seed S\n");
      return 2;
    }
    synth::SynthOptions options;
    options.seed = seed;
    options.subsets = {synth::SynthSubset::kWholeBodyLowerQuality};
    options.skeleton = canonical.value();
    for (bool degrade : {true, false}) {
      options.degrade = degrade;
      for (synth::SynthSample& s :
           synth::generate_samples(options, 0, static_cast<int>(count), 2)) {
        (degrade ? noisy : clean)[s.id] = std::move(s.sequence);
      }
    }
  } else {
    noisy = read_motions(args.positional[0], format.value(), canonical.value());
    if (args.has("--clean")) {
      clean = read_motions(args.get("--clean"), format.value(), canonical.value());
    }
  }
  const bool with_clean = synth || args.has("--clean");
  std::vector<data::JitterPair> pairs;
  for (const auto& [id, sequence] : noisy) {
    if (sequence.frames.size() < 8) continue;
    data::JitterPair pair{&sequence, nullptr};
    const auto twin = clean.find(id);
    if (twin != clean.end() && twin->second.frames.size() == sequence.frames.size()) {
      pair.clean = &twin->second;
    } else if (with_clean) {
      std::fprintf(stderr, "no clean twin of equal length for %s; left out\n", id.c_str());
      continue;
    }
    pairs.push_back(pair);
  }
  if (pairs.empty()) {
    std::fprintf(stderr, "t2mx-train data jitter: no measurable motion (>= 8 frames) in %s\n",
                 synth ? "the --synth run" : args.positional[0].c_str());
    return 1;
  }
  Result<std::vector<data::JitterSweepRow>> rows =
      data::sweep_jitter(pairs, cutoffs, canonical.value());
  if (!rows.ok()) {
    std::fprintf(stderr, "t2mx-train data jitter: %s\n", rows.status().message());
    return 1;
  }
  const float chosen = data::choose_cutoff(rows.value());
  if (args.has("--json")) {
    // Numbers through json_number: a reduction of an already clean motion is infinite, which
    // printf would write as "inf" (not JSON).
    using exporter::json_number;
    std::string json = "{\"motions\": " + std::to_string(pairs.size()) +
                       ", \"measure_cutoff_hz\": " + json_number(data::kJitterMeasureCutoffHz) +
                       ", \"distance_to\": \"" + (with_clean ? "clean" : "input") +
                       "\", \"rows\": [";
    for (size_t i = 0; i < rows->size(); ++i) {
      const data::JitterSweepRow& r = rows.value()[i];
      json += std::string(i ? ", " : "") + "{\"cutoff_hz\": " + json_number(r.cutoff_hz) +
              ", \"jitter_before\": " + json_number(r.jitter_before) +
              ", \"jitter_after\": " + json_number(r.jitter_after) +
              ", \"reduction\": " + json_number(r.reduction(), 4) +
              ", \"distance_before_mm\": " + json_number(r.distance_before_m * 1e3, 7) +
              ", \"distance_after_mm\": " + json_number(r.distance_after_m * 1e3, 7) + "}";
    }
    json += "], \"chosen_cutoff_hz\": " + json_number(chosen) + "}\n";
    std::fputs(json.c_str(), stdout);
    return 0;
  }
  std::printf(
      "%zu motions; jitter = energy share above %.0f Hz; distance = mean joint distance "
      "to the %s motion\n",
      pairs.size(), double(data::kJitterMeasureCutoffHz), with_clean ? "clean" : "input");
  std::printf("%10s %14s %14s %10s %16s %16s %10s\n", "cutoff Hz", "jitter before", "jitter after",
              "reduction", "distance before", "distance after", "growth");
  for (const data::JitterSweepRow& r : rows.value()) {
    std::printf("%10.1f %14.6f %14.6f %9.1fx %13.2f mm %13.2f mm %7.2f mm\n", double(r.cutoff_hz),
                r.jitter_before, r.jitter_after, r.reduction(), r.distance_before_m * 1e3,
                r.distance_after_m * 1e3, r.distance_growth_m() * 1e3);
  }
  if (chosen > 0.0f) {
    std::printf(
        "chosen cutoff: %.1f Hz (>= 5x less jitter%s)\n", double(chosen),
        with_clean ? ", <= 5 mm further from clean" : "; no clean twins, distance not judged");
  } else {
    std::printf("no cutoff met both goals (>= 5x less jitter, <= 5 mm growth)\n");
  }
  return 0;
}

}  // namespace t2mx::train_cli
