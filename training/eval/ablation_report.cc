// The ablation as one report (ablation_report.h).
#include "training/eval/ablation_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

namespace t2mx::eval {
namespace {

constexpr double kChanceTop1 = 1.0 / 32.0;  // R-precision top-1 in batches of 32

bool is_data_row(const std::string& name) {
  return name == "real" || name == "vq" || name == "retrieval";
}

// GROUP of a row named GROUP-sSEED; the whole name otherwise.
std::string group_of(const std::string& name) {
  const std::size_t dash = name.rfind("-s");
  if (dash == std::string::npos || dash == 0 || dash + 2 >= name.size()) return name;
  for (std::size_t i = dash + 2; i < name.size(); ++i)
    if (name[i] < '0' || name[i] > '9') return name;
  return name.substr(0, dash);
}

// What marks the runtime's rows and groups.
constexpr const char* kRuntimeSuffix = "-int8";

// A report's runtime row: GROUP-int8-sSEED for a report named GROUP-sSEED, NAME-int8 otherwise
// (beside the same report's generated row, and in a group of its own over seeds).
std::string runtime_name(const std::string& name) {
  const std::string group = group_of(name);
  if (group == name) return name + kRuntimeSuffix;
  return group + kRuntimeSuffix + name.substr(group.size());
}

// summary_cell, but one run (n = 1) is its mean alone: a single seed has no interval.
std::string figure(const MetricSummary& m, bool made = true) {
  if (!made || m.repetitions != 1) return summary_cell(m, made);
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", m.mean);
  return buffer;
}

// Mean +- 1.96 sd / sqrt(n) over the runs' means; empty where a run lacks the figure.
MetricSummary over_seeds(const std::vector<const MetricSummary*>& runs) {
  std::vector<double> means;
  for (const MetricSummary* m : runs) {
    if (m->repetitions == 0) return {};
    means.push_back(m->mean);
  }
  return summarize_repetitions(means);
}

}  // namespace

Result<EvalRunReport> merge_reports(const std::vector<NamedReport>& reports) {
  if (reports.empty()) return Status::error(StatusCode::kInvalidArgument, "no reports to merge");
  const EvalRunReport& first = reports.front().report;
  EvalRunReport out;
  out.captions = first.captions;
  out.unseen_captions = first.unseen_captions;
  out.repeats = first.repeats;
  std::copy(std::begin(first.chance_classes), std::end(first.chance_classes),
            std::begin(out.chance_classes));
  out.classifier_path = first.classifier_path;
  out.extractor_paths = first.extractor_paths;
  std::set<std::string> names;
  for (const NamedReport& named : reports) {
    const EvalRunReport& r = named.report;
    if (r.captions != first.captions || r.unseen_captions != first.unseen_captions) {
      return Status::error(StatusCode::kInvalidArgument,
                           "%s scored %d captions (%d unseen), %s %d (%d): not the same data",
                           named.name.c_str(), r.captions, r.unseen_captions,
                           reports.front().name.c_str(), first.captions, first.unseen_captions);
    }
    if (!std::equal(std::begin(r.chance_classes), std::end(r.chance_classes),
                    std::begin(first.chance_classes))) {
      return Status::error(StatusCode::kInvalidArgument,
                           "%s and %s have different label classes: not the same classifier",
                           named.name.c_str(), reports.front().name.c_str());
    }
    out.seconds += r.seconds;
    for (const QualityRow& row : r.rows) {
      QualityRow copy = row;
      if (row.name == "generated") {
        copy.name = named.name;
      } else if (row.name == "runtime") {
        copy.name = runtime_name(named.name);
      } else if (is_data_row(row.name) && names.count(row.name) != 0) {
        continue;  // the same data, scored again by another run's eval
      }
      if (!names.insert(copy.name).second) {
        return Status::error(StatusCode::kInvalidArgument,
                             "two rows named %s (give each report a name of its own)",
                             copy.name.c_str());
      }
      out.rows.push_back(std::move(copy));
    }
  }
  return out;
}

std::vector<SeedGroup> seed_groups(const EvalRunReport& merged) {
  std::vector<SeedGroup> groups;
  for (std::size_t i = 0; i < merged.rows.size(); ++i) {
    const std::string& name = merged.rows[i].name;
    const std::string group = group_of(name);
    if (group == name) continue;
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const SeedGroup& g) { return g.name == group; });
    if (it == groups.end()) {
      groups.push_back({});
      it = groups.end() - 1;
      it->name = group;
    }
    it->rows.push_back(static_cast<int>(i));
  }
  for (SeedGroup& g : groups) {
    std::vector<const MetricSummary*> r, f, b[kNumEvalParts], pr[kNumPairs];
    for (const int i : g.rows) {
      const QualityRow& row = merged.rows[static_cast<std::size_t>(i)];
      r.push_back(&row.r_precision[0]);
      f.push_back(&row.fid);
      for (int p = 0; p < kNumEvalParts; ++p) {
        g.made[p] = g.made[p] && row.made[p];
        b[p].push_back(&row.balanced[p]);
      }
      for (int k = 0; k < kNumPairs; ++k) pr[k].push_back(&row.pair_r_precision[k]);
    }
    g.r_precision_top1 = over_seeds(r);
    g.fid = over_seeds(f);
    for (int p = 0; p < kNumEvalParts; ++p) g.balanced[p] = over_seeds(b[p]);
    for (int k = 0; k < kNumPairs; ++k) g.pair_r_precision[k] = over_seeds(pr[k]);
  }
  return groups;
}

