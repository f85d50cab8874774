// The statistics report of a packed dataset in the form of the paper's Table 2: per source the
// number of sequences, frames, duration, text words and the modalities it carries (B, H, F),
// plus quality and split counts and a total row; as an aligned text table or as JSON.
// Frames are the 30 fps motion frames; words are whitespace-separated words over all texts.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "training/data/packed/packed_dataset.h"

namespace t2mx::data {

struct SourceStats {
  std::string source;  // "total" for the total row
  std::uint64_t sequences = 0;
  std::uint64_t mirrored = 0;
  std::uint64_t frames = 0;
  double hours = 0.0;
  std::uint64_t texts = 0;
  std::uint64_t words = 0;
  bool body = false;
  bool hand = false;
  bool face = false;
  std::uint64_t high_quality = 0;  // sequences tagged high
  std::uint64_t train = 0;
  std::uint64_t val = 0;
  std::uint64_t test = 0;
};

struct DatasetReport {
  std::vector<SourceStats> sources;  // sorted by name
  SourceStats total;
};

DatasetReport make_dataset_report(const PackedDataset& dataset);

// "B,H,F" style modality list ("-" when none).
std::string modality_letters(const SourceStats& s);

// Table 2 layout: Dataset | Sequences | Frames | Duration | Words | Modalities, with K/M
// suffixes as the paper prints them, then quality and split columns.
std::string format_report_table(const DatasetReport& report);
// {"sources": [{...}], "total": {...}} with exact counts.
std::string format_report_json(const DatasetReport& report);

}  // namespace t2mx::data
