// `t2mx-train data stats PACKED`: the paper's Table 2 for a packed dataset (--json too).
#include <cstdio>
#include <string>

#include "training/cli/arguments.h"
#include "training/data/packed/packed_dataset.h"
#include "training/data/report/dataset_report.h"

namespace t2mx::train_cli {
namespace {

constexpr const char* kUsage =
    "usage: t2mx-train data stats PACKED [--json]\n"
    "\n"
    "Prints sequences, frames, duration, words and modalities per source (the paper's Table 2)\n"
    "of a packed dataset, with quality and split counts.\n"
    "\n"
    "  --json       machine-readable output\n"
    "  -h, --help   this help\n"
    "\n"
    "Exit status: 0 printed, 1 unreadable or invalid file, 2 usage error.\n";

}  // namespace

int run_data_stats(int argc, char** argv) {
  Arguments args;
  std::string error;
  if (!parse_arguments(argc, argv, {{"--json", nullptr, false}, {"--help", "-h", false}}, &args,
                       &error)) {
    std::fprintf(stderr, "t2mx-train data stats: %s\n\n%s", error.c_str(), kUsage);
    return 2;
  }
  if (args.has("--help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (args.positional.size() != 1) {
    std::fprintf(stderr, "t2mx-train data stats: need one PACKED file\n\n%s", kUsage);
    return 2;
  }
  Result<data::PackedDataset> dataset = data::PackedDataset::open(args.positional[0]);
  if (!dataset.ok()) {
    std::fprintf(stderr, "t2mx-train data stats: %s\n", dataset.status().message());
    return 1;
  }
  const data::DatasetReport report = data::make_dataset_report(dataset.value());
  const std::string text =
      args.has("--json") ? data::format_report_json(report) : data::format_report_table(report);
  std::fputs(text.c_str(), stdout);
  return 0;
}

}  // namespace t2mx::train_cli