std::string seed_table(const std::vector<SeedGroup>& groups) {
  if (groups.empty()) return "";
  std::string out =
      "| group | seeds | R-precision top-1 | FID | body action | hand gesture | face expression "
      "| body-hand | body-face | hand-face |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const SeedGroup& g : groups) {
    out += "| " + g.name + " | " + std::to_string(g.rows.size()) + " | " +
           figure(g.r_precision_top1) + " | " + figure(g.fid);
    for (int p = 0; p < kNumEvalParts; ++p) out += " | " + figure(g.balanced[p], g.made[p]);
    for (int k = 0; k < kNumPairs; ++k)
      out += " | " + figure(g.pair_r_precision[k], pair_made(g.made, k));
    out += " |\n";
  }
  return out;
}

Result<std::string> ordering_table(const std::vector<SeedGroup>& groups,
                                   const std::vector<std::string>& order) {
  std::vector<const SeedGroup*> chain;
  for (const std::string& name : order) {
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const SeedGroup& g) { return g.name == name; });
    if (it == groups.end()) {
      std::string known;
      for (const SeedGroup& g : groups) known += (known.empty() ? "" : ", ") + g.name;
      return Status::error(StatusCode::kInvalidArgument, "no runs of group '%s' (groups: %s)",
                           name.c_str(), known.empty() ? "none" : known.c_str());
    }
    chain.push_back(&*it);
  }
  struct Metric {
    std::string name;
    bool higher_is_better;
    int pair;  // -1: not a pair metric
  };
  std::vector<Metric> metrics = {{"R-precision top-1", true, -1}, {"FID", false, -1}};
  for (int k = 0; k < kNumPairs; ++k)
    metrics.push_back(
        {std::string("pair matching ") + extractor_kind_name(kPairKinds[k]) + " top-1", true, k});
  std::string out =
      "| metric | expected ordering, worst first (over seeds) | verdict |\n| --- | --- | --- |\n";
  for (const Metric& metric : metrics) {
    std::vector<std::pair<const SeedGroup*, MetricSummary>> held;
    std::string skipped;
    for (const SeedGroup* g : chain) {
      if (metric.pair >= 0 && !pair_made(g->made, metric.pair)) {
        skipped += (skipped.empty() ? "" : ", ") + g->name;
        continue;
      }
      held.push_back({g, metric.pair >= 0
                             ? g->pair_r_precision[metric.pair]
                             : (metric.higher_is_better ? g->r_precision_top1 : g->fid)});
    }
    std::string ordering, reversed, overlapping, few_seeds;
    const double sign = metric.higher_is_better ? 1.0 : -1.0;
    for (std::size_t i = 0; i < held.size(); ++i) {
      const auto& [g, m] = held[i];
      ordering += (ordering.empty() ? "" : " → ") + g->name + " " + figure(m);
      if (m.repetitions < 2) few_seeds += (few_seeds.empty() ? "" : ", ") + g->name;
      if (i == 0) continue;
      const MetricSummary& a = held[i - 1].second;
      const std::string step = held[i - 1].first->name + " → " + g->name;
      if (sign * (m.mean - a.mean) <= 0.0)
        reversed += (reversed.empty() ? "" : ", ") + step;
      else if (sign * (m.mean - a.mean) <= m.confidence95 + a.confidence95)
        overlapping += (overlapping.empty() ? "" : ", ") + step;
    }
    std::string verdict;
    if (held.size() < 2) {
      verdict = "not shown: fewer than two groups make it";
    } else if (!reversed.empty()) {
      verdict = "not shown: reversed at " + reversed;
    } else if (!few_seeds.empty()) {
      verdict =
          "not shown: the means are in order, but " + few_seeds +
          (few_seeds.find(',') == std::string::npos ? " has one seed" : " have one seed each") +
          " (an interval over seeds needs at least 2)";
    } else if (!overlapping.empty()) {
      verdict = "not shown: the intervals overlap at " + overlapping;
    } else {
      verdict = "shown";
    }
    if (!skipped.empty()) verdict += " (" + skipped + ": not generated)";
    out += "| " + metric.name + (metric.higher_is_better ? "" : " (lower is better)") + " | " +
           ordering + " | " + verdict + " |\n";
  }
  return out;
}

