// Fuzz target: the torch.save reader of training/import_t2mgpt without LibTorch: the zip
// container (over runtime/export's zip reader: stored members only, the top folder) and the
// pickle subset, run on the archive's data.pkl (or on the whole input when it is no zip, as a
// bare pickle stream), then every value described (which walks the whole unpickled tree).
#include <cstddef>
#include <cstdint>
#include <string>

#include "training/import_t2mgpt/torch_pickle.h"
#include "training/import_t2mgpt/torch_zip_archive.h"

namespace {

// Visits at most `budget` values, `depth` deep: memo references can make a list hold itself (a
// cycle) or share a value many times (a DAG exponentially large as a tree).
std::size_t walk(const t2mx::import_t2mgpt::PickleValue& value, std::size_t* budget, int depth) {
  if (*budget == 0 || depth > 1000) return 0;
  --*budget;
  std::size_t n = 1 + value.text.size();
  for (const auto& item : value.items) {
    if (item) n += walk(*item, budget, depth + 1);
  }
  for (const auto& entry : value.entries) {
    if (entry.first) n += walk(*entry.first, budget, depth + 1);
    if (entry.second) n += walk(*entry.second, budget, depth + 1);
  }
  return n;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)t2mx::import_t2mgpt::looks_like_legacy_torch_save(data, size);
  t2mx::Result<t2mx::import_t2mgpt::TorchZipArchive> archive =
      t2mx::import_t2mgpt::TorchZipArchive::parse(data, size, "fuzz.pth");
  const std::uint8_t* pickle = data;
  std::size_t pickle_size = size;
  if (archive.ok()) {
    const t2mx::import_t2mgpt::ZipMemberView* member = archive->find("data.pkl");
    if (member == nullptr) return 0;
    pickle = member->data;
    pickle_size = member->size;
  }
  t2mx::Result<t2mx::import_t2mgpt::PickleRef> value =
      t2mx::import_t2mgpt::unpickle(pickle, pickle_size, "fuzz.pth: data.pkl");
  if (!value.ok() || !*value) return 0;
  std::size_t budget = 100000;
  volatile std::size_t sink = walk(**value, &budget, 0) + (*value)->describe().size();
  (void)sink;
  return 0;
}
