// The subset of Python's pickle that `torch.save` writes into `data.pkl` (protocol 2; a few
// protocol-4 opcodes too), read into a small value tree without LibTorch.
//
// Why our own unpickler: LibTorch 1.13's (torch::pickle_load / torch::jit::Unpickler) turns
// every `collections.OrderedDict` into None — it expects one only as a tensor's empty
// backward-hook table — so a state_dict, which *is* an OrderedDict, cannot be read with it, and
// a type resolver does not help (it is consulted for `__torch__` classes only, not for
// `collections`). Here an OrderedDict is an ordered dict like any other.
//
// Understood: PROTO, FRAME, STOP, MARK, POP, POP_MARK, DUP, NONE, NEWTRUE/NEWFALSE, BININT,
// BININT1, BININT2, LONG1, LONG4 (up to 8 bytes), BINFLOAT, BINUNICODE(8), SHORT_BINUNICODE,
// BINSTRING, SHORT_BINSTRING, BINBYTES, SHORT_BINBYTES, EMPTY_TUPLE, TUPLE, TUPLE1-3, EMPTY_LIST,
// APPEND, APPENDS, EMPTY_DICT, SETITEM, SETITEMS, BINPUT, LONG_BINPUT, MEMOIZE, BINGET,
// LONG_BINGET, GLOBAL, STACK_GLOBAL, REDUCE, NEWOBJ, BUILD, BINPERSID. Globals given meaning:
// collections.OrderedDict, torch._utils._rebuild_tensor_v2, torch._utils._rebuild_parameter
// (and _with_state), torch.<Type>Storage (persistent ids of storages). Any other global that is
// called becomes a kObject (named, so a caller that needs a tensor there can say what it found);
// quantized, sparse and other special tensor rebuilds, and any other opcode, are errors naming
// the construct and the byte offset.
//
// Ownership: values are shared (Python's memo shares them too); the tree owns all its strings.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "runtime/core/result.h"

namespace t2mx::import_t2mgpt {

// Element types of torch storages (torch.<Name>Storage).
enum class StorageDType {
  kFloat32,   // FloatStorage
  kFloat64,   // DoubleStorage
  kFloat16,   // HalfStorage
  kBFloat16,  // BFloat16Storage
  kInt64,     // LongStorage
  kInt32,     // IntStorage
  kInt16,     // ShortStorage
  kInt8,      // CharStorage
  kUInt8,     // ByteStorage
  kBool,      // BoolStorage
};
std::size_t storage_item_size(StorageDType dtype);
const char* storage_dtype_name(StorageDType dtype);  // "float32", ...

// A storage named by a persistent id ('storage', torch.FloatStorage, key, location, numel):
// its bytes are the zip member "data/<key>".
struct StorageRef {
  StorageDType dtype = StorageDType::kFloat32;
  std::string key;
  std::string location;  // "cpu", "cuda:0", ...
  std::int64_t numel = 0;
};

// A tensor as _rebuild_tensor_v2 describes it: a strided view of a storage.
struct TensorRef {
  StorageRef storage;
  std::int64_t storage_offset = 0;  // in elements
  std::vector<std::int64_t> shape;
  std::vector<std::int64_t> strides;  // in elements
  bool requires_grad = false;
};

struct PickleValue;
using PickleRef = std::shared_ptr<PickleValue>;

enum class PickleKind {
  kNone,
  kBool,
  kInt,
  kFloat,
  kString,  // str and bytes
  kTuple,
  kList,
  kDict,     // dict or collections.OrderedDict (insertion order kept)
  kGlobal,   // a class or function named by GLOBAL (not yet called)
  kObject,   // the result of calling a global we give no meaning to
  kStorage,  // a persistent id of a storage
  kTensor,
};

struct PickleValue {
  PickleKind kind = PickleKind::kNone;
  bool boolean = false;
  std::int64_t integer = 0;
  double real = 0.0;
  std::string text;              // kString; kGlobal / kObject: "module.name"
  std::vector<PickleRef> items;  // kTuple, kList; kObject: call args
  std::vector<std::pair<PickleRef, PickleRef>> entries;  // kDict
  bool ordered_dict = false;                             // kDict made by collections.OrderedDict
  PickleRef state;                                       // set by BUILD (e.g. _metadata)
  StorageRef storage;                                    // kStorage
  TensorRef tensor;                                      // kTensor

  // Describes the value for messages: "tensor", "int", "object argparse.Namespace", ...
  std::string describe() const;
  // The dict entry whose key is the string `key`, or nullptr (kDict only).
  const PickleValue* find(const std::string& key) const;
};

// Unpickles `size` bytes. `what` names the stream in messages (e.g. "net_last.pth: data.pkl").
// Errors (kInvalidFile): truncated data, stack or memo misuse, a malformed storage id or tensor
// rebuild (naming it); kUnsupportedVersion: an opcode or tensor kind outside the subset (naming
// it and the byte offset).
Result<PickleRef> unpickle(const std::uint8_t* data, std::size_t size, const char* what);

}  // namespace t2mx::import_t2mgpt
