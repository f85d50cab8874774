// The quality report read back from its JSON, and several runs' reports merged into the
// ablation's table, seed summary, ordering verdicts and figure.
#include "training/eval/ablation_report.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace t2mx::eval {
namespace {

MetricSummary summary(double mean, double ci, int n = 5) {
  return {mean, ci, n};
}

// A row with every figure set from `base` (so rows differ), pairs included.
QualityRow row(const std::string& name, double base, bool whole_body = true) {
  QualityRow r;
  r.name = name;
  for (int k = 0; k < 3; ++k) r.r_precision[k] = summary(base + 0.1 * k, 0.01);
  r.mm_dist = summary(1.0 - base, 0.002);
  r.fid = name == "real" ? MetricSummary{} : summary(0.5 - base, 0.01);
  r.diversity = summary(1.2, 0.01);
  r.multimodality = name == "generated" ? summary(0.9, 0.02) : MetricSummary{};
  for (int p = 0; p < kNumEvalParts; ++p) {
    r.made[p] = whole_body || p == 0;
    r.balanced[p] = summary(base + 0.05 * p, 0.02);
    r.balanced_by_seen[0][p] = MetricSummary{};  // no seen captions
    r.balanced_by_seen[1][p] = r.balanced[p];
    r.accuracy[p].count = 100 + p;
  }
  r.has_pairs = true;
  for (int k = 0; k < kNumPairs; ++k) {
    r.pair_r_precision[k] = summary(base / 2 + 0.01 * k, 0.01);
    r.pair_mm_dist[k] = summary(0.8, 0.003);
    r.pair_fid[k] = name == "real" ? MetricSummary{} : summary(0.2 + k, 0.02);
  }
  return r;
}

EvalRunReport report(std::vector<QualityRow> rows, int captions = 279) {
  EvalRunReport r;
  r.rows = std::move(rows);
  r.captions = captions;
  r.unseen_captions = captions;
  r.repeats = 5;
  r.chance_classes[0] = 28;
  r.chance_classes[1] = 8;
  r.chance_classes[2] = 8;
  r.seconds = 12.5;
  r.classifier_path = "run/label_classifier.ckpt";
  r.extractor_paths = {"x/text_motion.extractor", "x/body_hand.extractor"};
  return r;
}

TEST(QualityReportJson, ReadsBackWhatItWroteFigureForFigure) {
  const EvalRunReport original =
      report({row("real", 0.9), row("vq", 0.8), row("generated", 0.3, /*whole_body=*/false)});
  const std::string json = report_json(original);
  Result<EvalRunReport> back = parse_report_json(json, "eval.json");
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(report_json(back.value()), json);
  EXPECT_EQ(report_table(back.value()), report_table(original));
  const QualityRow& g = back.value().rows[2];
  EXPECT_TRUE(g.made[0]);
  EXPECT_FALSE(g.made[1]);                             // "not generated" stays that, never a number
  EXPECT_EQ(back.value().rows[0].fid.repetitions, 0);  // the real row has no FID
  EXPECT_EQ(back.value().extractor_paths.size(), 2u);
}

TEST(QualityReportJson, SomethingElseIsRefusedNamingTheFileAndTheField) {
  const std::string good = report_json(report({row("generated", 0.3)}));
  Result<EvalRunReport> not_json = parse_report_json("{\"rows\": [", "a.json");
  ASSERT_FALSE(not_json.ok());
  EXPECT_NE(std::string(not_json.status().message()).find("a.json: not JSON"), std::string::npos);

  std::string no_fid = good;
  no_fid.replace(no_fid.find("\"fid\""), 5, "\"fix\"");
  Result<EvalRunReport> missing = parse_report_json(no_fid, "b.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kInvalidFile);
  EXPECT_NE(std::string(missing.status().message()).find("b.json: .rows[0].fid is missing"),
            std::string::npos)
      << missing.status().message();

  Result<EvalRunReport> other = parse_report_json("{\"sessions\": 3}", "c.json");
  ASSERT_FALSE(other.ok());
  EXPECT_NE(std::string(other.status().message()).find(".rows is missing"), std::string::npos);

  std::string text_count = good;
  text_count.replace(text_count.find("\"captions\": 279"), 15, "\"captions\": \"many\"");
  EXPECT_FALSE(parse_report_json(text_count, "d.json").ok());
}

TEST(MergeReports, GeneratedRowsTakeTheirRunsNameAndDataRowsAppearOnce) {
  Result<EvalRunReport> merged =
      merge_reports({{"data", report({row("real", 0.9), row("vq", 0.8)})},
                     {"no_cl-s1", report({row("generated", 0.3)})},
                     {"with_cl-s1", report({row("real", 0.9), row("generated", 0.4)})}});
  ASSERT_TRUE(merged.ok()) << merged.status().message();
  std::vector<std::string> names;
  for (const QualityRow& r : merged.value().rows) names.push_back(r.name);
  EXPECT_EQ(names, (std::vector<std::string>{"real", "vq", "no_cl-s1", "with_cl-s1"}));
  EXPECT_DOUBLE_EQ(merged.value().seconds, 37.5);
}

TEST(MergeReports, ARuntimeRowJoinsAnInt8GroupOfItsOwn) {
  QualityRow runtime = row("runtime", 0.28);
  Result<EvalRunReport> merged = merge_reports(
      {{"with_cl-s2", report({row("generated", 0.3), runtime})}, {"demo", report({runtime})}});
  ASSERT_TRUE(merged.ok()) << merged.status().message();
  ASSERT_EQ(merged.value().rows.size(), 3u);
  EXPECT_EQ(merged.value().rows[0].name, "with_cl-s2");
  EXPECT_EQ(merged.value().rows[1].name, "with_cl-int8-s2");
  EXPECT_EQ(merged.value().rows[2].name, "demo-int8");
  const std::vector<SeedGroup> groups = seed_groups(merged.value());
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[1].name, "with_cl-int8");
}

TEST(MergeReports, ReportsOfOtherDataOrTwoRunsOfOneNameAreRefused) {
  Result<EvalRunReport> other_data = merge_reports(
      {{"a-s1", report({row("generated", 0.3)})}, {"b-s1", report({row("generated", 0.3)}, 300)}});
  ASSERT_FALSE(other_data.ok());
  EXPECT_NE(std::string(other_data.status().message()).find("not the same data"),
            std::string::npos);
  Result<EvalRunReport> twice = merge_reports(
      {{"a-s1", report({row("generated", 0.3)})}, {"a-s1", report({row("generated", 0.4)})}});
  ASSERT_FALSE(twice.ok());
  EXPECT_NE(std::string(twice.status().message()).find("two rows named a-s1"), std::string::npos);
  EXPECT_FALSE(merge_reports({}).ok());
}

// Runs of three groups, `seeds` each, the second group `gap` better than the first per seed.
EvalRunReport three_groups(int seeds, double gap, double jitter) {
  std::vector<NamedReport> runs;
  for (int s = 1; s <= seeds; ++s) {
    const double j = (s % 2 == 0 ? jitter : -jitter);
    runs.push_back({"body_only-s" + std::to_string(s),
                    report({row("generated", 0.20 + j, /*whole_body=*/false)})});
    runs.push_back({"no_cl-s" + std::to_string(s), report({row("generated", 0.20 + gap + j)})});
    runs.push_back(
        {"with_cl-s" + std::to_string(s), report({row("generated", 0.20 + 2 * gap + j)})});
  }
  Result<EvalRunReport> merged = merge_reports(runs);
  EXPECT_TRUE(merged.ok());
  return merged.value();
}

TEST(SeedGroups, RunsNamedGroupDashSeedAreSummarisedOverTheirMeans) {
  const EvalRunReport merged = three_groups(3, 0.1, 0.01);
  const std::vector<SeedGroup> groups = seed_groups(merged);
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0].name, "body_only");
  EXPECT_EQ(groups[0].rows, (std::vector<int>{0, 3, 6}));
  EXPECT_FALSE(groups[0].made[1]);
  // Seeds 0.19, 0.21, 0.19 for no_cl's base 0.3 - 0.01, + 0.01, - 0.01.
  const std::vector<double> means = {0.29, 0.31, 0.29};
  const MetricSummary expected = summarize_repetitions(means);
  EXPECT_EQ(groups[1].r_precision_top1.repetitions, 3);
  EXPECT_NEAR(groups[1].r_precision_top1.mean, expected.mean, 1e-12);
  EXPECT_NEAR(groups[1].r_precision_top1.confidence95, expected.confidence95, 1e-12);
  EXPECT_NE(seed_table(groups).find("| body_only | 3 |"), std::string::npos);
  // A name that only looks like one: "-s" without digits after it is a group of its own.
  EvalRunReport odd = report({row("generated", 0.3)});
  odd.rows[0].name = "tests-small";
  EXPECT_TRUE(seed_groups(odd).empty());
  EXPECT_EQ(seed_table({}), "");
}

