// The ablation as one report (`t2mx-train eval-report`): the `t2mx-train eval --json` reports of
// several runs scored on the same data with the same extractors (scripts/ablation.sh makes them)
// merged into one table, summarised over seeds, checked for an expected ordering, and drawn.
//
// Over seeds: runs named GROUP-sSEED form a group; each figure is the mean +- 1.96 sd / sqrt(n)
// of the runs' own means (n = seeds), which is the interval the paper's ordering is judged on.
// Torch-free; the figure is the plotting library's (tools/plot).
#pragma once

#include <string>
#include <vector>

#include "runtime/core/result.h"
#include "tools/plot/figure.h"
#include "training/eval/quality_report.h"

namespace t2mx::eval {

// One run's report and the name its "generated" row takes in the merged table.
struct NamedReport {
  std::string name;
  EvalRunReport report;
};

// Every report's rows in order, each "generated" row renamed to its report's name (and a
// "runtime" row to GROUP-int8-sSEED for a report named GROUP-sSEED, NAME-int8 otherwise), a data
// row (real, vq, retrieval) kept once, from the first report that has it. Errors
// (kInvalidArgument): no reports, reports that scored different captions (counts differ) or
// classes, two rows of one name.
Result<EvalRunReport> merge_reports(const std::vector<NamedReport>& reports);

// Runs of one group (rows named GROUP-sSEED), summarised over seeds.
struct SeedGroup {
  std::string name;
  std::vector<int> rows;  // indices into the merged report's rows, in order
  bool made[kNumEvalParts] = {true, true, true};
  MetricSummary r_precision_top1, fid;
  MetricSummary balanced[kNumEvalParts];
  MetricSummary pair_r_precision[kNumPairs];  // repetitions 0 where the group has no pairs
};
std::vector<SeedGroup> seed_groups(const EvalRunReport& merged);

// The groups as a markdown table (seeds, R-precision top-1, FID, balanced accuracy per part,
// pair matching top-1); "" when there are none.
std::string seed_table(const std::vector<SeedGroup>& groups);

// Whether `order` (group names, worst first) holds on R-precision top-1, FID (lower is better)
// and each pair's matching top-1: "shown" when every next group's 95 % interval over seeds lies
// wholly on the better side of the previous one's, else "not shown" and why (fewer than two
// seeds, overlapping intervals, the order reversed). Markdown. Errors: a group not in `groups`.
Result<std::string> ordering_table(const std::vector<SeedGroup>& groups,
                                   const std::vector<std::string>& order);

// The merged report as a figure of four panels: R-precision top-1..3, balanced accuracy per part
// (chance marked), pair matching top-1 (chance marked), and FID (whole body and each pair, log
// scale). One colour per group (or data row), each run a point with its 95 % interval over
// repetitions.
plot::Figure quality_figure(const EvalRunReport& merged, const std::string& title);

}  // namespace t2mx::eval
