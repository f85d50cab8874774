// `t2mx-train data import SRC -o OUT`: reads a dataset (a folder or a file of any supported
// format) into a packed dataset file, naming every skipped file with its reason.
#include <cstdio>
#include <string>

#include "training/cli/arguments.h"
#include "training/cli/canonical_skeleton.h"
#include "training/cli/progress_bar.h"
#include "training/data/import/dataset_import.h"

namespace t2mx::train_cli {
namespace {

constexpr const char* kUsage =
    "usage: t2mx-train data import SRC -o OUT [options]\n"
    "\n"
    "Reads SRC (a folder, searched recursively, or one file) into the packed dataset OUT.\n"
    "Files that cannot be read are named with the reason on stderr and skipped.\n"
    "\n"
    "  -o, --output OUT     packed dataset to write (replaced atomically)\n"
    "  --format NAME        auto (default: detected per file), motionx, amass, humanml3d, bvh,\n"
    "                       face\n"
    "  --source NAME        source name stamped on the samples (default: the folder's name)\n"
    "  --quality Q          high or lower (default: lower for Motion-X, high otherwise)\n"
    "  --no-mirror          do not add mirrored copies (made for samples with a body or hands)\n"
    "  --smooth MODE        auto (lower-quality sources only; default), on, off\n"
    "  --cutoff HZ          low-pass cutoff for smoothing (default 8)\n"
    "  --seed N             seed of the 80/10/10 split (default 1)\n"
    "  --rig PATH           .t2mxrig giving the canonical skeleton (default: the stand-in rig)\n"
    "  --quiet              no progress bar\n"
    "  -h, --help           this help\n"
    "\n"
    "Exit status: 0 written (even with skipped files), 1 nothing written, 2 usage error.\n";

}  // namespace

int run_data_import(int argc, char** argv) {
  Arguments args;
  std::string error;
  const std::vector<OptionSpec> specs = {
      {"--output", "-o", true},     {"--format", nullptr, true},     {"--source", nullptr, true},
      {"--quality", nullptr, true}, {"--no-mirror", nullptr, false}, {"--smooth", nullptr, true},
      {"--cutoff", nullptr, true},  {"--seed", nullptr, true},       {"--rig", nullptr, true},
      {"--quiet", nullptr, false},  {"--help", "-h", false}};
  if (!parse_arguments(argc, argv, specs, &args, &error)) {
    std::fprintf(stderr, "t2mx-train data import: %s\n\n%s", error.c_str(), kUsage);
    return 2;
  }
  if (args.has("--help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (args.positional.size() != 1 || !args.has("--output")) {
    std::fprintf(stderr, "t2mx-train data import: need one SRC and -o OUT\n\n%s", kUsage);
    return 2;
  }
  data::ImportOptions options;
  Result<data::SourceFormat> format = data::parse_source_format(args.get("--format", "auto"));
  if (!format.ok()) {
    std::fprintf(stderr, "t2mx-train data import: %s\n", format.status().message());
    return 2;
  }
  options.format = format.value();
  options.source = args.get("--source");
  if (args.has("--quality")) {
    const std::string q = args.get("--quality");
    if (q != "high" && q != "lower") {
      std::fprintf(stderr, "t2mx-train data import: --quality must be high or lower\n");
      return 2;
    }
    options.quality = q == "high" ? data::Quality::kHigh : data::Quality::kLower;
  }
  options.mirror = !args.has("--no-mirror");
  const std::string smooth = args.get("--smooth", "auto");
  if (smooth == "auto") {
    options.smoothing = data::SmoothingMode::kAuto;
  } else if (smooth == "on") {
    options.smoothing = data::SmoothingMode::kOn;
  } else if (smooth == "off") {
    options.smoothing = data::SmoothingMode::kOff;
  } else {
    std::fprintf(stderr, "t2mx-train data import: --smooth must be auto, on or off\n");
    return 2;
  }
  if (args.has("--cutoff") &&
      (!parse_float(args.get("--cutoff"), &options.smoothing_cutoff_hz) ||
       !(options.smoothing_cutoff_hz > 0.0f) || !(options.smoothing_cutoff_hz < 15.0f))) {
    std::fprintf(stderr, "t2mx-train data import: --cutoff must be a number in (0, 15) Hz\n");
    return 2;
  }
  if (args.has("--seed")) {
    unsigned long long seed = 0;
    if (!parse_uint64(args.get("--seed"), &seed)) {
      std::fprintf(stderr, "t2mx-train data import: --seed must be an unsigned integer\n");
      return 2;
    }
    options.seed = seed;
  }
  Result<motion::Skeleton> canonical =
      load_canonical_skeleton(args.get("--rig", default_rig_path()));
  if (!canonical.ok()) {
    std::fprintf(stderr, "t2mx-train data import: %s\n", canonical.status().message());
    return 1;
  }
  options.canonical = &canonical.value();

  ProgressBar bar("files", !args.has("--quiet") && ProgressBar::stderr_is_terminal());
  data::ImportReport report;
  std::size_t skipped_printed = 0;
  const auto progress = [&](std::size_t done, std::size_t total) {
    if (report.skipped.size() > skipped_printed) {
      bar.clear();
      for (; skipped_printed < report.skipped.size(); ++skipped_printed) {
        std::fprintf(stderr, "skipped %s\n", report.skipped[skipped_printed].c_str());
      }
    }
    bar.update(done, total);
  };
  const Status status =
      data::import_dataset(args.positional[0], args.get("--output"), options, &report, progress);
  bar.finish();
  for (; skipped_printed < report.skipped.size(); ++skipped_printed) {
    std::fprintf(stderr, "skipped %s\n", report.skipped[skipped_printed].c_str());
  }
  for (const std::string& note : report.notes) std::fprintf(stderr, "note %s\n", note.c_str());
  if (!status.is_ok()) {
    std::fprintf(stderr, "t2mx-train data import: %s\n", status.message());
    return 1;
  }
  std::printf("imported %zu samples (%zu mirrors) from %zu of %zu files into %s; %zu skipped\n",
              report.samples_written, report.mirrors_written, report.files_read, report.files_total,
              args.get("--output").c_str(), report.skipped.size());
  if (report.jitter_measured > 0) {
    std::printf(
        "jitter (energy share above %.0f Hz) over %zu samples: %.5f before, %.5f after "
        "(%zu smoothed at %.1f Hz)\n",
        double(data::kJitterMeasureCutoffHz), report.jitter_measured, report.mean_jitter_before,
        report.mean_jitter_after, report.smoothed, double(options.smoothing_cutoff_hz));
  }
  return 0;
}

}  // namespace t2mx::train_cli
