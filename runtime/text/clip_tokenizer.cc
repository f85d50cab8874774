// ClipTokenizer: tables at creation (string -> id map only while building), then encode as a
// straight pipeline over the workspace's buffers: UTF-8 -> code points -> unescape twice ->
// ftfy's character fixes -> NFC -> white space -> lower -> words -> bytes -> BPE -> ids.
#include "runtime/text/clip_tokenizer.h"

#include <string>
#include <unordered_map>

#include "runtime/text/byte_alphabet.h"
#include "runtime/text/clip_pre_tokenizer.h"
#include "runtime/text/clip_text_cleaning.h"
#include "runtime/text/ftfy_character_fixes.h"
#include "runtime/text/html_unescape.h"
#include "runtime/text/utf8.h"

namespace t2mx {
namespace text {
namespace {

constexpr std::string_view kEndOfWord = "</w>";
constexpr std::string_view kStartOfText = "<|startoftext|>";
constexpr std::string_view kEndOfText = "<|endoftext|>";

bool is_separator(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}

struct MergeParts {
  std::string_view left;
  std::string_view right;
  std::string joined() const { return std::string(left) + std::string(right); }
};

// Splits "left right" (Python's str.split() over the ASCII white space a merge line can hold).
// Returns the number of parts found (only the first two are stored).
int split_merge(std::string_view line, MergeParts* parts) {
  int count = 0;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_separator(line[i])) ++i;
    if (i == line.size()) break;
    const size_t start = i;
    while (i < line.size() && !is_separator(line[i])) ++i;
    if (count == 0) parts->left = line.substr(start, i - start);
    if (count == 1) parts->right = line.substr(start, i - start);
    ++count;
  }
  return count;
}

// The alphabet form of symbol `id` < 512: one code point, "</w>" for ids 256..511.
std::string byte_symbol_string(int32_t id) {
  uint8_t utf8[4];
  const int32_t n = encode_utf8(byte_to_alphabet(symbol_id_byte(id % 256)), utf8);
  std::string s(reinterpret_cast<const char*>(utf8), static_cast<size_t>(n));
  if (id >= 256) s += kEndOfWord;
  return s;
}

// The bytes an alphabet string stands for; false if a code point is not in the alphabet.
bool alphabet_string_bytes(std::string_view s, std::vector<uint8_t>* out) {
  std::vector<int32_t> code_points(s.size());
  const Utf8DecodeResult decoded =
      decode_utf8(reinterpret_cast<const uint8_t*>(s.data()), s.size(), code_points.data(),
                  static_cast<int32_t>(code_points.size()));
  if (decoded.replaced != 0) return false;
  for (int32_t k = 0; k < decoded.code_points; ++k) {
    const int32_t b = alphabet_to_byte(code_points[k]);
    if (b < 0) return false;
    out->push_back(static_cast<uint8_t>(b));
  }
  return true;
}

// Collects ids into the caller's array; remembers when one did not fit.
class IdWriter {
 public:
  IdWriter(int32_t* out, int32_t capacity, EncodeResult* result)
      : out_(out), capacity_(capacity), result_(result) {}
  // False once the output is full and another id was refused.
  bool put(int32_t id) {
    if (result_->token_count == capacity_) {
      result_->tokens_truncated = true;
      return false;
    }
    out_[result_->token_count++] = id;
    return true;
  }

 private:
  int32_t* out_;
  int32_t capacity_;
  EncodeResult* result_;
};

}  // namespace

Result<ClipTokenizer> ClipTokenizer::from_merges(const std::string_view* merges, size_t count,
                                                 const TokenizerOptions& options) {
  if (merges == nullptr && count > 0) {
    return Status::error(StatusCode::kInvalidArgument, "from_merges: merges is null");
  }
  if (options.max_merges < 0) {
    return Status::error(StatusCode::kInvalidArgument, "from_merges: max_merges = %d < 0",
                         options.max_merges);
  }
  const size_t used = count < static_cast<size_t>(options.max_merges)
                          ? count
                          : static_cast<size_t>(options.max_merges);
  return build(std::vector<std::string_view>(merges, merges + used), options);
}

