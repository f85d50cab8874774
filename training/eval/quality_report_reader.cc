// report_json's output read back (quality_report.h). nlohmann-json here only: the writers stay
// the project's own (docs/untrusted-input.md), and this host-tool reader needs a real parser.
#include <exception>
#include <string>

#include <nlohmann/json.hpp>

#include "training/eval/quality_report.h"

namespace t2mx::eval {
namespace {

using Json = nlohmann::json;

// Thrown inside the reader only, turned into a Status at its edge.
struct FieldError {
  std::string field;
  std::string problem;
};

const Json& field(const Json& object, const char* name, const std::string& path) {
  if (!object.is_object() || !object.contains(name))
    throw FieldError{path + "." + name, "is missing"};
  return object.at(name);
}

double number(const Json& value, const std::string& path) {
  if (!value.is_number()) throw FieldError{path, "is not a number"};
  return value.get<double>();
}

int integer(const Json& value, const std::string& path) {
  if (!value.is_number_integer()) throw FieldError{path, "is not an integer"};
  return value.get<int>();
}

// A summary as summary_json writes it: {"mean", "ci95", "n"}, null (not applicable) or
// "not generated". Returns false for "not generated".
bool summary(const Json& value, const std::string& path, MetricSummary* out) {
  *out = MetricSummary{};
  if (value.is_null()) return true;
  if (value.is_string() && value.get<std::string>() == "not generated") return false;
  if (!value.is_object()) throw FieldError{path, "is not a summary ({mean, ci95, n}, null)"};
  out->mean = number(field(value, "mean", path), path + ".mean");
  out->confidence95 = number(field(value, "ci95", path), path + ".ci95");
  out->repetitions = integer(field(value, "n", path), path + ".n");
  return true;
}

void read_summary(const Json& object, const char* name, const std::string& path,
                  MetricSummary* out) {
  if (!summary(field(object, name, path), path + "." + name, out))
    throw FieldError{path + "." + name, "is \"not generated\" where every row has a figure"};
}

QualityRow read_row(const Json& j, const std::string& path) {
  QualityRow row;
  const Json& name = field(j, "name", path);
  if (!name.is_string()) throw FieldError{path + ".name", "is not a string"};
  row.name = name.get<std::string>();
  const Json& r = field(j, "r_precision", path);
  if (!r.is_array() || r.size() != 3)
    throw FieldError{path + ".r_precision", "is not an array of 3"};
  for (int k = 0; k < 3; ++k) {
    const std::string at = path + ".r_precision[" + std::to_string(k) + "]";
    if (!summary(r[static_cast<std::size_t>(k)], at, &row.r_precision[k]))
      throw FieldError{at, "is \"not generated\""};
  }
  read_summary(j, "mm_dist", path, &row.mm_dist);
  read_summary(j, "fid", path, &row.fid);
  read_summary(j, "diversity", path, &row.diversity);
  read_summary(j, "multimodality", path, &row.multimodality);
  const Json& parts = field(j, "parts", path);
  for (int p = 0; p < kNumEvalParts; ++p) {
    const char* part = eval_part_name(static_cast<EvalPart>(p));
    const std::string at = path + ".parts." + part;
    const Json& o = field(parts, part, path + ".parts");
    row.made[p] =
        summary(field(o, "balanced_accuracy", at), at + ".balanced_accuracy", &row.balanced[p]);
    summary(field(o, "seen", at), at + ".seen", &row.balanced_by_seen[0][p]);
    summary(field(o, "unseen", at), at + ".unseen", &row.balanced_by_seen[1][p]);
    row.accuracy[p].count = integer(field(o, "count", at), at + ".count");
  }
  if (j.contains("pairs")) {
    row.has_pairs = true;
    const Json& pairs = j.at("pairs");
    for (int k = 0; k < kNumPairs; ++k) {
      const char* pair = extractor_kind_name(kPairKinds[k]);
      const std::string at = path + ".pairs." + pair;
      const Json& o = field(pairs, pair, path + ".pairs");
      summary(field(o, "r_precision_top1", at), at + ".r_precision_top1", &row.pair_r_precision[k]);
      summary(field(o, "mm_dist", at), at + ".mm_dist", &row.pair_mm_dist[k]);
      summary(field(o, "fid", at), at + ".fid", &row.pair_fid[k]);
    }
  }
  return row;
}

}  // namespace

Result<EvalRunReport> parse_report_json(const std::string& text, const std::string& what) {
  const Json j = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded())
    return Status::error(StatusCode::kInvalidFile, "%s: not JSON", what.c_str());
  EvalRunReport report;
  try {
    const Json& rows = field(j, "rows", "");
    if (!rows.is_array()) throw FieldError{".rows", "is not an array"};
    for (std::size_t i = 0; i < rows.size(); ++i)
      report.rows.push_back(read_row(rows[i], ".rows[" + std::to_string(i) + "]"));
    report.captions = integer(field(j, "captions", ""), ".captions");
    report.unseen_captions = integer(field(j, "unseen_captions", ""), ".unseen_captions");
    report.repeats = integer(field(j, "repeats", ""), ".repeats");
    report.seconds = number(field(j, "seconds", ""), ".seconds");
    const Json& classes = field(j, "classes", "");
    if (!classes.is_array() || classes.size() != kNumEvalParts)
      throw FieldError{".classes", "is not an array of 3"};
    for (int p = 0; p < kNumEvalParts; ++p)
      report.chance_classes[p] = integer(classes[static_cast<std::size_t>(p)], ".classes");
    const Json& classifier = field(j, "classifier", "");
    if (!classifier.is_string()) throw FieldError{".classifier", "is not a string"};
    report.classifier_path = classifier.get<std::string>();
    const Json& extractors = field(j, "extractors", "");
    if (!extractors.is_array()) throw FieldError{".extractors", "is not an array"};
    for (const Json& e : extractors) {
      if (!e.is_string()) throw FieldError{".extractors", "holds a non-string"};
      report.extractor_paths.push_back(e.get<std::string>());
    }
  } catch (const FieldError& e) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: %s %s (not a t2mx-train eval --json report?)", what.c_str(),
                         e.field.c_str(), e.problem.c_str());
  } catch (const std::exception& e) {  // a number out of int's range, ...
    return Status::error(StatusCode::kInvalidFile, "%s: %s", what.c_str(), e.what());
  }
  return report;
}

}  // namespace t2mx::eval
