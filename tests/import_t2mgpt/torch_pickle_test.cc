// The torch.save pickle reader without LibTorch (training/import_t2mgpt/torch_pickle.h): values
// that contain themselves. Found by fuzzing (tests/fuzz/fuzz_torch_save.cc, input under
// tests/fuzz/crashes/torch_save/): `L = []; L.append(L)` is two opcodes, and such a cycle of
// shared_ptrs leaked and made every walk of the tree endless.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "training/import_t2mgpt/torch_pickle.h"

namespace t2mx::import_t2mgpt {
namespace {

// The bytes of a string literal, NULs included.
template <std::size_t N>
std::string bytes(const char (&literal)[N]) {
  return std::string(literal, N - 1);
}

Result<PickleRef> unpickle_text(const std::string& pickle) {
  return unpickle(reinterpret_cast<const std::uint8_t*>(pickle.data()), pickle.size(), "t.pkl");
}

TEST(TorchPickle, AValueThatContainsItselfIsRefused) {
  const std::string cycles[] = {
      bytes("]2a."),                // L.append(L) (EMPTY_LIST, DUP, APPEND)
      bytes("}q\x00K\x01h\x00s."),  // D[1] = D
      bytes("]q\x00h\x00"
            "b."),  // BUILD: L's state is L
      bytes("]q\x00]q\x01h\x00"
            "aa."),  // A holds B, B holds A
  };
  for (const std::string& pickle : cycles) {
    Result<PickleRef> value = unpickle_text(pickle);
    ASSERT_FALSE(value.ok()) << "accepted a cyclic pickle of " << pickle.size() << " bytes";
    EXPECT_EQ(value.status().code(), StatusCode::kInvalidFile);
    EXPECT_NE(std::string(value.status().message()).find("t.pkl: a value contains itself"),
              std::string::npos)
        << value.status().message();
  }
}

TEST(TorchPickle, AValueSharedTwiceIsNoCycle) {
  // outer = []; inner = []; outer.append(inner); outer.append(inner)
  Result<PickleRef> value =
      unpickle_text(bytes("]]q\x00"
                          "ah\x00"
                          "a."));
  ASSERT_TRUE(value.ok()) << value.status().message();
  ASSERT_EQ((*value)->kind, PickleKind::kList);
  ASSERT_EQ((*value)->items.size(), 2u);
  EXPECT_EQ((*value)->items[0], (*value)->items[1]);
  EXPECT_EQ((*value)->items[0]->kind, PickleKind::kList);
}

}  // namespace
}  // namespace t2mx::import_t2mgpt
