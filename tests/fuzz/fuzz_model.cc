// Fuzz target: the .t2mx loader and verifier (flatbuffers Verifier, then every semantic check).
// A model the verifier accepts is walked tensor by tensor and every byte of every tensor is
// read, so an accepted file whose sizes or offsets lie shows as an ASan report here.
#include <cstddef>
#include <cstdint>

#include "runtime/model/model.h"
#include "runtime/model/tensor_view.h"
#include "runtime/model/tensor_walk.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const t2mx::fuzz::AlignedInput input(data, size);
  t2mx::Result<t2mx::model::Model> model =
      t2mx::model::Model::load_from_bytes(input.data(), input.size());
  if (!model.ok()) return 0;
  std::uint8_t sum = 0;
  t2mx::model::for_each_tensor(model->file(),
                               [&](const char*, const char*, const t2mx::fb::Tensor& tensor) {
                                 const t2mx::model::TensorView v = t2mx::model::view_of(&tensor);
                                 for (std::size_t i = 0; i < v.bytes; ++i) sum ^= v.data[i];
                               });
  volatile std::uint8_t sink = sum;
  (void)sink;
  return 0;
}
