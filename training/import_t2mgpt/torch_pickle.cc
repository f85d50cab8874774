// The pickle interpreter for torch.save's data.pkl (see torch_pickle.h for the subset).
#include "training/import_t2mgpt/torch_pickle.h"

#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <map>
#include <unordered_map>
#include <unordered_set>
#include <utility>

namespace t2mx::import_t2mgpt {
namespace {

PickleRef make(PickleKind kind) {
  auto value = std::make_shared<PickleValue>();
  value->kind = kind;
  return value;
}

PickleRef make_int(std::int64_t v) {
  PickleRef value = make(PickleKind::kInt);
  value->integer = v;
  return value;
}

PickleRef make_string(std::string text) {
  PickleRef value = make(PickleKind::kString);
  value->text = std::move(text);
  return value;
}

struct StorageName {
  const char* python;
  StorageDType dtype;
};
constexpr StorageName kStorageNames[] = {
    {"FloatStorage", StorageDType::kFloat32}, {"DoubleStorage", StorageDType::kFloat64},
    {"HalfStorage", StorageDType::kFloat16},  {"BFloat16Storage", StorageDType::kBFloat16},
    {"LongStorage", StorageDType::kInt64},    {"IntStorage", StorageDType::kInt32},
    {"ShortStorage", StorageDType::kInt16},   {"CharStorage", StorageDType::kInt8},
    {"ByteStorage", StorageDType::kUInt8},    {"BoolStorage", StorageDType::kBool},
};

class Unpickler {
 public:
  Unpickler(const std::uint8_t* data, std::size_t size, const char* what)
      : data_(data), size_(size), what_(what) {}

  // True when some value contains itself, directly or through others (`L = []; L.append(L)`
  // is two opcodes). Values made by an opcode only refer to older values, so every cycle goes
  // through a container that APPEND(S), SETITEM(S) or BUILD changed later: the search starts
  // from those, each value visited once (linear in the values and references).
  bool has_cycle() const {
    enum : char { kOnPath = 1, kDone = 2 };
    std::unordered_map<const PickleValue*, char> color;
    std::vector<std::pair<const PickleValue*, std::vector<const PickleValue*>>> path;
    auto children = [](const PickleValue* v) {
      std::vector<const PickleValue*> c;
      for (const PickleRef& item : v->items) c.push_back(item.get());
      for (const auto& entry : v->entries) {
        c.push_back(entry.first.get());
        c.push_back(entry.second.get());
      }
      c.push_back(v->state.get());
      return c;
    };
    for (const PickleRef& start : mutated_) {
      if (color[start.get()] != 0) continue;
      color[start.get()] = kOnPath;
      path.emplace_back(start.get(), children(start.get()));
      while (!path.empty()) {
        auto& [node, next] = path.back();
        if (next.empty()) {
          color[node] = kDone;
          path.pop_back();
          continue;
        }
        const PickleValue* child = next.back();
        next.pop_back();
        if (child == nullptr) continue;
        char& c = color[child];
        if (c == kOnPath) return true;
        if (c == kDone) continue;
        c = kOnPath;
        path.emplace_back(child, children(child));
      }
    }
    return false;
  }

  // Drops every reference a changed container holds, so that no cycle outlives the unpickler
  // (shared_ptr cycles are never freed). Only for a result that is thrown away.
  void break_cycles() {
    for (const PickleRef& v : mutated_) {
      v->items.clear();
      v->entries.clear();
      v->state.reset();
    }
  }

  Result<PickleRef> run() {
    while (true) {
      const std::size_t at = pos_;
      std::uint8_t op = 0;
      T2MX_RETURN_IF_ERROR(read_u8(&op));
      op_at_ = at;
      if (op == '.') {  // STOP
        if (stack_.size() != 1 || !marks_.empty()) {
          return fail("STOP with %zu values on the stack (expected 1)", stack_.size());
        }
        return stack_.back();
      }
      T2MX_RETURN_IF_ERROR(step(op));
    }
  }

