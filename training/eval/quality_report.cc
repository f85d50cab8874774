// The quality report as markdown and JSON (quality_report.h).
#include "training/eval/quality_report.h"

#include <cstdio>

#include "runtime/export/json_text.h"

namespace t2mx::eval {

bool pair_made(const bool (&made)[kNumEvalParts], int k) {
  const int parts[kNumPairs][2] = {{0, 1}, {0, 2}, {1, 2}};
  return made[parts[k][0]] && made[parts[k][1]];
}

std::string summary_cell(const MetricSummary& m, bool made) {
  if (!made) return "not generated";
  if (m.repetitions == 0) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3f ± %.3f", m.mean, m.confidence95);
  return buffer;
}

std::string report_table(const EvalRunReport& r) {
  std::string out =
      "| row | R-precision top-1 | top-2 | top-3 | MM-Dist | FID | Diversity | MultiModality |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const QualityRow& row : r.rows) {
    out += "| " + row.name + " | " + summary_cell(row.r_precision[0]) + " | " +
           summary_cell(row.r_precision[1]) + " | " + summary_cell(row.r_precision[2]) + " | " +
           summary_cell(row.mm_dist) + " | " + summary_cell(row.fid) + " | " +
           summary_cell(row.diversity) + " | " + summary_cell(row.multimodality) + " |\n";
  }
  char chance[256];
  std::snprintf(chance, sizeof chance,
                "\nBalanced label accuracy (chance: body %.3f, hand %.3f, face %.3f; %d captions, "
                "%d of them unseen combinations):\n\n",
                r.chance_classes[0] > 0 ? 1.0 / r.chance_classes[0] : 0.0,
                r.chance_classes[1] > 0 ? 1.0 / r.chance_classes[1] : 0.0,
                r.chance_classes[2] > 0 ? 1.0 / r.chance_classes[2] : 0.0, r.captions,
                r.unseen_captions);
  out += chance;
  out +=
      "| row | body action | hand gesture | face expression | body (unseen) | hand (unseen) | "
      "face (unseen) |\n| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const QualityRow& row : r.rows) {
    out += "| " + row.name;
    for (int p = 0; p < kNumEvalParts; ++p)
      out += " | " + summary_cell(row.balanced[p], row.made[p]);
    for (int p = 0; p < kNumEvalParts; ++p)
      out += " | " + summary_cell(row.balanced_by_seen[1][p], row.made[p]);
    out += " |\n";
  }
  if (!r.rows.empty() && r.rows.front().has_pairs) {
    out +=
        "\nPair matching (R-precision top-1 / MM-Dist / FID of one part's embedding against "
        "the other's):\n\n| row | body-hand | body-face | hand-face |\n| --- | --- | --- | --- |\n";
    for (const QualityRow& row : r.rows) {
      out += "| " + row.name;
      for (int k = 0; k < kNumPairs; ++k) {
        out += " | " + (pair_made(row.made, k) ? summary_cell(row.pair_r_precision[k]) + " / " +
                                                     summary_cell(row.pair_mm_dist[k]) + " / " +
                                                     summary_cell(row.pair_fid[k])
                                               : std::string("not generated"));
      }
      out += " |\n";
    }
  }
  char tail[160];
  std::snprintf(tail, sizeof tail, "\n%d repetitions, %.1f s\n", r.repeats, r.seconds);
  out += tail;
  return out;
}

namespace {

std::string summary_json(const MetricSummary& m, bool made = true) {
  if (!made) return "\"not generated\"";
  if (m.repetitions == 0) return "null";
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, "{\"mean\": %.6f, \"ci95\": %.6f, \"n\": %d}", m.mean,
                m.confidence95, m.repetitions);
  return buffer;
}

}  // namespace

std::string report_json(const EvalRunReport& r) {
  std::string out = "{\"rows\": [";
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const QualityRow& row = r.rows[i];
    if (i > 0) out += ", ";
    out += "{\"name\": " + exporter::json_string(row.name) + ", \"r_precision\": [" +
           summary_json(row.r_precision[0]) + ", " + summary_json(row.r_precision[1]) + ", " +
           summary_json(row.r_precision[2]) + "], \"mm_dist\": " + summary_json(row.mm_dist) +
           ", \"fid\": " + summary_json(row.fid) +
           ", \"diversity\": " + summary_json(row.diversity) +
           ", \"multimodality\": " + summary_json(row.multimodality) + ", \"parts\": {";
    for (int p = 0; p < kNumEvalParts; ++p) {
      if (p > 0) out += ", ";
      out += std::string("\"") + eval_part_name(static_cast<EvalPart>(p)) +
             "\": {\"balanced_accuracy\": " + summary_json(row.balanced[p], row.made[p]) +
             ", \"seen\": " + summary_json(row.balanced_by_seen[0][p], row.made[p]) +
             ", \"unseen\": " + summary_json(row.balanced_by_seen[1][p], row.made[p]) +
             ", \"count\": " + std::to_string(row.accuracy[p].count) + "}";
    }
    out += "}";
    if (row.has_pairs) {
      out += ", \"pairs\": {";
      for (int k = 0; k < kNumPairs; ++k) {
        if (k > 0) out += ", ";
        const bool made = pair_made(row.made, k);
        out += std::string("\"") + extractor_kind_name(kPairKinds[k]) +
               "\": {\"r_precision_top1\": " + summary_json(row.pair_r_precision[k], made) +
               ", \"mm_dist\": " + summary_json(row.pair_mm_dist[k], made) +
               ", \"fid\": " + summary_json(row.pair_fid[k], made) + "}";
      }
      out += "}";
    }
    out += "}";
  }
  char tail[256];
  std::snprintf(tail, sizeof tail,
                "], \"captions\": %d, \"unseen_captions\": %d, \"repeats\": %d, \"seconds\": %.3f, "
                "\"classes\": [%d, %d, %d], ",
                r.captions, r.unseen_captions, r.repeats, r.seconds, r.chance_classes[0],
                r.chance_classes[1], r.chance_classes[2]);
  out += tail;
  out += "\"classifier\": " + exporter::json_string(r.classifier_path) + ", \"extractors\": [";
  for (std::size_t i = 0; i < r.extractor_paths.size(); ++i)
    out += (i > 0 ? ", " : "") + exporter::json_string(r.extractor_paths[i]);
  out += "]}";
  return out;
}

}  // namespace t2mx::eval
