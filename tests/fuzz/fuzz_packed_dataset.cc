// Fuzz target: the packed dataset reader. The input is opened as a file (a memfd) through
// PackedDataset::open, which verifies the header, sections and every index record; an
// accepted file has every sample's strings, labels and feature rows read in full.
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_input.h"
#include "training/data/packed/packed_dataset.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const t2mx::fuzz::InputFile file(data, size);
  if (file.path().empty()) return 0;
  t2mx::Result<t2mx::data::PackedDataset> dataset = t2mx::data::PackedDataset::open(file.path());
  if (!dataset.ok()) return 0;
  double sum = 0.0;
  for (std::size_t i = 0; i < dataset->num_samples(); ++i) {
    const t2mx::data::PackedSampleView s = dataset->sample(i);
    sum += static_cast<double>(s.id.size() + s.source.size());
    for (std::string_view t : s.texts) sum += static_cast<double>(t.size());
    for (const auto& label : s.labels) sum += static_cast<double>(label.label.size());
    const std::size_t rows = static_cast<std::size_t>(s.num_frames);
    if (s.body != nullptr) sum += s.body[rows * 260 - 1];
    if (s.hand != nullptr) sum += s.hand[rows * 180 - 1];
    if (s.face != nullptr) sum += s.face[rows * 56 - 1];
  }
  volatile double sink = sum;
  (void)sink;
  return 0;
}