Result<ClipTokenizer> ClipTokenizer::from_merge_text(std::string_view text,
                                                     const TokenizerOptions& options) {
  if (options.max_merges < 0) {
    return Status::error(StatusCode::kInvalidArgument, "from_merge_text: max_merges = %d < 0",
                         options.max_merges);
  }
  return build(merge_lines(text, options.max_merges), options);
}

std::vector<std::string_view> merge_lines(std::string_view text, int32_t max_merges) {
  std::vector<std::string_view> lines;
  size_t start = 0;
  bool first = true;
  while (start < text.size() && lines.size() < static_cast<size_t>(max_merges)) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(start, end - start);
    // CLIP's file opens with "\"bpe_simple_vocab_16e6.txt#version: 0.2".
    if (!(first && line.find("#version") != std::string_view::npos)) lines.push_back(line);
    first = false;
    start = end + 1;
  }
  return lines;
}

Result<ClipTokenizer> ClipTokenizer::build(const std::vector<std::string_view>& merges,
                                           const TokenizerOptions& options) {
  if (merges.size() > static_cast<size_t>(INT32_MAX - 1024)) {
    return Status::error(StatusCode::kInvalidArgument, "merges: %zu are too many", merges.size());
  }
  const int32_t merge_count = static_cast<int32_t>(merges.size());
  std::vector<MergeParts> parts(merges.size());
  for (int32_t i = 0; i < merge_count; ++i) {
    const int found = split_merge(merges[i], &parts[i]);
    if (found != 2) {
      return Status::error(StatusCode::kInvalidFile, "merges[%d] has %d symbols, expected 2", i,
                           found);
    }
  }

  // Python's encoder: the vocabulary's strings in id order, a repeated string keeping its last id.
  std::unordered_map<std::string, int32_t> ids;
  ids.reserve(static_cast<size_t>(merge_count) + 512);
  for (int32_t id = 0; id < 512; ++id) ids[byte_symbol_string(id)] = id;
  for (int32_t i = 0; i < merge_count; ++i) {
    ids[parts[i].joined()] = 512 + i;
  }

  ClipTokenizer tokenizer;
  tokenizer.merge_count_ = merge_count;
  tokenizer.merges_ = BpeMergeTable(merge_count);
  for (int32_t i = 0; i < merge_count; ++i) {
    int32_t side_ids[2];
    for (int side = 0; side < 2; ++side) {
      const std::string_view symbol = side == 0 ? parts[i].left : parts[i].right;
      const auto it = ids.find(std::string(symbol));
      if (it == ids.end()) {
        return Status::error(
            StatusCode::kInvalidFile, "merges[%d]: symbol '%.*s' is not in the vocabulary", i,
            static_cast<int>(symbol.size() > 64 ? 64 : symbol.size()), symbol.data());
      }
      side_ids[side] = it->second;
    }
    const int32_t merged = ids.at(parts[i].joined());
    tokenizer.merges_.insert(side_ids[0], side_ids[1], BpeMergeTable::Merge{i, merged});
  }

  // Bytes per id, for decode.
  const int32_t vocab = tokenizer.vocab_size();
  tokenizer.token_offsets_.reserve(static_cast<size_t>(vocab) + 1);
  tokenizer.ends_word_.reserve(static_cast<size_t>(vocab));
  tokenizer.token_offsets_.push_back(0);
  for (int32_t id = 0; id < vocab; ++id) {
    bool ends_word = false;
    if (id < 512) {
      tokenizer.token_bytes_.push_back(symbol_id_byte(id % 256));
      ends_word = id >= 256;
    } else if (id < 512 + merge_count) {
      std::string s = parts[id - 512].joined();
      if (s.size() >= kEndOfWord.size() &&
          std::string_view(s).substr(s.size() - kEndOfWord.size()) == kEndOfWord) {
        s.resize(s.size() - kEndOfWord.size());
        ends_word = true;
      }
      if (!alphabet_string_bytes(s, &tokenizer.token_bytes_)) {
        return Status::error(StatusCode::kInvalidFile,
                             "merges[%d]: a symbol has a character outside the byte alphabet",
                             id - 512);
      }
    } else {
      const std::string_view special =
          id == tokenizer.start_of_text_id() ? kStartOfText : kEndOfText;
      tokenizer.token_bytes_.insert(tokenizer.token_bytes_.end(), special.begin(), special.end());
    }
    tokenizer.token_offsets_.push_back(static_cast<uint32_t>(tokenizer.token_bytes_.size()));
    tokenizer.ends_word_.push_back(ends_word);
  }

  T2MX_ASSIGN_OR_RETURN(tokenizer.own_workspace_, EncodeWorkspace::create(options.max_input_bytes));
  return tokenizer;
}

