// Caption tokenisation for the text and GPT stages (see caption_tokens.h).
#include "training/train/caption_tokens.h"

#include "runtime/text/clip_vocabulary_file.h"

namespace t2mx::train {

const char* default_clip_merges_path() {
  return T2MX_CLIP_MERGES;
}

Result<CaptionTokens> CaptionTokens::create(const data::PackedDataset& dataset,
                                            const std::vector<std::size_t>& samples) {
  Result<text::ClipTokenizer> tokenizer = text::load_clip_tokenizer(default_clip_merges_path());
  if (!tokenizer.ok()) return tokenizer.status().with_context("CLIP merges");
  CaptionTokens tokens;
  for (std::size_t index : samples) {
    std::vector<text::ClipContext>& contexts = tokens.by_sample_[index];
    std::vector<std::string_view> texts = dataset.sample(index).texts;
    if (texts.empty()) texts.push_back(std::string_view());
    for (std::string_view caption : texts) {
      text::ClipContext context;
      T2MX_RETURN_IF_ERROR(tokenizer->encode_context(caption, &context));
      contexts.push_back(context);
    }
  }
  return tokens;
}

}  // namespace t2mx::train
