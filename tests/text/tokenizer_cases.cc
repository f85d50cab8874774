// A minimal JSON reader for the case files: objects with string and integer-array members,
// strings with the escapes JSON allows (\uXXXX with surrogate pairs included).
#include "tests/text/tokenizer_cases.h"

#include <cstdlib>
#include <fstream>
#include <memory>

#include <gtest/gtest.h>

#include "runtime/text/clip_vocabulary_file.h"
#include "runtime/text/utf8.h"

namespace t2mx {
namespace text {
namespace test {
namespace {

class JsonLine {
 public:
  explicit JsonLine(const std::string& s) : s_(s) {}

  bool parse(TokenizerCase* out) {
    skip();
    if (!eat('{')) return false;
    for (;;) {
      skip();
      std::string key;
      if (!string(&key)) return false;
      skip();
      if (!eat(':')) return false;
      skip();
      if (key == "text") {
        if (!string(&out->text)) return false;
      } else if (key == "utf8_hex") {
        std::string hex;
        if (!string(&hex) || hex.size() % 2 != 0) return false;
        out->text.clear();
        for (size_t i = 0; i < hex.size(); i += 2) {
          out->text += static_cast<char>(std::stoi(hex.substr(i, 2), nullptr, 16));
        }
      } else if (key == "ids") {
        if (!ints(&out->ids)) return false;
      } else {
        return false;
      }
      skip();
      if (eat('}')) return true;
      if (!eat(',')) return false;
    }
  }

 private:
  void skip() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\r')) ++i_;
  }
  bool eat(char c) {
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  bool hex4(uint32_t* value) {
    if (i_ + 4 > s_.size()) return false;
    *value = static_cast<uint32_t>(std::stoul(s_.substr(i_, 4), nullptr, 16));
    i_ += 4;
    return true;
  }
  bool string(std::string* out) {
    out->clear();
    if (!eat('"')) return false;
    while (i_ < s_.size() && s_[i_] != '"') {
      char c = s_[i_++];
      if (c != '\\') {
        *out += c;
        continue;
      }
      if (i_ == s_.size()) return false;
      c = s_[i_++];
      switch (c) {
        case '"':
        case '\\':
        case '/':
          *out += c;
          break;
        case 'b':
          *out += '\b';
          break;
        case 'f':
          *out += '\f';
          break;
        case 'n':
          *out += '\n';
          break;
        case 'r':
          *out += '\r';
          break;
        case 't':
          *out += '\t';
          break;
        case 'u': {
          uint32_t cp = 0;
          if (!hex4(&cp)) return false;
          if (cp >= 0xD800 && cp < 0xDC00 && s_.compare(i_, 2, "\\u") == 0) {
            i_ += 2;
            uint32_t low = 0;
            if (!hex4(&low)) return false;
            cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          }
          uint8_t utf8[4];
          const int32_t n = encode_utf8(static_cast<int32_t>(cp), utf8);
          out->append(reinterpret_cast<const char*>(utf8), static_cast<size_t>(n));
          break;
        }
        default:
          return false;
      }
    }
    return eat('"');
  }
  bool ints(std::vector<int32_t>* out) {
    out->clear();
    if (!eat('[')) return false;
    skip();
    if (eat(']')) return true;
    for (;;) {
      skip();
      size_t end = i_;
      while (end < s_.size() && (s_[end] == '-' || (s_[end] >= '0' && s_[end] <= '9'))) ++end;
      if (end == i_) return false;
      out->push_back(std::stoi(s_.substr(i_, end - i_)));
      i_ = end;
      skip();
      if (eat(']')) return true;
      if (!eat(',')) return false;
    }
  }

  const std::string& s_;
  size_t i_ = 0;
};

}  // namespace

std::string source_dir() {
  const char* dir = std::getenv("T2MX_SOURCE_DIR");
  return dir != nullptr ? dir : ".";
}

std::vector<TokenizerCase> read_cases(const std::string& name) {
  const std::string path = source_dir() + "/tests/text/data/" + name;
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot open " << path;
  std::vector<TokenizerCase> cases;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    TokenizerCase c;
    c.line = number;
    if (!JsonLine(line).parse(&c)) {
      ADD_FAILURE() << path << ":" << number << " is not a case: " << line;
      continue;
    }
    cases.push_back(std::move(c));
  }
  return cases;
}

ClipTokenizer& shipped_clip_tokenizer() {
  static const std::unique_ptr<ClipTokenizer> tokenizer = [] {
    const std::string path = source_dir() + "/assets/clip/bpe_simple_vocab_16e6.txt.gz";
    Result<ClipTokenizer> loaded = load_clip_tokenizer(path.c_str());
    if (!loaded.ok()) {
      ADD_FAILURE() << loaded.status().message();
      std::abort();
    }
    return std::make_unique<ClipTokenizer>(std::move(loaded).value());
  }();
  return *tokenizer;
}

}  // namespace test
}  // namespace text
}  // namespace t2mx