 private:
  Status fail(const char* format, ...) const __attribute__((format(printf, 2, 3))) {
    char message[160];
    va_list args;
    va_start(args, format);
    std::vsnprintf(message, sizeof(message), format, args);
    va_end(args);
    return Status::error(StatusCode::kInvalidFile, "%s: %s (pickle byte %zu)", what_, message,
                         op_at_);
  }
  Status unsupported(const char* format, ...) const __attribute__((format(printf, 2, 3))) {
    char message[160];
    va_list args;
    va_start(args, format);
    std::vsnprintf(message, sizeof(message), format, args);
    va_end(args);
    return Status::error(StatusCode::kUnsupportedVersion, "%s: %s (pickle byte %zu)", what_,
                         message, op_at_);
  }

  Status need(std::size_t n) const {
    if (size_ - pos_ < n) return fail("truncated: %zu more bytes needed", n);
    return Status::success();
  }
  Status read_u8(std::uint8_t* out) {
    T2MX_RETURN_IF_ERROR(need(1));
    *out = data_[pos_++];
    return Status::success();
  }
  Status read_le(int bytes, std::uint64_t* out) {
    T2MX_RETURN_IF_ERROR(need(static_cast<std::size_t>(bytes)));
    std::uint64_t v = 0;
    for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | data_[pos_ + static_cast<std::size_t>(i)];
    pos_ += static_cast<std::size_t>(bytes);
    *out = v;
    return Status::success();
  }
  Status read_bytes(std::uint64_t n, std::string* out) {
    if (n > size_ - pos_) return fail("truncated: a %llu-byte string", (unsigned long long)n);
    out->assign(reinterpret_cast<const char*>(data_ + pos_), static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return Status::success();
  }
  Status read_line(std::string* out) {
    const void* newline = std::memchr(data_ + pos_, '\n', size_ - pos_);
    if (newline == nullptr) return fail("truncated: GLOBAL without a newline");
    const std::size_t end = static_cast<const std::uint8_t*>(newline) - data_;
    out->assign(reinterpret_cast<const char*>(data_ + pos_), end - pos_);
    pos_ = end + 1;
    return Status::success();
  }

  Status pop(PickleRef* out) {
    if (stack_.empty() || (!marks_.empty() && stack_.size() <= marks_.back())) {
      return fail("stack underflow");
    }
    *out = std::move(stack_.back());
    stack_.pop_back();
    return Status::success();
  }
  Status top(PickleRef** out) {
    if (stack_.empty()) return fail("stack underflow");
    *out = &stack_.back();
    return Status::success();
  }
  // Everything above the last MARK, removing the mark.
  Status pop_to_mark(std::vector<PickleRef>* out) {
    if (marks_.empty()) return fail("no MARK on the stack");
    const std::size_t mark = marks_.back();
    marks_.pop_back();
    out->assign(std::make_move_iterator(stack_.begin() + static_cast<std::ptrdiff_t>(mark)),
                std::make_move_iterator(stack_.end()));
    stack_.resize(mark);
    return Status::success();
  }
  void push(PickleRef value) { stack_.push_back(std::move(value)); }

  Status push_tuple(std::vector<PickleRef> items) {
    PickleRef tuple = make(PickleKind::kTuple);
    tuple->items = std::move(items);
    push(std::move(tuple));
    return Status::success();
  }
  Status pop_tuple(std::size_t n) {
    if (stack_.size() < n + (marks_.empty() ? 0 : marks_.back())) return fail("stack underflow");
    std::vector<PickleRef> items(stack_.end() - static_cast<std::ptrdiff_t>(n), stack_.end());
    stack_.resize(stack_.size() - n);
    return push_tuple(std::move(items));
  }

  Status memo_get(std::uint64_t index) {
    auto it = memo_.find(index);
    if (it == memo_.end())
      return fail("memo entry %llu read before it was written", (unsigned long long)index);
    push(it->second);
    return Status::success();
  }
  Status memo_put(std::uint64_t index) {
    PickleRef* value = nullptr;
    T2MX_RETURN_IF_ERROR(top(&value));
    memo_[index] = *value;
    return Status::success();
  }

  Status set_items(PickleRef* dict, const std::vector<PickleRef>& items) {
    if ((*dict)->kind != PickleKind::kDict) {
      return unsupported("SETITEMS on a %s", (*dict)->describe().c_str());
    }
    if (items.size() % 2 != 0) return fail("SETITEMS with an odd number of values");
    for (std::size_t i = 0; i < items.size(); i += 2) {
      auto& entries = (*dict)->entries;
      bool replaced = false;
      if (items[i]->kind == PickleKind::kString) {
        for (auto& entry : entries) {
          if (entry.first->kind == PickleKind::kString && entry.first->text == items[i]->text) {
            entry.second = items[i + 1];
            replaced = true;
            break;
          }
        }
      }
      if (!replaced) entries.emplace_back(items[i], items[i + 1]);
    }
    mutated(*dict);
    return Status::success();
  }

  Status append_items(PickleRef* list, std::vector<PickleRef> items) {
    if ((*list)->kind != PickleKind::kList) {
      return unsupported("APPENDS on a %s", (*list)->describe().c_str());
    }
    for (PickleRef& item : items) (*list)->items.push_back(std::move(item));
    mutated(*list);
    return Status::success();
  }

  Status global(const std::string& module, const std::string& name) {
    PickleRef value = make(PickleKind::kGlobal);
    value->text = module + "." + name;
    push(std::move(value));
    return Status::success();
  }

  // A persistent id: ('storage', torch.<T>Storage, key, location, numel).
  Status persistent_load(const PickleRef& pid) {
    const auto& items = pid->items;
    if (pid->kind != PickleKind::kTuple || items.size() < 5 ||
        items[0]->kind != PickleKind::kString || items[0]->text != "storage") {
      return unsupported("persistent id %s is not a ('storage', ...) tuple",
                         pid->describe().c_str());
    }
    if (items[1]->kind != PickleKind::kGlobal || items[2]->kind != PickleKind::kString ||
        items[3]->kind != PickleKind::kString || items[4]->kind != PickleKind::kInt) {
      return fail("malformed storage persistent id");
    }
    const std::string& type = items[1]->text;
    PickleRef storage = make(PickleKind::kStorage);
    bool known = false;
    for (const StorageName& candidate : kStorageNames) {
      if (type == std::string("torch.") + candidate.python) {
        storage->storage.dtype = candidate.dtype;
        known = true;
      }
    }
    if (!known) return unsupported("storage type %s is not supported", type.c_str());
    storage->storage.key = items[2]->text;
    storage->storage.location = items[3]->text;
    storage->storage.numel = items[4]->integer;
    if (storage->storage.numel < 0)
      return fail("storage '%s' has a negative size", items[2]->text.c_str());
    push(std::move(storage));
    return Status::success();
  }

  static bool int_tuple(const PickleRef& value, std::vector<std::int64_t>* out) {
    if (value->kind != PickleKind::kTuple) return false;
    for (const PickleRef& item : value->items) {
      if (item->kind != PickleKind::kInt) return false;
      out->push_back(item->integer);
    }
    return true;
  }

  Status rebuild_tensor(const std::vector<PickleRef>& args) {
    if (args.size() < 4 || args[0]->kind != PickleKind::kStorage ||
        args[1]->kind != PickleKind::kInt) {
      return fail("malformed torch._utils._rebuild_tensor_v2 arguments");
    }
    PickleRef tensor = make(PickleKind::kTensor);
    tensor->tensor.storage = args[0]->storage;
    tensor->tensor.storage_offset = args[1]->integer;
    if (!int_tuple(args[2], &tensor->tensor.shape) ||
        !int_tuple(args[3], &tensor->tensor.strides) ||
        tensor->tensor.shape.size() != tensor->tensor.strides.size()) {
      return fail(
          "torch._utils._rebuild_tensor_v2: size and stride are not int tuples of one rank");
    }
    if (args.size() > 4 && args[4]->kind == PickleKind::kBool) {
      tensor->tensor.requires_grad = args[4]->boolean;
    }
    push(std::move(tensor));
    return Status::success();
  }

  Status call(const PickleRef& callable, const PickleRef& args_tuple) {
    if (callable->kind != PickleKind::kGlobal) {
      return unsupported("call of a %s (only globals are callable)", callable->describe().c_str());
    }
    if (args_tuple->kind != PickleKind::kTuple) return fail("REDUCE arguments are not a tuple");
    const std::string& name = callable->text;
    const std::vector<PickleRef>& args = args_tuple->items;
    if (name == "collections.OrderedDict") {
      PickleRef dict = make(PickleKind::kDict);
      dict->ordered_dict = true;
      if (!args.empty() && args[0]->kind == PickleKind::kList) {  // OrderedDict([[k, v], ...])
        for (const PickleRef& pair : args[0]->items) {
          if ((pair->kind != PickleKind::kList && pair->kind != PickleKind::kTuple) ||
              pair->items.size() != 2) {
            return fail("collections.OrderedDict argument is not a list of pairs");
          }
          dict->entries.emplace_back(pair->items[0], pair->items[1]);
        }
      }
      push(std::move(dict));
      return Status::success();
    }
    if (name == "torch._utils._rebuild_tensor_v2") return rebuild_tensor(args);
    if (name == "torch._utils._rebuild_parameter" ||
        name == "torch._utils._rebuild_parameter_with_state") {
      if (args.empty() || args[0]->kind != PickleKind::kTensor) {
        return fail("%s without a tensor argument", name.c_str());
      }
      push(args[0]);
      return Status::success();
    }
    if (name.compare(0, 13, "torch._utils.") == 0) {
      return unsupported(
          "%s is not supported (only dense tensors: no quantized, sparse or "
          "subclass tensors)",
          name.c_str());
    }
    PickleRef object = make(PickleKind::kObject);
    object->text = name;
    object->items = args;
    push(std::move(object));
    return Status::success();
  }

  Status step(std::uint8_t op) {
    std::uint64_t n = 0;
    std::string text;
    PickleRef a, b;
    PickleRef* target = nullptr;
    std::vector<PickleRef> items;
    switch (op) {
      case 0x80:  // PROTO
        T2MX_RETURN_IF_ERROR(read_le(1, &n));
        if (n > 5) return unsupported("pickle protocol %llu", (unsigned long long)n);
        return Status::success();
      case 0x95:  // FRAME: a length we do not need
        return read_le(8, &n);
      case '(':  // MARK
        marks_.push_back(stack_.size());
        return Status::success();
      case '0':  // POP
        return pop(&a);
      case '1':  // POP_MARK
        return pop_to_mark(&items);
      case '2':  // DUP
        T2MX_RETURN_IF_ERROR(top(&target));
        push(*target);
        return Status::success();
      case 'N':
        push(make(PickleKind::kNone));
        return Status::success();
      case 0x88:  // NEWTRUE
      case 0x89:  // NEWFALSE
        a = make(PickleKind::kBool);
        a->boolean = op == 0x88;
        push(std::move(a));
        return Status::success();
      case 'K':  // BININT1
        T2MX_RETURN_IF_ERROR(read_le(1, &n));
        push(make_int(static_cast<std::int64_t>(n)));
        return Status::success();
      case 'M':  // BININT2
        T2MX_RETURN_IF_ERROR(read_le(2, &n));
        push(make_int(static_cast<std::int64_t>(n)));
        return Status::success();
      case 'J':  // BININT: signed 32-bit
        T2MX_RETURN_IF_ERROR(read_le(4, &n));
        push(make_int(static_cast<std::int32_t>(static_cast<std::uint32_t>(n))));
        return Status::success();
      case 0x8a:    // LONG1
      case 0x8b: {  // LONG4
        T2MX_RETURN_IF_ERROR(read_le(op == 0x8a ? 1 : 4, &n));
        if (n > 8)
          return unsupported("integer of %llu bytes (more than 64 bits)", (unsigned long long)n);
        std::uint64_t v = 0;
        T2MX_RETURN_IF_ERROR(read_le(static_cast<int>(n), &v));
        if (n > 0 && n < 8 && (v >> (8 * n - 1)) != 0) v |= ~std::uint64_t{0} << (8 * n);  // sign
        push(make_int(static_cast<std::int64_t>(v)));
        return Status::success();
      }
      case 'G': {  // BINFLOAT: big-endian double
        T2MX_RETURN_IF_ERROR(need(8));
        std::uint64_t bits = 0;
        for (int i = 0; i < 8; ++i) bits = (bits << 8) | data_[pos_++];
        a = make(PickleKind::kFloat);
        std::memcpy(&a->real, &bits, sizeof(bits));
        push(std::move(a));
        return Status::success();
      }
      case 'X':     // BINUNICODE
      case 'T':     // BINSTRING
      case 'B':     // BINBYTES
      case 0x8c:    // SHORT_BINUNICODE
      case 'U':     // SHORT_BINSTRING
      case 'C':     // SHORT_BINBYTES
      case 0x8d: {  // BINUNICODE8
        const int length_bytes = (op == 0x8c || op == 'U' || op == 'C') ? 1 : op == 0x8d ? 8 : 4;
        T2MX_RETURN_IF_ERROR(read_le(length_bytes, &n));
        T2MX_RETURN_IF_ERROR(read_bytes(n, &text));
        push(make_string(std::move(text)));
        return Status::success();
      }
      case ')':  // EMPTY_TUPLE
        return push_tuple({});
      case 0x85:  // TUPLE1
      case 0x86:  // TUPLE2
      case 0x87:  // TUPLE3
        return pop_tuple(static_cast<std::size_t>(op - 0x84));
      case 't':  // TUPLE
        T2MX_RETURN_IF_ERROR(pop_to_mark(&items));
        return push_tuple(std::move(items));
      case ']':  // EMPTY_LIST
        push(make(PickleKind::kList));
        return Status::success();
      case 'a':  // APPEND
        T2MX_RETURN_IF_ERROR(pop(&a));
        T2MX_RETURN_IF_ERROR(top(&target));
        return append_items(target, {a});
      case 'e':  // APPENDS
        T2MX_RETURN_IF_ERROR(pop_to_mark(&items));
        T2MX_RETURN_IF_ERROR(top(&target));
        return append_items(target, std::move(items));
      case '}':  // EMPTY_DICT
        push(make(PickleKind::kDict));
        return Status::success();
      case 's':  // SETITEM
        T2MX_RETURN_IF_ERROR(pop(&b));
        T2MX_RETURN_IF_ERROR(pop(&a));
        T2MX_RETURN_IF_ERROR(top(&target));
        return set_items(target, {a, b});
      case 'u':  // SETITEMS
        T2MX_RETURN_IF_ERROR(pop_to_mark(&items));
        T2MX_RETURN_IF_ERROR(top(&target));
        return set_items(target, items);
      case 'q':  // BINPUT
        T2MX_RETURN_IF_ERROR(read_le(1, &n));
        return memo_put(n);
      case 'r':  // LONG_BINPUT
        T2MX_RETURN_IF_ERROR(read_le(4, &n));
        return memo_put(n);
      case 0x94:  // MEMOIZE
        return memo_put(memo_.size());
      case 'h':  // BINGET
        T2MX_RETURN_IF_ERROR(read_le(1, &n));
        return memo_get(n);
      case 'j':  // LONG_BINGET
        T2MX_RETURN_IF_ERROR(read_le(4, &n));
        return memo_get(n);
      case 'c': {  // GLOBAL "module\nname\n"
        std::string module;
        T2MX_RETURN_IF_ERROR(read_line(&module));
        T2MX_RETURN_IF_ERROR(read_line(&text));
        return global(module, text);
      }
      case 0x93:  // STACK_GLOBAL
        T2MX_RETURN_IF_ERROR(pop(&b));
        T2MX_RETURN_IF_ERROR(pop(&a));
        if (a->kind != PickleKind::kString || b->kind != PickleKind::kString) {
          return fail("STACK_GLOBAL of non-strings");
        }
        return global(a->text, b->text);
      case 'R':   // REDUCE: callable(*args)
      case 0x81:  // NEWOBJ: cls.__new__(cls, *args)
        T2MX_RETURN_IF_ERROR(pop(&b));
        T2MX_RETURN_IF_ERROR(pop(&a));
        return call(a, b);
      case 'b':  // BUILD: set the object's state (an OrderedDict's _metadata, an object's dict)
        T2MX_RETURN_IF_ERROR(pop(&a));
        T2MX_RETURN_IF_ERROR(top(&target));
        (*target)->state = std::move(a);
        mutated(*target);
        return Status::success();
      case 'Q':  // BINPERSID
        T2MX_RETURN_IF_ERROR(pop(&a));
        return persistent_load(a);
      default:
        if (op >= 0x20 && op < 0x7f) {
          return unsupported("pickle opcode 0x%02x ('%c') is not supported", op, op);
        }
        return unsupported("pickle opcode 0x%02x is not supported", op);
    }
  }

  const std::uint8_t* data_;
  std::size_t size_;
  const char* what_;
  std::size_t pos_ = 0;
  std::size_t op_at_ = 0;
  std::vector<PickleRef> stack_;
  std::vector<std::size_t> marks_;
  std::map<std::uint64_t, PickleRef> memo_;
  // The containers changed after they were made (see has_cycle), each once.
  std::vector<PickleRef> mutated_;
  std::unordered_set<const PickleValue*> mutated_set_;

  void mutated(const PickleRef& value) {
    if (mutated_set_.insert(value.get()).second) mutated_.push_back(value);
  }
};

}  // namespace

std::size_t storage_item_size(StorageDType dtype) {
  switch (dtype) {
    case StorageDType::kFloat64:
    case StorageDType::kInt64:
      return 8;
    case StorageDType::kFloat32:
    case StorageDType::kInt32:
      return 4;
    case StorageDType::kFloat16:
    case StorageDType::kBFloat16:
    case StorageDType::kInt16:
      return 2;
    case StorageDType::kInt8:
    case StorageDType::kUInt8:
    case StorageDType::kBool:
      return 1;
  }
  return 1;
}

const char* storage_dtype_name(StorageDType dtype) {
  switch (dtype) {
    case StorageDType::kFloat32:
      return "float32";
    case StorageDType::kFloat64:
      return "float64";
    case StorageDType::kFloat16:
      return "float16";
    case StorageDType::kBFloat16:
      return "bfloat16";
    case StorageDType::kInt64:
      return "int64";
    case StorageDType::kInt32:
      return "int32";
    case StorageDType::kInt16:
      return "int16";
    case StorageDType::kInt8:
      return "int8";
    case StorageDType::kUInt8:
      return "uint8";
    case StorageDType::kBool:
      return "bool";
  }
  return "?";
}

std::string PickleValue::describe() const {
  switch (kind) {
    case PickleKind::kNone:
      return "None";
    case PickleKind::kBool:
      return "bool";
    case PickleKind::kInt:
      return "int";
    case PickleKind::kFloat:
      return "float";
    case PickleKind::kString:
      return "string";
    case PickleKind::kTuple:
      return "tuple";
    case PickleKind::kList:
      return "list";
    case PickleKind::kDict:
      return ordered_dict ? "OrderedDict" : "dict";
    case PickleKind::kGlobal:
      return "global " + text;
    case PickleKind::kObject:
      return "object " + text;
    case PickleKind::kStorage:
      return "storage";
    case PickleKind::kTensor:
      return "tensor";
  }
  return "?";
}

const PickleValue* PickleValue::find(const std::string& key) const {
  for (const auto& entry : entries) {
    if (entry.first->kind == PickleKind::kString && entry.first->text == key) {
      return entry.second.get();
    }
  }
  return nullptr;
}

Result<PickleRef> unpickle(const std::uint8_t* data, std::size_t size, const char* what) {
  Unpickler unpickler(data, size, what);
  Result<PickleRef> value = unpickler.run();
  if (!value.ok()) {
    unpickler.break_cycles();
    return value;
  }
  // Found by fuzzing: a list appended to itself (or a dict, or a BUILD state holding its own
  // object) leaked, and any walk of the tree never ended. torch.save never writes one.
  if (unpickler.has_cycle()) {
    unpickler.break_cycles();
    return Status::error(StatusCode::kInvalidFile,
                         "%s: a value contains itself (a cyclic pickle; torch.save checkpoints "
                         "have none)",
                         what);
  }
  return value;
}

}  // namespace t2mx::import_t2mgpt
