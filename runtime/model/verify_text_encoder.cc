// Semantic check of the text encoder: configuration, CLIP tokenizer layout, embeddings,
// transformer blocks, final norm and projection.
#include <algorithm>
#include <cstring>
#include <string_view>
#include <vector>

#include "runtime/core/printable.h"
#include "runtime/core/sha256.h"
#include "runtime/model/verify_context.h"

namespace t2mx::model {
namespace {

// CLIP's bytes_to_unicode: byte index i of the vocabulary -> its code point.
std::uint32_t clip_byte_code_point(std::uint32_t index) {
  auto printable = [](std::uint32_t b) {
    return (b >= '!' && b <= '~') || (b >= 0xa1 && b <= 0xac) || (b >= 0xae && b <= 0xff);
  };
  std::uint32_t seen = 0;
  for (std::uint32_t b = 0; b < 256; ++b)
    if (printable(b) && seen++ == index) return b;
  std::uint32_t n = 0;
  for (std::uint32_t b = 0; b < 256; ++b) {
    if (printable(b)) continue;
    if (seen++ == index) return 256 + n;
    ++n;
  }
  return 0;
}

std::size_t encode_utf8(std::uint32_t cp, char* out) {
  if (cp < 0x80) {
    out[0] = static_cast<char>(cp);
    return 1;
  }
  if (cp < 0x800) {
    out[0] = static_cast<char>(0xc0 | (cp >> 6));
    out[1] = static_cast<char>(0x80 | (cp & 0x3f));
    return 2;
  }
  out[0] = static_cast<char>(0xe0 | (cp >> 12));
  out[1] = static_cast<char>(0x80 | ((cp >> 6) & 0x3f));
  out[2] = static_cast<char>(0x80 | (cp & 0x3f));
  return 3;
}

bool equals(const flatbuffers::String* s, const char* bytes, std::size_t length) {
  return s->size() == length && std::memcmp(s->data(), bytes, length) == 0;
}

Status verify_tokenizer(VerifyContext& ctx, const fb::TextEncoder& text) {
  auto scope = ctx.path.field("tokenizer");
  const fb::Tokenizer& t = *text.tokenizer();
  const auto& vocab = *t.vocab();
  const auto& merges = *t.merges();
  const std::uint64_t expected = 512ull + merges.size() + 2;
  if (vocab.size() != text.vocab_size() || vocab.size() != expected) {
    auto f = ctx.path.field("vocab");
    return ctx.fail("%u entries, expected vocab_size %u == 512 + %u merges + 2", vocab.size(),
                    text.vocab_size(), merges.size());
  }
  {
    auto f = ctx.path.field("vocab");
    for (std::uint32_t i = 0; i < 512; ++i) {
      char symbol[8];
      std::size_t n = encode_utf8(clip_byte_code_point(i % 256), symbol);
      if (i >= 256) {
        std::memcpy(symbol + n, "</w>", 4);
        n += 4;
      }
      if (!equals(vocab.Get(i), symbol, n)) {
        auto index = ctx.path.index(i);
        return ctx.fail("not CLIP's byte symbol %u%s", i % 256, i >= 256 ? " + </w>" : "");
      }
    }
  }
  for (flatbuffers::uoffset_t i = 0; i < merges.size(); ++i) {
    const flatbuffers::String* merge = merges.Get(i);
    const char* space = static_cast<const char*>(std::memchr(merge->data(), ' ', merge->size()));
    const std::size_t left = space ? static_cast<std::size_t>(space - merge->data()) : 0;
    if (space == nullptr || left == 0 || left + 1 == merge->size() ||
        std::memchr(space + 1, ' ', merge->size() - left - 1) != nullptr) {
      auto f = ctx.path.field("merges");
      auto index = ctx.path.index(i);
      return ctx.fail("expected \"left right\" with exactly one space");
    }
    const flatbuffers::String* merged = vocab.Get(512 + i);
    if (merged->size() != merge->size() - 1 ||
        std::memcmp(merged->data(), merge->data(), left) != 0 ||
        std::memcmp(merged->data() + left, space + 1, merge->size() - left - 1) != 0) {
      auto f = ctx.path.field("vocab");
      auto index = ctx.path.index(512 + i);
      return ctx.fail("is not merges[%u] joined", i);
    }
  }
  {
    // A merge listed twice has two ranks: BPE would apply whichever a tokenizer finds first, so
    // two readers of one file could disagree on the ids. Sorted copies find repeats in
    // O(n log n) (CLIP has 48,894 merges).
    std::vector<std::pair<std::string_view, flatbuffers::uoffset_t>> sorted;
    sorted.reserve(merges.size());
    for (flatbuffers::uoffset_t i = 0; i < merges.size(); ++i)
      sorted.emplace_back(std::string_view(merges.Get(i)->data(), merges.Get(i)->size()), i);
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t k = 1; k < sorted.size(); ++k) {
      if (sorted[k].first == sorted[k - 1].first) {
        auto f = ctx.path.field("merges");
        auto index = ctx.path.index(sorted[k].second);
        return ctx.fail("repeats merges[%u] (each merge has one rank)", sorted[k - 1].second);
      }
    }
  }
  const std::uint32_t sot = vocab.size() - 2, eot = vocab.size() - 1;
  if (t.sot_token() != sot || !equals(vocab.Get(sot), "<|startoftext|>", 15)) {
    auto f = ctx.path.field("sot_token");
    return ctx.fail("%u, expected %u with vocab entry <|startoftext|>", t.sot_token(), sot);
  }
  if (t.eot_token() != eot || !equals(vocab.Get(eot), "<|endoftext|>", 13)) {
    auto f = ctx.path.field("eot_token");
    return ctx.fail("%u, expected %u with vocab entry <|endoftext|>", t.eot_token(), eot);
  }
  // The merges are the ones the text encoder was trained with (schema: merges_sha256).
  auto f = ctx.path.field("merges_sha256");
  if (t.merges_sha256() == nullptr) return ctx.fail("missing");
  Sha256 hash;
  for (flatbuffers::uoffset_t i = 0; i < merges.size(); ++i) {
    hash.update(merges.Get(i)->data(), merges.Get(i)->size());
    hash.update("\n", 1);
  }
  char hex[65];
  hash.finish_hex(hex);
  if (!equals(t.merges_sha256(), hex, 64)) {
    char shown[72];
    escape_unprintable(t.merges_sha256()->c_str(),
                       t.merges_sha256()->size() < 64 ? t.merges_sha256()->size() : 64, shown,
                       sizeof shown);
    return ctx.fail("'%s', but the merges hash to %s (merges edited, or another tokenizer)", shown,
                    hex);
  }
  return Status::success();
}

}  // namespace

