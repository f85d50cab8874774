// SHA-256 against FIPS 180-4's test vectors, whole and fed in uneven pieces.
#include "runtime/core/sha256.h"

#include <gtest/gtest.h>

#include <string>

namespace t2mx {
namespace {

std::string hex_of(const std::string& text, std::size_t piece) {
  Sha256 h;
  for (std::size_t at = 0; at < text.size(); at += piece) {
    h.update(text.data() + at, std::min(piece, text.size() - at));
  }
  char hex[65];
  h.finish_hex(hex);
  return hex;
}

TEST(Sha256, MatchesTheStandardsTestVectors) {
  EXPECT_EQ(hex_of("", 1), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(hex_of("abc", 64), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(hex_of("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq", 64),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(hex_of(std::string(1000000, 'a'), 4096),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, PiecesOfAnySizeGiveTheSameDigest) {
  std::string text;
  for (int i = 0; i < 1000; ++i) text += static_cast<char>(i * 37 + 11);
  const std::string whole = hex_of(text, text.size());
  for (std::size_t piece : {1u, 3u, 55u, 56u, 63u, 64u, 65u, 127u}) {
    EXPECT_EQ(hex_of(text, piece), whole) << "pieces of " << piece;
  }
}

}  // namespace
}  // namespace t2mx