Status ClipTokenizer::encode(std::string_view text, EncodeWorkspace& ws, int32_t* ids_out,
                             int32_t capacity, EncodeResult* result) const {
  if (result == nullptr) {
    return Status::error(StatusCode::kInvalidArgument, "encode: result is null");
  }
  *result = EncodeResult{};
  if (capacity < 0 || (capacity > 0 && ids_out == nullptr)) {
    return Status::error(StatusCode::kInvalidArgument,
                         "encode: ids_out is null or capacity = %d is negative", capacity);
  }
  if (ws.decoded_ == nullptr) {
    return Status::error(StatusCode::kFailedPrecondition, "encode: workspace has no memory");
  }
  if (text.data() == nullptr && !text.empty()) {
    return Status::error(StatusCode::kInvalidArgument, "encode: text is null");
  }

  const auto* bytes = reinterpret_cast<const uint8_t*>(text.data());
  const size_t used =
      utf8_prefix_within(bytes, text.size(), static_cast<size_t>(ws.max_input_bytes_));
  result->input_truncated = used < text.size();

  // CLIP's basic_clean (html.unescape twice; ftfy's character fixes and NFC) and
  // whitespace_clean, then lower().
  const Utf8DecodeResult decoded = decode_utf8(bytes, used, ws.decoded_, ws.max_input_bytes_);
  result->invalid_utf8_replaced = decoded.replaced;
  const HtmlUnescapeResult once =
      html_unescape(ws.decoded_, decoded.code_points, ws.unescaped_, ws.max_input_bytes_);
  const HtmlUnescapeResult twice =
      html_unescape(ws.unescaped_, once.code_points, ws.decoded_, ws.max_input_bytes_);
  const CleaningResult fixed = apply_ftfy_character_fixes(ws.decoded_, twice.code_points,
                                                          ws.unescaped_, ws.max_input_bytes_);
  const CleaningResult nfc =
      normalize_nfc(ws.unescaped_, fixed.code_points, ws.normalized_, ws.text_capacity_);
  const int32_t cleaned = collapse_white_space(ws.normalized_, nfc.code_points);
  const CleaningResult lowered =
      python_lower(ws.normalized_, cleaned, ws.lowered_, ws.text_capacity_);
  if (decoded.output_full || once.output_full || twice.output_full || fixed.output_full ||
      nfc.output_full || lowered.output_full) {
    result->input_truncated = true;  // cannot happen within the stated sizes; kept honest
  }

  IdWriter writer(ids_out, capacity, result);
  ClipPreTokenizer words(ws.lowered_, lowered.code_points);
  Piece piece;
  while (words.next(&piece)) {
    if (piece.kind != PieceKind::kWord) {
      const int32_t id =
          piece.kind == PieceKind::kStartOfText ? start_of_text_id() : end_of_text_id();
      if (!writer.put(id)) return Status::success();
      continue;
    }
    // The word's UTF-8 bytes, each as its byte symbol.
    int32_t size = 0;
    for (int32_t i = piece.begin; i < piece.end; ++i) {
      uint8_t utf8[4];
      const int32_t n = encode_utf8(ws.lowered_[i], utf8);
      if (size + n > ws.word_capacity_) {
        result->input_truncated = true;
        break;
      }
      for (int32_t k = 0; k < n; ++k) ws.symbols_[size++] = byte_symbol_id(utf8[k]);
    }
    if (size == 0) continue;
    ws.symbols_[size - 1] += 256;  // the "</w>" form of the last byte
    size = apply_bpe(merges_, ws.symbols_, ws.pair_ranks_, size);
    for (int32_t i = 0; i < size; ++i) {
      if (!writer.put(ws.symbols_[i])) return Status::success();
    }
  }
  return Status::success();
}

