// Synthetic benchmark -> packed dataset + labels JSONL (see synth_dataset_writer.h).
#include "training/data/synth/synth_dataset_writer.h"

#include <algorithm>
#include <cstdio>
#include <memory>

#include "training/data/packed/packed_writer.h"

namespace t2mx::synth {
namespace {

void append_json_string(std::string* out, const std::string& text) {
  out->push_back('"');
  for (char c : text) {
    if (c == '"' || c == '\\') {
      out->push_back('\\');
      out->push_back(c);
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof(escaped), "\\u%04x", c);
      *out += escaped;
    } else {
      out->push_back(c);
    }
  }
  out->push_back('"');
}

}  // namespace

std::string labels_json_line(const SynthSample& s) {
  std::string line = "{\"id\": ";
  append_json_string(&line, s.id);
  line += ", \"subset\": ";
  append_json_string(&line, subset_spec(s.subset).name);
  line += ", \"split\": ";
  append_json_string(&line, data::split_name(s.split));
  line += ", \"num_frames\": " + std::to_string(s.sequence.frames.size());
  line += ", \"caption\": ";
  append_json_string(&line, s.caption);
  line += ", \"labels\": [";
  for (std::size_t i = 0; i < s.labels.size(); ++i) {
    const SynthLabel& l = s.labels[i];
    char numbers[160];
    std::snprintf(numbers, sizeof(numbers),
                  ", \"start_frame\": %d, \"end_frame\": %d, \"intensity\": %.4f, \"coupled\": %s}",
                  l.start_frame, l.end_frame, static_cast<double>(l.intensity),
                  l.coupled ? "true" : "false");
    line += i == 0 ? "{\"part\": " : ", {\"part\": ";
    append_json_string(&line, part_name(l.part));
    line += ", \"label\": ";
    append_json_string(&line, label_name(l));
    line += ", \"side\": ";
    append_json_string(&line, side_name(l.side));
    line += numbers;
  }
  line += "]}";
  return line;
}

Status write_synth_dataset(const SynthOptions& options, const SynthWriteOptions& write) {
  if (write.count < 0) {
    return Status::error(StatusCode::kInvalidArgument, "count must be >= 0, got %d", write.count);
  }
  T2MX_ASSIGN_OR_RETURN(std::unique_ptr<data::PackedDatasetWriter> writer,
                        data::PackedDatasetWriter::create(write.path, &options.skeleton));
  const std::string labels_path = write.path + ".labels.jsonl";
  const std::string labels_temp = labels_path + ".tmp";
  std::FILE* labels = std::fopen(labels_temp.c_str(), "wb");
  if (labels == nullptr) {
    return Status::error(StatusCode::kIoError, "cannot create %s", labels_temp.c_str());
  }
  const int chunk = std::max(1, write.chunk);
  for (int first = 0; first < write.count; first += chunk) {
    const int n = std::min(chunk, write.count - first);
    const std::vector<SynthSample> samples =
        generate_samples(options, static_cast<std::uint64_t>(first), n, write.threads);
    for (const SynthSample& s : samples) {
      Status added = writer->add(to_motion_sample(s));
      const std::string line = labels_json_line(s) + "\n";
      if (added.ok() && std::fwrite(line.data(), 1, line.size(), labels) != line.size()) {
        added = Status::error(StatusCode::kIoError, "cannot write %s", labels_temp.c_str());
      }
      if (!added.ok()) {
        std::fclose(labels);
        std::remove(labels_temp.c_str());
        return added;
      }
    }
    if (write.progress) write.progress(first + n, write.count);
  }
  if (std::fclose(labels) != 0) {
    std::remove(labels_temp.c_str());
    return Status::error(StatusCode::kIoError, "cannot write %s", labels_temp.c_str());
  }
  Status finished = writer->finish(options.seed);
  if (!finished.ok()) {
    std::remove(labels_temp.c_str());
    return finished;
  }
  if (std::rename(labels_temp.c_str(), labels_path.c_str()) != 0) {
    std::remove(labels_temp.c_str());
    return Status::error(StatusCode::kIoError, "cannot rename %s onto %s", labels_temp.c_str(),
                         labels_path.c_str());
  }
  return Status::ok();
}

}  // namespace t2mx::synth
