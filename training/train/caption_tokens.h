// CLIP token contexts of every caption of the samples a stage uses, made once at stage creation
// with the shipped tokenizer (assets/clip/bpe_simple_vocab_16e6.txt.gz), so batches only pick
// one. Owns its contexts.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "runtime/core/result.h"
#include "runtime/text/clip_tokenizer.h"
#include "training/data/packed/packed_dataset.h"

namespace t2mx::train {

// The shipped CLIP merge file (a build-time path into the source tree).
const char* default_clip_merges_path();

class CaptionTokens {
 public:
  // Tokenises the texts of `samples` (a sample with no text gets one empty caption).
  static Result<CaptionTokens> create(const data::PackedDataset& dataset,
                                      const std::vector<std::size_t>& samples);
  // Captions of `sample` (>= 1), as CLIP contexts.
  const std::vector<text::ClipContext>& of(std::size_t sample) const {
    return by_sample_.at(sample);
  }

 private:
  std::map<std::size_t, std::vector<text::ClipContext>> by_sample_;
};

}  // namespace t2mx::train