Status ClipTokenizer::encode(std::string_view text, int32_t* ids_out, int32_t capacity,
                             EncodeResult* result) {
  return encode(text, own_workspace_, ids_out, capacity, result);
}

Status ClipTokenizer::encode_context(std::string_view text, EncodeWorkspace& ws,
                                     ClipContext* context) const {
  if (context == nullptr) {
    return Status::error(StatusCode::kInvalidArgument, "encode_context: context is null");
  }
  *context = ClipContext{};
  context->ids[0] = start_of_text_id();
  EncodeResult encoded;
  T2MX_RETURN_IF_ERROR(encode(text, ws, context->ids + 1, kClipContextLength - 2, &encoded)
                           .with_context("encode_context"));
  context->length = encoded.token_count + 2;
  context->ids[context->length - 1] = end_of_text_id();
  context->truncated = encoded.tokens_truncated;
  context->input_truncated = encoded.input_truncated;
  context->invalid_utf8_replaced = encoded.invalid_utf8_replaced;
  // CLIP takes text.argmax(-1): the first end-of-text id, which is the highest id.
  context->eot_index = context->length - 1;
  for (int32_t i = 0; i < context->length; ++i) {
    if (context->ids[i] == end_of_text_id()) {
      context->eot_index = i;
      break;
    }
  }
  return Status::success();
}

Status ClipTokenizer::encode_context(std::string_view text, ClipContext* context) {
  return encode_context(text, own_workspace_, context);
}

Result<std::string> ClipTokenizer::decode(const int32_t* ids, size_t count) const {
  if (ids == nullptr && count > 0) {
    return Status::error(StatusCode::kInvalidArgument, "decode: ids is null");
  }
  std::vector<uint8_t> bytes;
  for (size_t i = 0; i < count; ++i) {
    const int32_t id = ids[i];
    if (id < 0 || id >= vocab_size()) {
      return Status::error(StatusCode::kInvalidArgument,
                           "decode: ids[%zu] = %d is outside the vocabulary 0..%d", i, id,
                           vocab_size() - 1);
    }
    bytes.insert(bytes.end(), token_bytes_.begin() + token_offsets_[id],
                 token_bytes_.begin() + token_offsets_[id + 1]);
    if (ends_word_[id]) bytes.insert(bytes.end(), kEndOfWord.begin(), kEndOfWord.end());
  }
  std::vector<int32_t> code_points(bytes.size());
  const Utf8DecodeResult decoded = decode_utf8(bytes.data(), bytes.size(), code_points.data(),
                                               static_cast<int32_t>(code_points.size()));
  std::string text;
  text.reserve(bytes.size());
  for (int32_t i = 0; i < decoded.code_points; ++i) {
    uint8_t utf8[4];
    const int32_t n = encode_utf8(code_points[i], utf8);
    text.append(reinterpret_cast<const char*>(utf8), static_cast<size_t>(n));
  }
  std::string spaced;
  spaced.reserve(text.size());
  for (size_t i = 0; i < text.size();) {
    if (text.compare(i, kEndOfWord.size(), kEndOfWord) == 0) {
      spaced += ' ';
      i += kEndOfWord.size();
    } else {
      spaced += text[i++];
    }
  }
  return spaced;
}

}  // namespace text
}  // namespace t2mx