namespace {

// Where rows go in each category of a panel: spread over 0.7 of the category's width.
double row_offset(std::size_t row, std::size_t rows) {
  if (rows < 2) return 0.0;
  return -0.35 + 0.7 * static_cast<double>(row) / static_cast<double>(rows - 1);
}

// A categorical panel: x from -0.5 to categories - 0.5 without ticks, each category's name
// written inside the top of the plot area at `label_y`.
plot::Panel& category_panel(plot::Figure& fig, int row, int column, const std::string& title,
                            const std::vector<std::string>& categories, double label_y) {
  plot::Panel& panel = fig.add_panel(row, column);
  panel.title = title;
  panel.x.ticks = false;
  panel.x.min = -0.5;
  panel.x.max = static_cast<double>(categories.size()) - 0.5;
  panel.legend = plot::LegendPlace::kNone;
  for (std::size_t c = 0; c < categories.size(); ++c) {
    plot::TextLabel label{static_cast<double>(c), label_y, categories[c]};
    label.anchor = plot::TextAnchor::kBelow;
    label.color = plot::kGrey;
    panel.add(label);
  }
  return panel;
}

// A dashed grey chance mark across category c at height y.
void chance_mark(plot::Panel& panel, double c, double y) {
  plot::LineSeries mark;
  mark.x = {c - 0.45, c + 0.45};
  mark.y = {y, y};
  mark.color = plot::kGrey;
  mark.style = plot::LineStyle::kDashed;
  mark.width = 1.2;
  panel.add(mark);
}

// Row `row`'s figures in a panel: a point per category with its 95 % interval; categories whose
// summary has no repetitions (or is not generated) are skipped. `name` labels the legend.
void add_row(plot::Panel& panel, const std::vector<MetricSummary>& values,
             const std::vector<bool>& made, double offset, plot::Color color,
             const std::string& name) {
  plot::PointSet points;
  points.name = name;
  points.color = color;
  points.radius = 3.5;
  plot::SegmentSet bars;
  bars.color = color;
  bars.width = 1.5;
  for (std::size_t c = 0; c < values.size(); ++c) {
    if (!made[c] || values[c].repetitions == 0) continue;
    const double x = static_cast<double>(c) + offset;
    points.x.push_back(x);
    points.y.push_back(values[c].mean);
    bars.segments.push_back(
        {x, values[c].mean - values[c].confidence95, x, values[c].mean + values[c].confidence95});
  }
  panel.add(bars);
  panel.add(points);
}

}  // namespace

