// Table 2 statistics of a packed dataset (see dataset_report.h).
#include "training/data/report/dataset_report.h"

#include <cstdio>
#include <map>

#include "runtime/export/json_text.h"
#include "training/data/readers/text_file.h"

namespace t2mx::data {
namespace {

void add(SourceStats* s, const PackedSampleView& v) {
  ++s->sequences;
  s->mirrored += v.mirrored ? 1 : 0;
  s->frames += static_cast<std::uint64_t>(v.motion_frames);
  s->hours += v.motion_frames / 30.0 / 3600.0;
  s->texts += v.texts.size();
  for (std::string_view t : v.texts) s->words += count_words(std::string(t));
  s->body = s->body || v.modalities.body;
  s->hand = s->hand || v.modalities.hand;
  s->face = s->face || v.modalities.face;
  s->high_quality += v.quality == Quality::kHigh ? 1 : 0;
  s->train += v.split == Split::kTrain ? 1 : 0;
  s->val += v.split == Split::kVal ? 1 : 0;
  s->test += v.split == Split::kTest ? 1 : 0;
}

// 1234 -> "1.2K", 5200000 -> "5.2M", small numbers as they are.
std::string compact(double value) {
  char out[32];
  if (value >= 1e6) {
    std::snprintf(out, sizeof(out), "%.1fM", value / 1e6);
  } else if (value >= 1e3) {
    std::snprintf(out, sizeof(out), "%.1fK", value / 1e3);
  } else {
    std::snprintf(out, sizeof(out), "%.0f", value);
  }
  return out;
}

std::string duration(double hours) {
  char out[32];
  if (hours >= 1.0) {
    std::snprintf(out, sizeof(out), "%.1fh", hours);
  } else if (hours * 60.0 >= 1.0) {
    std::snprintf(out, sizeof(out), "%.1fmin", hours * 60.0);
  } else {
    std::snprintf(out, sizeof(out), "%.1fs", hours * 3600.0);
  }
  return out;
}

using exporter::json_string;

std::string json_row(const SourceStats& s) {
  char buffer[512];
  std::snprintf(
      buffer, sizeof(buffer),
      "{\"source\": %s, \"sequences\": %llu, \"mirrored\": %llu, \"frames\": %llu, "
      "\"hours\": %.6f, \"texts\": %llu, \"words\": %llu, \"modalities\": {\"body\": "
      "%s, \"hand\": %s, \"face\": %s}, \"high_quality\": %llu, \"splits\": "
      "{\"train\": %llu, \"val\": %llu, \"test\": %llu}}",
      json_string(s.source).c_str(), static_cast<unsigned long long>(s.sequences),
      static_cast<unsigned long long>(s.mirrored), static_cast<unsigned long long>(s.frames),
      s.hours, static_cast<unsigned long long>(s.texts), static_cast<unsigned long long>(s.words),
      s.body ? "true" : "false", s.hand ? "true" : "false", s.face ? "true" : "false",
      static_cast<unsigned long long>(s.high_quality), static_cast<unsigned long long>(s.train),
      static_cast<unsigned long long>(s.val), static_cast<unsigned long long>(s.test));
  return buffer;
}

}  // namespace

DatasetReport make_dataset_report(const PackedDataset& dataset) {
  std::map<std::string, SourceStats> by_source;
  DatasetReport report;
  report.total.source = "total";
  for (std::size_t i = 0; i < dataset.num_samples(); ++i) {
    const PackedSampleView v = dataset.sample(i);
    SourceStats& s = by_source[std::string(v.source)];
    s.source = std::string(v.source);
    add(&s, v);
    add(&report.total, v);
  }
  for (auto& [name, stats] : by_source) report.sources.push_back(stats);
  return report;
}

std::string modality_letters(const SourceStats& s) {
  std::string out;
  for (const auto& [present, letter] : {std::pair{s.body, "B"}, {s.hand, "H"}, {s.face, "F"}}) {
    if (!present) continue;
    if (!out.empty()) out += ",";
    out += letter;
  }
  return out.empty() ? "-" : out;
}

std::string format_report_table(const DatasetReport& report) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof(line), "%-20s %9s %8s %9s %8s %10s %8s %17s\n", "Dataset", "Sequence",
                "Frame", "Duration", "Word", "Modality", "High-q", "train/val/test");
  out += line;
  auto row = [&](const SourceStats& s) {
    char splits[64];
    std::snprintf(splits, sizeof(splits), "%llu/%llu/%llu",
                  static_cast<unsigned long long>(s.train), static_cast<unsigned long long>(s.val),
                  static_cast<unsigned long long>(s.test));
    std::snprintf(line, sizeof(line), "%-20s %9s %8s %9s %8s %10s %8llu %17s\n", s.source.c_str(),
                  compact(static_cast<double>(s.sequences)).c_str(),
                  compact(static_cast<double>(s.frames)).c_str(), duration(s.hours).c_str(),
                  compact(static_cast<double>(s.words)).c_str(), modality_letters(s).c_str(),
                  static_cast<unsigned long long>(s.high_quality), splits);
    out += line;
  };
  for (const SourceStats& s : report.sources) row(s);
  row(report.total);
  return out;
}

std::string format_report_json(const DatasetReport& report) {
  std::string out = "{\"sources\": [";
  for (std::size_t i = 0; i < report.sources.size(); ++i) {
    if (i > 0) out += ", ";
    out += json_row(report.sources[i]);
  }
  out += "], \"total\": " + json_row(report.total) + "}\n";
  return out;
}

}  // namespace t2mx::data
