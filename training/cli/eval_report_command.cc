// `t2mx-train eval-report REPORT.json[=NAME] ... [--plot OUT.png] [--order A,B,C]`: the reports
// of several runs' `t2mx-train eval --json` as one table, over seeds, and one figure
// (training/eval/ablation_report.h).
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "platform/regular_file.h"
#include "training/cli/arguments.h"
#include "training/eval/ablation_report.h"

namespace t2mx::train_cli {
namespace {

constexpr const char* kUsage =
    "usage: t2mx-train eval-report REPORT.json[=NAME] ... [--plot OUT.png] [--order A,B,...]\n"
    "                              [--title TEXT]\n"
    "\n"
    "Merges the reports `t2mx-train eval --json` wrote for runs scored on the same data with the\n"
    "same extractors (scripts/ablation.sh makes such a set) and prints one markdown report: every\n"
    "report's rows, each report's generated row named NAME (default: the name of the folder the\n"
    "report is in, e.g. with_cl-s1; its runtime row with_cl-int8-s1), the data rows (real,\n"
    "vq, retrieval) once. Runs named\n"
    "GROUP-sSEED are then summarised over seeds (mean +- 1.96 sd / sqrt(seeds) of the runs'\n"
    "means).\n"
    "\n"
    "  --order A,B,...  groups from worst to best: says, for R-precision, FID and each pair's\n"
    "                   matching, whether that ordering holds with non-overlapping 95 %\n"
    "                   intervals over seeds, or why not\n"
    "  --plot OUT.png   also draw the figure (R-precision, balanced accuracy, pair matching, FID)\n"
    "  --title TEXT     the figure's title (default: \"quality benchmark\")\n"
    "  -h, --help       this help\n"
    "\n"
    "Exit status: 0 written, 1 failure (a report that cannot be read or that scored other data),\n"
    "2 usage error.\n";

constexpr std::size_t kMaxReportBytes = 16u << 20;

int usage_error(const std::string& message) {
  std::fprintf(stderr, "t2mx-train eval-report: %s\n\n%s", message.c_str(), kUsage);
  return 2;
}

int failure(const Status& status) {
  std::fprintf(stderr, "t2mx-train eval-report: %s\n", status.message());
  return 1;
}

}  // namespace

int run_eval_report(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {{"--plot", nullptr, true},
                                         {"--order", nullptr, true},
                                         {"--title", nullptr, true},
                                         {"--help", "-h", false}};
  Arguments args;
  std::string error;
  if (!parse_arguments(argc, argv, specs, &args, &error)) return usage_error(error);
  if (args.has("--help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (args.positional.empty()) return usage_error("give at least one REPORT.json");
  std::vector<std::string> order;
  if (args.has("--order")) {
    order = split_comma_list(args.get("--order"));
    for (const std::string& g : order)
      if (g.empty()) return usage_error("--order takes group names separated by commas");
  }
  const std::string plot = args.get("--plot");
  if (args.has("--plot") && plot.empty()) return usage_error("--plot needs a file name");

  std::vector<eval::NamedReport> reports;
  for (const std::string& argument : args.positional) {
    const std::size_t equals = argument.find('=');
    const std::string path = argument.substr(0, equals);
    std::string name = equals == std::string::npos ? std::string() : argument.substr(equals + 1);
    if (name.empty()) {
      name = std::filesystem::path(path).parent_path().filename().string();
      if (name.empty() || name == "." || name == "..") name = path;
    }
    Result<std::string> text = platform::read_regular_file(path.c_str(), kMaxReportBytes);
    if (!text.ok()) return failure(text.status());
    Result<eval::EvalRunReport> report = eval::parse_report_json(text.value(), path);
    if (!report.ok()) return failure(report.status());
    reports.push_back({name, std::move(report).value()});
  }
  Result<eval::EvalRunReport> merged = eval::merge_reports(reports);
  if (!merged.ok()) return failure(merged.status());
  const std::vector<eval::SeedGroup> groups = eval::seed_groups(merged.value());
  std::string out = eval::report_table(merged.value());
  const std::string seeds = eval::seed_table(groups);
  if (!seeds.empty())
    out += "\nOver seeds (mean ± 1.96 sd / √seeds of the runs' means):\n\n" + seeds;
  if (!order.empty()) {
    Result<std::string> ordering = eval::ordering_table(groups, order);
    if (!ordering.ok()) return failure(ordering.status());
    out += "\nOrdering:\n\n" + ordering.value();
  }
  if (!plot.empty()) {
    const Status written =
        eval::quality_figure(merged.value(), args.get("--title", "quality benchmark"))
            .write_png(plot);
    if (!written.is_ok()) return failure(written);
  }
  std::fputs(out.c_str(), stdout);
  return 0;
}

}  // namespace t2mx::train_cli
