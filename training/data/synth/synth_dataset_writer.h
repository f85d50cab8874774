// Writing a synthetic benchmark run to disk: the samples go into one packed dataset file
// (training/data/packed, `.t2mxdata`: features, caption, modality masks, labels), and the full
// ground truth goes beside it in "<path>.labels.jsonl", one JSON object per sample in index
// order:
//   {"id": "synth_00000007", "subset": "body_hand", "split": "train", "num_frames": 212,
//    "caption": "...", "labels": [{"part": "body", "label": "wave", "side": "left",
//    "start_frame": 12, "end_frame": 80, "intensity": 0.8123, "coupled": false}, ...]}
// (frames at 30 fps, [start, end)). Samples are generated in chunks on `threads` threads and
// appended in index order, so the files are byte-identical for any thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "runtime/core/status.h"
#include "training/data/synth/synth_generator.h"

namespace t2mx::synth {

struct SynthWriteOptions {
  std::string path;  // the .t2mxdata file
  int count = 0;     // sequences, indices [0, count)
  int threads = 2;
  int chunk = 256;  // sequences generated per parallel batch (bounds memory)
  // Called after every chunk with (written, count); may be empty.
  std::function<void(int, int)> progress;
};

// One line of the labels file (no trailing newline).
std::string labels_json_line(const SynthSample& sample);

// Generates and writes. Errors: the packed writer's (naming the path or the sample), kIoError
// naming the labels file.
Status write_synth_dataset(const SynthOptions& options, const SynthWriteOptions& write);

}  // namespace t2mx::synth
