// torch.save zip → (name, tensor) list: unpickle data.pkl, then copy each strided view out of
// its storage record.
#include "training/import_t2mgpt/torch_state_dict.h"

#include <cstring>
#include <map>

#include "platform/file_mapping.h"
#include "training/import_t2mgpt/torch_pickle.h"
#include "training/import_t2mgpt/torch_zip_archive.h"

namespace t2mx::import_t2mgpt {
namespace {

torch::Dtype torch_dtype(StorageDType dtype) {
  switch (dtype) {
    case StorageDType::kFloat32:
      return torch::kFloat32;
    case StorageDType::kFloat64:
      return torch::kFloat64;
    case StorageDType::kFloat16:
      return torch::kFloat16;
    case StorageDType::kBFloat16:
      return torch::kBFloat16;
    case StorageDType::kInt64:
      return torch::kInt64;
    case StorageDType::kInt32:
      return torch::kInt32;
    case StorageDType::kInt16:
      return torch::kInt16;
    case StorageDType::kInt8:
      return torch::kInt8;
    case StorageDType::kUInt8:
      return torch::kUInt8;
    case StorageDType::kBool:
      return torch::kBool;
  }
  return torch::kFloat32;
}

// The storage as a 1-D tensor (a copy of the record's bytes), shared by every view of it.
Result<torch::Tensor> load_storage(const TorchZipArchive& zip, const StorageRef& storage,
                                   const char* what) {
  const ZipMemberView* record = zip.find("data/" + storage.key);
  if (record == nullptr) {
    return Status::error(StatusCode::kInvalidFile, "%s: storage record 'data/%s' missing", what,
                         storage.key.c_str());
  }
  const std::size_t item = storage_item_size(storage.dtype);
  const std::uint64_t numel = static_cast<std::uint64_t>(storage.numel);
  if (numel > record->size / item) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: storage 'data/%s' holds %zu bytes, fewer than %llu %s elements", what,
                         storage.key.c_str(), record->size, static_cast<unsigned long long>(numel),
                         storage_dtype_name(storage.dtype));
  }
  torch::Tensor flat =
      torch::empty({storage.numel}, torch::TensorOptions().dtype(torch_dtype(storage.dtype)));
  if (numel > 0) std::memcpy(flat.data_ptr(), record->data, numel * item);
  return flat;
}

Result<torch::Tensor> rebuild(const TorchZipArchive& zip, const TensorRef& ref,
                              std::map<std::string, torch::Tensor>* storages, const char* what,
                              const std::string& name) {
  auto it = storages->find(ref.storage.key);
  if (it == storages->end()) {
    T2MX_ASSIGN_OR_RETURN(torch::Tensor flat, load_storage(zip, ref.storage, what));
    it = storages->emplace(ref.storage.key, flat).first;
  }
  // The furthest element the view touches must lie inside the storage.
  std::int64_t last = ref.storage_offset;
  bool empty = false;
  for (std::size_t d = 0; d < ref.shape.size(); ++d) {
    if (ref.shape[d] < 0 || ref.strides[d] < 0) {
      return Status::error(StatusCode::kInvalidFile, "%s: '%s' has a negative size or stride", what,
                           name.c_str());
    }
    if (ref.shape[d] == 0) empty = true;
    std::int64_t reach = 0;
    if (__builtin_mul_overflow(ref.shape[d] > 0 ? ref.shape[d] - 1 : 0, ref.strides[d], &reach) ||
        __builtin_add_overflow(last, reach, &last)) {
      return Status::error(StatusCode::kInvalidFile, "%s: '%s' has a size or stride overflow", what,
                           name.c_str());
    }
  }
  if (!empty && (ref.storage_offset < 0 || last >= ref.storage.numel)) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: '%s' views elements up to %lld of a %lld-element storage", what,
                         name.c_str(), static_cast<long long>(last),
                         static_cast<long long>(ref.storage.numel));
  }
  if (empty) return torch::empty(ref.shape, it->second.options());
  return it->second.as_strided(ref.shape, ref.strides, ref.storage_offset)
      .clone(torch::MemoryFormat::Contiguous);
}

}  // namespace

Result<StateDict> read_torch_state_dict(const std::string& path, const std::string& entry) {
  T2MX_ASSIGN_OR_RETURN(platform::MappedFile file, platform::MappedFile::open(path.c_str()));
  const char* what = path.c_str();
  T2MX_ASSIGN_OR_RETURN(TorchZipArchive zip,
                        TorchZipArchive::parse(file.data(), file.size(), what));
  if (const ZipMemberView* order = zip.find("byteorder")) {
    const std::string text(reinterpret_cast<const char*>(order->data), order->size);
    if (text != "little") {
      return Status::error(StatusCode::kInvalidFile, "%s: byteorder '%s' (only little-endian)",
                           what, text.c_str());
    }
  }
  const ZipMemberView* pickle = zip.find("data.pkl");
  if (pickle == nullptr) {
    return Status::error(StatusCode::kInvalidFile, "%s: no '%s/data.pkl' member", what,
                         zip.prefix().c_str());
  }
  const std::string pickle_name = path + ": data.pkl";
  T2MX_ASSIGN_OR_RETURN(PickleRef root, unpickle(pickle->data, pickle->size, pickle_name.c_str()));
  if (root->kind != PickleKind::kDict) {
    return Status::error(StatusCode::kInvalidFile, "%s: top level is a %s, not a dict", what,
                         root->describe().c_str());
  }
  const PickleValue* dict = root->find(entry);
  if (dict == nullptr) {
    std::string keys;
    for (const auto& item : root->entries) {
      if (item.first->kind == PickleKind::kString)
        keys += (keys.empty() ? "'" : ", '") + item.first->text + "'";
    }
    return Status::error(StatusCode::kInvalidFile, "%s: no '%s' entry at the top level (has %s)",
                         what, entry.c_str(), keys.empty() ? "no string keys" : keys.c_str());
  }
  if (dict->kind != PickleKind::kDict) {
    return Status::error(StatusCode::kInvalidFile, "%s: '%s' is a %s, not a state dict", what,
                         entry.c_str(), dict->describe().c_str());
  }
  StateDict out;
  std::map<std::string, torch::Tensor> storages;
  for (const auto& item : dict->entries) {
    if (item.first->kind != PickleKind::kString) {
      return Status::error(StatusCode::kInvalidFile, "%s: '%s' has a %s key", what, entry.c_str(),
                           item.first->describe().c_str());
    }
    const std::string& name = item.first->text;
    if (item.second->kind != PickleKind::kTensor) {
      return Status::error(StatusCode::kInvalidFile, "%s: '%s' is a %s, not a tensor", what,
                           name.c_str(), item.second->describe().c_str());
    }
    T2MX_ASSIGN_OR_RETURN(torch::Tensor tensor,
                          rebuild(zip, item.second->tensor, &storages, what, name));
    out.emplace_back(name, std::move(tensor));
  }
  return out;
}

}  // namespace t2mx::import_t2mgpt