std::string verdict_of(const std::string& table, const std::string& metric) {
  const std::size_t at = table.find("| " + metric + " |");
  if (at == std::string::npos) return "";
  const std::size_t end = table.find('\n', at);
  const std::string line = table.substr(at, end - at);
  const std::size_t last = line.rfind(" | ", line.size() - 3);
  return line.substr(last + 3, line.size() - last - 5);
}

TEST(OrderingTable, ShownOnlyWithSeparatedIntervalsOverSeedsOtherwiseSaysWhy) {
  const std::vector<std::string> order = {"body_only", "no_cl", "with_cl"};
  Result<std::string> shown = ordering_table(seed_groups(three_groups(3, 0.1, 0.005)), order);
  ASSERT_TRUE(shown.ok());
  EXPECT_EQ(verdict_of(shown.value(), "R-precision top-1"), "shown");
  // FID falls as base rises (0.5 - base): lower is better, so the same order is shown.
  EXPECT_EQ(verdict_of(shown.value(), "FID (lower is better)"), "shown");
  EXPECT_EQ(verdict_of(shown.value(), "pair matching body_hand top-1"),
            "shown (body_only: not generated)");

  Result<std::string> close = ordering_table(seed_groups(three_groups(3, 0.01, 0.02)), order);
  ASSERT_TRUE(close.ok());
  EXPECT_EQ(
      verdict_of(close.value(), "R-precision top-1").rfind("not shown: the intervals overlap", 0),
      0u)
      << close.value();

  Result<std::string> reversed =
      ordering_table(seed_groups(three_groups(2, 0.1, 0.005)), {"with_cl", "no_cl"});
  ASSERT_TRUE(reversed.ok());
  EXPECT_EQ(verdict_of(reversed.value(), "R-precision top-1"),
            "not shown: reversed at with_cl → no_cl");

  Result<std::string> one_seed = ordering_table(seed_groups(three_groups(1, 0.1, 0.0)), order);
  ASSERT_TRUE(one_seed.ok());
  EXPECT_NE(verdict_of(one_seed.value(), "R-precision top-1").find("have one seed each"),
            std::string::npos);

  Result<std::string> unknown = ordering_table(seed_groups(three_groups(1, 0.1, 0.0)), {"dreams"});
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(std::string(unknown.status().message()).find("body_only, no_cl, with_cl"),
            std::string::npos);
}