Status verify_text_encoder(VerifyContext& ctx, const fb::TextEncoder& text) {
  auto scope = ctx.path.field("text_encoder");
  const std::pair<const char*, std::uint32_t> sizes[] = {{"width", text.width()},
                                                         {"num_heads", text.num_heads()},
                                                         {"ff_dim", text.ff_dim()},
                                                         {"embed_dim", text.embed_dim()}};
  for (const auto& [name, value] : sizes) {
    if (value == 0) {
      auto f = ctx.path.field(name);
      return ctx.fail("0, expected >= 1");
    }
  }
  if (text.width() % text.num_heads() != 0) {
    auto f = ctx.path.field("num_heads");
    return ctx.fail("%u does not divide width %u", text.num_heads(), text.width());
  }
  if (text.vocab_size() < 515) {
    auto f = ctx.path.field("vocab_size");
    return ctx.fail("%u, expected >= 515", text.vocab_size());
  }
  if (text.context_length() < 2) {
    auto f = ctx.path.field("context_length");
    return ctx.fail("%u, expected >= 2", text.context_length());
  }
  T2MX_RETURN_IF_ERROR(check_activation(ctx, text.activation()));
  T2MX_RETURN_IF_ERROR(verify_tokenizer(ctx, text));
  {
    auto f = ctx.path.field("token_embedding");
    T2MX_RETURN_IF_ERROR(check_tensor(ctx, text.token_embedding(), kWeightDTypes,
                                      {text.vocab_size(), text.width()}));
  }
  {
    auto f = ctx.path.field("positional_embedding");
    T2MX_RETURN_IF_ERROR(check_tensor(ctx, text.positional_embedding(), kFloatDTypes,
                                      {text.context_length(), text.width()}));
  }
  T2MX_RETURN_IF_ERROR(check_blocks(ctx, "blocks", text.blocks(), text.width(), text.ff_dim()));
  {
    auto f = ctx.path.field("ln_final");
    T2MX_RETURN_IF_ERROR(check_layer_norm(ctx, text.ln_final(), text.width()));
  }
  auto f = ctx.path.field("text_projection");
  return check_linear(ctx, text.text_projection(), text.embed_dim(), text.width(), BiasRule::kNone);
}

}  // namespace t2mx::model
