// Synthetic benchmark -> packed dataset + labels JSONL (see synth_dataset_writer.h).
#include "training/data/synth/synth_dataset_writer.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <thread>
#include <vector>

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
  // Pipelined: while this thread encodes and appends chunk k, the next chunk is generated on
  // the other threads (the packed writer is sequential; generation is parallel).
  const int chunk = std::max(1, write.chunk);
  const int generators = std::max(1, write.threads - 1);
  auto generate = [&](int first) {
    const int n = std::max(0, std::min(chunk, write.count - first));
    return generate_samples(options, static_cast<std::uint64_t>(first), n,
                            first == 0 ? std::max(1, write.threads) : generators);
  };
  std::vector<SynthSample> current = generate(0);
  for (int first = 0; first < write.count; first += chunk) {
    std::vector<SynthSample> next;
    std::thread producer;
    if (first + chunk < write.count) {
      producer = std::thread([&next, &generate, first, chunk] { next = generate(first + chunk); });
    }
    Status added = Status::success();
    for (const SynthSample& s : current) {
      added = writer->add(to_motion_sample(s));
      const std::string line = labels_json_line(s) + "\n";
      if (added.is_ok() && std::fwrite(line.data(), 1, line.size(), labels) != line.size()) {
        added = Status::error(StatusCode::kIoError, "cannot write %s", labels_temp.c_str());
      }
      if (!added.is_ok()) break;
    }
    if (producer.joinable()) producer.join();
    if (!added.is_ok()) {
      std::fclose(labels);
      std::remove(labels_temp.c_str());
      return added;
    }
    if (write.progress) write.progress(first + static_cast<int>(current.size()), write.count);
    current = std::move(next);
  }
  if (std::fclose(labels) != 0) {
    std::remove(labels_temp.c_str());
    return Status::error(StatusCode::kIoError, "cannot write %s", labels_temp.c_str());
  }
  Status finished = writer->finish(options.seed);
  if (!finished.is_ok()) {
    std::remove(labels_temp.c_str());
    return finished;
  }
  if (std::rename(labels_temp.c_str(), labels_path.c_str()) != 0) {
    std::remove(labels_temp.c_str());
    return Status::error(StatusCode::kIoError, "cannot rename %s onto %s", labels_temp.c_str(),
                         labels_path.c_str());
  }
  return Status::success();
}

}  // namespace t2mx::synth