TEST(QualityFigure, ARuntimeGroupTakesItsFloatGroupsColourLighter) {
  Result<EvalRunReport> merged =
      merge_reports({{"no_cl-s1", report({row("generated", 0.3), row("runtime", 0.29)})},
                     {"with_cl-s1", report({row("generated", 0.35), row("runtime", 0.33)})}});
  ASSERT_TRUE(merged.ok());
  const plot::Figure figure = quality_figure(merged.value(), "int8");
  const std::vector<plot::PointSet>& points = figure.panel(1).point_sets();
  ASSERT_EQ(points.size(), 4u);  // no_cl-s1, no_cl-int8-s1, with_cl-s1, with_cl-int8-s1
  EXPECT_EQ(points[1].name, "no_cl-int8");
  for (int i : {0, 2}) {
    const plot::Color f = points[static_cast<std::size_t>(i)].color;
    const plot::Color q = points[static_cast<std::size_t>(i) + 1].color;
    EXPECT_TRUE(f.r == q.r && f.g == q.g && f.b == q.b) << i;
    EXPECT_LT(q.a, f.a) << i;
  }
  EXPECT_FALSE(points[0].color.r == points[2].color.r && points[0].color.g == points[2].color.g);
}

TEST(QualityFigure, EveryRunIsAPointInItsGroupsColourAndTheLegendNamesEachGroupOnce) {
  Result<EvalRunReport> merged =
      merge_reports({{"data", report({row("real", 0.9), row("vq", 0.8)})},
                     {"no_cl-s1", report({row("generated", 0.3)})},
                     {"no_cl-s2", report({row("generated", 0.32)})},
                     {"body_only-s1", report({row("generated", 0.25, /*whole_body=*/false)})}});
  ASSERT_TRUE(merged.ok());
  const plot::Figure figure = quality_figure(merged.value(), "ablation");
  ASSERT_EQ(figure.num_panels(), 4u);
  // Balanced accuracy: a point set per row; body_only has the body part only.
  const plot::Panel& balanced = figure.panel(1);
  ASSERT_EQ(balanced.point_sets().size(), 5u);
  std::vector<std::string> legend;
  for (const plot::PointSet& p : balanced.point_sets())
    if (!p.name.empty()) legend.push_back(p.name);
  EXPECT_EQ(legend, (std::vector<std::string>{"real", "vq", "no_cl", "body_only"}));
  EXPECT_EQ(balanced.point_sets()[4].x.size(), 1u);
  const auto same = [](plot::Color a, plot::Color b) {
    return a.r == b.r && a.g == b.g && a.b == b.b;
  };
  EXPECT_TRUE(same(balanced.point_sets()[2].color, balanced.point_sets()[3].color));
  EXPECT_FALSE(same(balanced.point_sets()[1].color, balanced.point_sets()[2].color));
  EXPECT_NEAR(balanced.point_sets()[2].y[1], 0.35, 1e-12);  // no_cl-s1's hand: 0.3 + 0.05
  EXPECT_EQ(balanced.point_sets()[2].color.a, 1.0);
  // FID: the real row has none, every other row its whole-body FID.
  const plot::Panel& fid = figure.panel(3);
  EXPECT_EQ(fid.y.scale, plot::AxisScale::kLog10);
  EXPECT_TRUE(fid.point_sets()[0].x.empty());
  EXPECT_EQ(fid.point_sets()[1].x.size(), 4u);
  // It draws: every row's point in R-precision top-1 lands inside its panel.
  Result<plot::RgbImage> image = figure.render();
  ASSERT_TRUE(image.ok()) << image.status().message();
  const plot::PanelLayout layout = figure.layout(0);
  for (const plot::PointSet& p : figure.panel(0).point_sets()) {
    const double px = layout.pixel_x(p.x[0]), py = layout.pixel_y(p.y[0]);
    EXPECT_GT(px, layout.left);
    EXPECT_LT(px, layout.right);
    EXPECT_GT(py, layout.top);
    EXPECT_LT(py, layout.bottom);
    EXPECT_NE(image.value().at(static_cast<int>(px), static_cast<int>(py)), 0xFFFFFFu);
  }
}

}  // namespace
}  // namespace t2mx::eval