plot::Figure quality_figure(const EvalRunReport& merged, const std::string& title) {
  plot::Figure fig(1400, 900, 2, 2);
  fig.title = title;
  // One colour per group (a data row is its own group), in order of first appearance; a runtime
  // group (GROUP-int8) takes its float group's colour, lighter, so the pairs read together. The
  // legend names each group once.
  std::map<std::string, int> colour_of;
  std::set<std::string> named;
  std::vector<plot::Color> colours;
  std::vector<std::string> legend_names;
  const std::string int8 = kRuntimeSuffix;
  for (const QualityRow& row : merged.rows) {
    const std::string group = group_of(row.name);
    const bool runtime = group.size() > int8.size() &&
                         group.compare(group.size() - int8.size(), int8.size(), int8) == 0;
    const std::string base = runtime ? group.substr(0, group.size() - int8.size()) : group;
    if (colour_of.count(base) == 0) colour_of[base] = static_cast<int>(colour_of.size());
    const plot::Color colour = plot::palette_color(colour_of[base]);
    colours.push_back(runtime ? plot::with_alpha(colour, 0.4) : colour);
    legend_names.push_back(named.insert(group).second ? group : "");
  }
  // Each row's points in `panel`: the figures `values(row)` gives, those `made(row)` allows.
  const auto add_rows = [&](plot::Panel& panel, bool legend, const auto& values, const auto& made) {
    for (std::size_t i = 0; i < merged.rows.size(); ++i) {
      const QualityRow& row = merged.rows[i];
      add_row(panel, values(row), made(row), row_offset(i, merged.rows.size()), colours[i],
              legend ? legend_names[i] : "");
    }
  };
  const auto pairs_made = [](const QualityRow& row) {
    std::vector<bool> made;
    for (int k = 0; k < kNumPairs; ++k) made.push_back(row.has_pairs && pair_made(row.made, k));
    return made;
  };
  // A panel is filled before the next is added (add_panel may move the panels).
  {
    plot::Panel& r = category_panel(fig, 0, 0, "text-motion R-precision (batches of 32)",
                                    {"top-1", "top-2", "top-3"}, 1.14);
    r.y = {"R-precision", "", plot::AxisScale::kLinear, 0.0, 1.15};
    for (int k = 0; k < 3; ++k) chance_mark(r, k, (k + 1) * kChanceTop1);
    add_rows(
        r, false,
        [](const QualityRow& row) {
          return std::vector<MetricSummary>(std::begin(row.r_precision), std::end(row.r_precision));
        },
        [](const QualityRow&) { return std::vector<bool>(3, true); });
  }
  {
    plot::Panel& b = category_panel(fig, 0, 1, "balanced label accuracy (dashed: chance)",
                                    {"body action", "hand gesture", "face expression"}, 1.14);
    b.y = {"balanced accuracy", "", plot::AxisScale::kLinear, 0.0, 1.15};
    b.legend = plot::LegendPlace::kOutsideRight;
    for (int p = 0; p < kNumEvalParts; ++p)
      if (merged.chance_classes[p] > 0) chance_mark(b, p, 1.0 / merged.chance_classes[p]);
    add_rows(
        b, true,
        [](const QualityRow& row) {
          return std::vector<MetricSummary>(std::begin(row.balanced), std::end(row.balanced));
        },
        [](const QualityRow& row) {
          return std::vector<bool>(std::begin(row.made), std::end(row.made));
        });
  }
  {
    plot::Panel& m = category_panel(fig, 1, 0, "pair matching R-precision top-1 (dashed: chance)",
                                    {"body-hand", "body-face", "hand-face"}, 1.14);
    m.y = {"R-precision top-1", "", plot::AxisScale::kLinear, 0.0, 1.15};
    for (int k = 0; k < kNumPairs; ++k) chance_mark(m, k, kChanceTop1);
    add_rows(
        m, false,
        [](const QualityRow& row) {
          return std::vector<MetricSummary>(std::begin(row.pair_r_precision),
                                            std::end(row.pair_r_precision));
        },
        pairs_made);
  }
  // FID on a log axis over whole decades of what there is to show.
  double lo = INFINITY, hi = 0.0;
  for (const QualityRow& row : merged.rows) {
    const MetricSummary* all[] = {&row.fid, &row.pair_fid[0], &row.pair_fid[1], &row.pair_fid[2]};
    for (const MetricSummary* s : all) {
      if (s->repetitions == 0 || s->mean <= 0.0) continue;
      lo = std::min(lo, std::max(s->mean - s->confidence95, s->mean * 0.5));
      hi = std::max(hi, s->mean + s->confidence95);
    }
  }
  if (!(hi > 0.0)) lo = 0.1, hi = 1.0;
  const double decade_lo = std::pow(10.0, std::floor(std::log10(lo)));
  const double decade_hi = std::pow(10.0, std::ceil(std::log10(hi) + 0.15));
  plot::Panel& f =
      category_panel(fig, 1, 1, "FID against the real motions (lower is better)",
                     {"text-motion", "body-hand", "body-face", "hand-face"}, decade_hi);
  f.y = {"FID", "", plot::AxisScale::kLog10, decade_lo, decade_hi};
  f.legend = plot::LegendPlace::kOutsideRight;  // empty: keeps the column as wide as above
  add_rows(
      f, false,
      [](const QualityRow& row) {
        return std::vector<MetricSummary>{row.fid, row.pair_fid[0], row.pair_fid[1],
                                          row.pair_fid[2]};
      },
      [&](const QualityRow& row) {
        std::vector<bool> made = {true};
        for (const bool b : pairs_made(row)) made.push_back(b);
        return made;
      });
  return fig;
}

}  // namespace t2mx::eval
