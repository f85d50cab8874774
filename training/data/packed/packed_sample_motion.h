// Turning one sample of a packed dataset back into something a person can look at: the SMPL-X
// motion its features describe (runtime/motion's MotionAssembler, as the runtime will decode
// generated features), found by index or by caption text, with its caption, labels and
// provenance as JSON. `t2mx-train data export` writes the motion through the exporters
// (runtime/export) or as a preview image (tools/plot).
//
// What comes back: the features start at the origin facing +Z on the canonical skeleton and hold
// T - 1 frames of a T-frame motion (feature_encoder.h says what they drop); a sample without
// hands gets the rest hands, one without a face the neutral face, and a face-only sample (no
// body features) the canonical skeleton standing still in its rest pose.
#pragma once

#include <cstddef>
#include <string>

#include "runtime/core/result.h"
#include "runtime/motion/skeleton.h"
#include "runtime/motion/smplx_sequence.h"
#include "training/data/packed/packed_dataset.h"

namespace t2mx::data {

// The first sample any of whose texts contains `text` (case-insensitive). Errors:
// kNotFound naming the text (and how many samples were searched).
Result<std::size_t> find_sample_by_text(const PackedDataset& dataset, const std::string& text);

// The sample's motion at 30 fps on `canonical` (the skeleton its positions were computed on).
// Errors: kOutOfRange naming the index; kInvalidArgument for a sample with no feature frame;
// the assembler's.
Result<motion::SmplxSequence> sample_motion(const PackedDataset& dataset, std::size_t index,
                                            const motion::Skeleton& canonical);

// {"index", "id", "source", "split", "quality", "form", "mirrored", "modalities": [...],
//  "feature_frames", "fps", "texts": [...], "labels": [{"track", "label", "begin_frame",
//  "end_frame", "begin_seconds", "end_seconds", "intensity"}]} on one line.
std::string sample_json(const PackedDataset& dataset, std::size_t index);

// `text` as a JSON string literal (quotes, escapes).
std::string json_string(const std::string& text);

}  // namespace t2mx::data
