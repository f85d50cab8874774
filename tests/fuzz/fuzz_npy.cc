// Fuzz target: the .npy reader (header dictionary, dtypes, byte order, Fortran order), then
// every conversion a reader makes of an array it accepted, and a write + read round trip.
#include <cstddef>
#include <cstdint>

#include "runtime/export/npy.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)t2mx::exporter::npy_holds_python_objects(data, size);
  t2mx::Result<t2mx::exporter::NpyArray> array = t2mx::exporter::parse_npy(data, size, "fuzz.npy");
  if (!array.ok()) return 0;
  (void)array->to_float32();
  (void)array->to_float64();
  (void)array->to_int64();
  if (array->element_count() > 0) (void)array->string_at(array->element_count() - 1);
  t2mx::Result<std::vector<std::uint8_t>> bytes = t2mx::exporter::serialize_npy(*array);
  if (bytes.ok()) {
    t2mx::Result<t2mx::exporter::NpyArray> back =
        t2mx::exporter::parse_npy(bytes->data(), bytes->size(), "round trip");
    if (!back.ok() || back->data != array->data || back->shape != array->shape) __builtin_trap();
  }
  return 0;
}
