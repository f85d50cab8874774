// .npy reading and writing: header dictionary parser, dtype table, byte-order and
// Fortran-order conversion, and the version 1.0 writer.
#include "runtime/export/npy.h"

#include "runtime/core/half.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>

#include "platform/atomic_file.h"
#include "platform/file_mapping.h"

namespace t2mx::exporter {
namespace {

constexpr std::uint8_t kMagic[6] = {0x93, 'N', 'U', 'M', 'P', 'Y'};

struct DTypeInfo {
  DType dtype;
  std::size_t item_size;
  std::size_t string_length;
  bool big_endian;
  std::size_t swap_unit;  // bytes per byte-swapped unit (1 = nothing to swap)
};

std::size_t scalar_size(DType dtype) {
  switch (dtype) {
    case DType::kBool:
    case DType::kInt8:
    case DType::kUInt8:
    case DType::kBytes:
      return 1;
    case DType::kInt16:
    case DType::kUInt16:
    case DType::kFloat16:
      return 2;
    case DType::kInt32:
    case DType::kUInt32:
    case DType::kFloat32:
    case DType::kUnicode:
      return 4;
    case DType::kInt64:
    case DType::kUInt64:
    case DType::kFloat64:
      return 8;
  }
  return 1;
}

// The descr string numpy writes for a dtype ("<f4", "|b1", "<U7").
std::string descr_of(DType dtype, std::size_t string_length) {
  switch (dtype) {
    case DType::kBool:
      return "|b1";
    case DType::kInt8:
      return "|i1";
    case DType::kUInt8:
      return "|u1";
    case DType::kInt16:
      return "<i2";
    case DType::kUInt16:
      return "<u2";
    case DType::kInt32:
      return "<i4";
    case DType::kUInt32:
      return "<u4";
    case DType::kInt64:
      return "<i8";
    case DType::kUInt64:
      return "<u8";
    case DType::kFloat16:
      return "<f2";
    case DType::kFloat32:
      return "<f4";
    case DType::kFloat64:
      return "<f8";
    case DType::kUnicode:
      return "<U" + std::to_string(string_length);
    case DType::kBytes:
      return "|S" + std::to_string(string_length);
  }
  return "?";
}

// Parses a descr string such as "<f4", ">i8", "|b1", "<U12". Unsupported kinds are
// kUnsupportedVersion (the file is well formed, t2mx just does not read that type).
Result<DTypeInfo> parse_descr(const std::string& descr, const char* what) {
  if (descr.size() < 2) {
    return Status::error(StatusCode::kInvalidFile, "%s: header field 'descr' is '%s', too short",
                         what, descr.c_str());
  }
  char order = descr[0];
  std::size_t pos = 1;
  if (order != '<' && order != '>' && order != '|' && order != '=') {
    order = '=';  // numpy also accepts descr without a byte-order mark ("f4")
    pos = 0;
  }
  char kind = descr[pos++];
  std::size_t width = 0;
  bool has_width = false;
  for (; pos < descr.size(); ++pos) {
    char c = descr[pos];
    if (c < '0' || c > '9' || width > 100000000) {
      return Status::error(StatusCode::kUnsupportedVersion,
                           "%s: header field 'descr' is '%s', an unsupported dtype", what,
                           descr.c_str());
    }
    width = width * 10 + static_cast<std::size_t>(c - '0');
    has_width = true;
  }
  DTypeInfo info{DType::kFloat32, 0, 0, order == '>', 1};
  auto unsupported = [&]() {
    return Status::error(
        StatusCode::kUnsupportedVersion, "%s: header field 'descr' is '%s', an unsupported dtype%s",
        what, descr.c_str(),
        kind == 'O' ? " (Python objects need pickle; t2mx does not unpickle)" : "");
  };
  if (!has_width && kind != 'O') return unsupported();
  switch (kind) {
    case 'b':
      if (width != 1) return unsupported();
      info.dtype = DType::kBool;
      break;
    case 'i':
    case 'u': {
      bool is_signed = kind == 'i';
      if (width == 1) {
        info.dtype = is_signed ? DType::kInt8 : DType::kUInt8;
      } else if (width == 2) {
        info.dtype = is_signed ? DType::kInt16 : DType::kUInt16;
      } else if (width == 4) {
        info.dtype = is_signed ? DType::kInt32 : DType::kUInt32;
      } else if (width == 8) {
        info.dtype = is_signed ? DType::kInt64 : DType::kUInt64;
      } else {
        return unsupported();
      }
      break;
    }
    case 'f':
      if (width == 2) {
        info.dtype = DType::kFloat16;
      } else if (width == 4) {
        info.dtype = DType::kFloat32;
      } else if (width == 8) {
        info.dtype = DType::kFloat64;
      } else {
        return unsupported();
      }
      break;
    case 'U':
      if (width == 0) return unsupported();
      info.dtype = DType::kUnicode;
      info.string_length = width;
      break;
    case 'S':
    case 'a':
      if (width == 0) return unsupported();
      info.dtype = DType::kBytes;
      info.string_length = width;
      break;
    default:
      return unsupported();
  }
  info.swap_unit = scalar_size(info.dtype);
  info.item_size = info.dtype == DType::kUnicode || info.dtype == DType::kBytes
                       ? info.swap_unit * info.string_length
                       : info.swap_unit;
  return info;
}

// A tiny reader for the header: a Python dict literal of str keys and str / bool /
// tuple-of-int values.
class HeaderParser {
 public:
  HeaderParser(const char* text, std::size_t size, const char* what)
      : text_(text), size_(size), what_(what) {}

  Status parse(std::string* descr, bool* fortran_order, std::vector<std::int64_t>* shape) {
    bool have_descr = false, have_order = false, have_shape = false;
    skip_space();
    if (!eat('{')) return fail("header", "does not start with '{'");
    while (true) {
      skip_space();
      if (eat('}')) break;
      std::string key;
      T2MX_RETURN_IF_ERROR(read_string(&key, "header key"));
      skip_space();
      if (!eat(':')) return fail(key.c_str(), "has no ':' after the key");
      skip_space();
      if (key == "descr") {
        if (peek() == '[') {
          return Status::error(StatusCode::kUnsupportedVersion,
                               "%s: header field 'descr' is a structured dtype (a list), "
                               "unsupported",
                               what_);
        }
        T2MX_RETURN_IF_ERROR(read_string(descr, "descr"));
        have_descr = true;
      } else if (key == "fortran_order") {
        if (match("True")) {
          *fortran_order = true;
        } else if (match("False")) {
          *fortran_order = false;
        } else {
          return fail("fortran_order", "is not True or False");
        }
        have_order = true;
      } else if (key == "shape") {
        T2MX_RETURN_IF_ERROR(read_shape(shape));
        have_shape = true;
      } else {
        return Status::error(StatusCode::kInvalidFile, "%s: header has unexpected key '%s'", what_,
                             key.c_str());
      }
      skip_space();
      if (eat(',')) continue;
      skip_space();
      if (eat('}')) break;
      return fail(key.c_str(), "is not followed by ',' or '}'");
    }
    if (!have_descr) return fail("descr", "is missing");
    if (!have_order) return fail("fortran_order", "is missing");
    if (!have_shape) return fail("shape", "is missing");
    return Status::success();
  }

 private:
  Status fail(const char* field, const char* problem) const {
    return Status::error(StatusCode::kInvalidFile, "%s: header field '%s' %s", what_, field,
                         problem);
  }
  char peek() const { return pos_ < size_ ? text_[pos_] : '\0'; }
  bool eat(char c) {
    if (peek() != c) return false;
    ++pos_;
    return true;
  }
  bool match(const char* word) {
    std::size_t n = std::strlen(word);
    if (pos_ + n > size_ || std::memcmp(text_ + pos_, word, n) != 0) return false;
    pos_ += n;
    return true;
  }
  void skip_space() {
    while (pos_ < size_ && (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\n' ||
                            text_[pos_] == '\r')) {
      ++pos_;
    }
  }
  Status read_string(std::string* out, const char* field) {
    char quote = peek();
    if (quote != '\'' && quote != '"') return fail(field, "is not a quoted string");
    ++pos_;
    out->clear();
    while (pos_ < size_ && text_[pos_] != quote) out->push_back(text_[pos_++]);
    if (!eat(quote)) return fail(field, "has an unterminated string");
    return Status::success();
  }
  Status read_shape(std::vector<std::int64_t>* shape) {
    shape->clear();
    if (!eat('(')) return fail("shape", "is not a tuple");
    while (true) {
      skip_space();
      if (eat(')')) return Status::success();
      if (peek() < '0' || peek() > '9') return fail("shape", "holds something other than a size");
      std::int64_t value = 0;
      while (peek() >= '0' && peek() <= '9') {
        if (value > (std::numeric_limits<std::int64_t>::max() - 9) / 10) {
          return fail("shape", "has a size that overflows 64 bits");
        }
        value = value * 10 + (peek() - '0');
        ++pos_;
      }
      eat('L');  // Python 2 longs in old files
      shape->push_back(value);
      skip_space();
      if (eat(',')) continue;
      skip_space();
      if (eat(')')) return Status::success();
      return fail("shape", "is not a comma-separated tuple");
    }
  }

  const char* text_;
  std::size_t size_;
  const char* what_;
  std::size_t pos_ = 0;
};

struct ParsedHeader {
  DTypeInfo info;
  bool fortran_order = false;
  std::vector<std::int64_t> shape;
  std::size_t data_offset = 0;
};

std::uint32_t read_le(const std::uint8_t* p, int bytes) {
  std::uint32_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

// Reads magic, version and the header dictionary; the descr string stays text.
Status parse_header_fields(const std::uint8_t* bytes, std::size_t size, const char* what,
                           std::string* descr, ParsedHeader* parsed) {
  if (size < 10 || std::memcmp(bytes, kMagic, sizeof(kMagic)) != 0) {
    return Status::error(StatusCode::kInvalidFile, "%s: not a .npy array (bad magic)", what);
  }
  std::uint8_t major = bytes[6];
  std::uint8_t minor = bytes[7];
  std::size_t header_len = 0;
  std::size_t header_start = 0;
  if (major == 1 && minor == 0) {
    header_len = read_le(bytes + 8, 2);
    header_start = 10;
  } else if ((major == 2 || major == 3) && minor == 0) {
    if (size < 12) {
      return Status::error(StatusCode::kInvalidFile, "%s: truncated in the header length", what);
    }
    header_len = read_le(bytes + 8, 4);
    header_start = 12;
  } else {
    return Status::error(StatusCode::kUnsupportedVersion, "%s: .npy version %u.%u is unknown", what,
                         major, minor);
  }
  if (header_len > size - header_start) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: header claims %zu bytes but only %zu follow (truncated)", what,
                         header_len, size - header_start);
  }
  HeaderParser parser(reinterpret_cast<const char*>(bytes + header_start), header_len, what);
  T2MX_RETURN_IF_ERROR(parser.parse(descr, &parsed->fortran_order, &parsed->shape));
  parsed->data_offset = header_start + header_len;
  return Status::success();
}

Result<ParsedHeader> parse_header(const std::uint8_t* bytes, std::size_t size, const char* what) {
  ParsedHeader parsed;
  std::string descr;
  T2MX_RETURN_IF_ERROR(parse_header_fields(bytes, size, what, &descr, &parsed));
  T2MX_ASSIGN_OR_RETURN(parsed.info, parse_descr(descr, what));
  return parsed;
}

// Multiplies the shape out, refusing overflow. Returns false on overflow.
bool checked_count(const std::vector<std::int64_t>& shape, std::size_t item_size,
                   std::size_t* count, std::size_t* bytes) {
  std::size_t n = 1;
  for (std::int64_t d : shape) {
    if (d < 0) return false;
    std::size_t ud = static_cast<std::size_t>(d);
    if (ud != 0 && n > std::numeric_limits<std::size_t>::max() / ud) return false;
    n *= ud;
  }
  if (item_size != 0 && n > std::numeric_limits<std::size_t>::max() / item_size) return false;
  *count = n;
  *bytes = n * item_size;
  return true;
}

// Reorders elements between Fortran and C layouts. `to_c` true: src is Fortran, dst C.
void transpose_layout(const std::uint8_t* src, std::uint8_t* dst,
                      const std::vector<std::int64_t>& shape, std::size_t item_size,
                      std::size_t count, bool to_c) {
  std::size_t rank = shape.size();
  if (count == 0) return;
  if (rank <= 1) {
    std::memcpy(dst, src, count * item_size);
    return;
  }
  std::vector<std::size_t> fortran_stride(rank), index(rank, 0);
  std::size_t s = 1;
  for (std::size_t k = 0; k < rank; ++k) {
    fortran_stride[k] = s;
    s *= static_cast<std::size_t>(shape[k]);
  }
  // Walk the C order (last index fastest) and track the Fortran offset alongside.
  std::size_t fortran_offset = 0;
  for (std::size_t c = 0; c < count; ++c) {
    const std::uint8_t* from = to_c ? src + fortran_offset * item_size : src + c * item_size;
    std::uint8_t* to = to_c ? dst + c * item_size : dst + fortran_offset * item_size;
    std::memcpy(to, from, item_size);
    for (std::size_t k = rank; k-- > 0;) {
      ++index[k];
      fortran_offset += fortran_stride[k];
      if (index[k] < static_cast<std::size_t>(shape[k])) break;
      fortran_offset -= index[k] * fortran_stride[k];
      index[k] = 0;
    }
  }
}

template <typename Out>
Result<std::vector<Out>> convert_all(const NpyArray& a, bool allow_floating) {
  std::size_t n = a.element_count();
  if (a.data.size() != n * a.item_size()) {
    return Status::error(StatusCode::kInvalidArgument,
                         "array data holds %zu bytes, shape and dtype need %zu", a.data.size(),
                         n * a.item_size());
  }
  std::vector<Out> out(n);
  const std::uint8_t* p = a.data.data();
  auto load = [&](auto tag) {
    using T = decltype(tag);
    for (std::size_t i = 0; i < n; ++i) {
      T v;
      std::memcpy(&v, p + i * sizeof(T), sizeof(T));
      out[i] = static_cast<Out>(v);
    }
  };
  switch (a.dtype) {
    case DType::kBool:
      for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<Out>(p[i] != 0 ? 1 : 0);
      break;
    case DType::kInt8:
      load(std::int8_t{});
      break;
    case DType::kUInt8:
      load(std::uint8_t{});
      break;
    case DType::kInt16:
      load(std::int16_t{});
      break;
    case DType::kUInt16:
      load(std::uint16_t{});
      break;
    case DType::kInt32:
      load(std::int32_t{});
      break;
    case DType::kUInt32:
      load(std::uint32_t{});
      break;
    case DType::kInt64:
      load(std::int64_t{});
      break;
    case DType::kUInt64:
      load(std::uint64_t{});
      break;
    case DType::kFloat16:
    case DType::kFloat32:
    case DType::kFloat64:
      if (!allow_floating) {
        return Status::error(StatusCode::kInvalidArgument,
                             "array of dtype %s does not convert to an integer type",
                             dtype_name(a.dtype));
      }
      if (a.dtype == DType::kFloat16) {
        for (std::size_t i = 0; i < n; ++i) {
          std::uint16_t h;
          std::memcpy(&h, p + 2 * i, 2);
          out[i] = static_cast<Out>(half_to_float(h));
        }
      } else if (a.dtype == DType::kFloat32) {
        load(float{});
      } else {
        load(double{});
      }
      break;
    case DType::kUnicode:
    case DType::kBytes:
      return Status::error(StatusCode::kInvalidArgument,
                           "array of dtype %s does not convert to a number", dtype_name(a.dtype));
  }
  return out;
}

void append_utf8(std::uint32_t cp, std::string* out) {
  if (cp < 0x80) {
    out->push_back(static_cast<char>(cp));
  } else if (cp < 0x800) {
    out->push_back(static_cast<char>(0xC0 | (cp >> 6)));
    out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else if (cp < 0x10000) {
    out->push_back(static_cast<char>(0xE0 | (cp >> 12)));
    out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else {
    out->push_back(static_cast<char>(0xF0 | (cp >> 18)));
    out->push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  }
}

// UTF-8 to code points; a byte that does not start a valid sequence becomes U+FFFD.
std::vector<std::uint32_t> decode_utf8(const std::string& text) {
  std::vector<std::uint32_t> cps;
  std::size_t i = 0;
  while (i < text.size()) {
    unsigned char c = static_cast<unsigned char>(text[i]);
    std::size_t extra = c < 0x80         ? 0
                        : (c >> 5) == 6  ? 1
                        : (c >> 4) == 14 ? 2
                        : (c >> 3) == 30 ? 3
                                         : 4;
    bool ok = extra < 4 && i + extra < text.size();
    std::uint32_t cp = extra == 0 ? c : c & (0x3Fu >> extra);
    for (std::size_t k = 1; ok && k <= extra; ++k) {
      unsigned char cc = static_cast<unsigned char>(text[i + k]);
      if ((cc & 0xC0) != 0x80) ok = false;
      cp = (cp << 6) | (cc & 0x3Fu);
    }
    cps.push_back(ok ? cp : 0xFFFDu);
    i += ok ? extra + 1 : 1;
  }
  return cps;
}

std::string shape_text(const std::vector<std::int64_t>& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    s += std::to_string(shape[i]);
    if (shape.size() == 1 || i + 1 < shape.size()) s += ",";
    if (i + 1 < shape.size()) s += " ";
  }
  return s + ")";
}

}  // namespace

const char* dtype_name(DType dtype) {
  switch (dtype) {
    case DType::kBool:
      return "bool";
    case DType::kInt8:
      return "int8";
    case DType::kUInt8:
      return "uint8";
    case DType::kInt16:
      return "int16";
    case DType::kUInt16:
      return "uint16";
    case DType::kInt32:
      return "int32";
    case DType::kUInt32:
      return "uint32";
    case DType::kInt64:
      return "int64";
    case DType::kUInt64:
      return "uint64";
    case DType::kFloat16:
      return "float16";
    case DType::kFloat32:
      return "float32";
    case DType::kFloat64:
      return "float64";
    case DType::kUnicode:
      return "unicode";
    case DType::kBytes:
      return "bytes";
  }
  return "unknown";
}

std::size_t NpyArray::element_count() const {
  std::size_t n = 1;
  for (std::int64_t d : shape) n *= d < 0 ? 0 : static_cast<std::size_t>(d);
  return n;
}

std::size_t NpyArray::item_size() const {
  std::size_t unit = scalar_size(dtype);
  return dtype == DType::kUnicode || dtype == DType::kBytes ? unit * string_length : unit;
}

Result<std::vector<float>> NpyArray::to_float32() const {
  return convert_all<float>(*this, true);
}
Result<std::vector<double>> NpyArray::to_float64() const {
  return convert_all<double>(*this, true);
}
Result<std::vector<std::int64_t>> NpyArray::to_int64() const {
  return convert_all<std::int64_t>(*this, false);
}

Result<std::string> NpyArray::string_at(std::size_t index) const {
  if (dtype != DType::kUnicode && dtype != DType::kBytes) {
    return Status::error(StatusCode::kInvalidArgument, "array of dtype %s holds no strings",
                         dtype_name(dtype));
  }
  if (index >= element_count() || (index + 1) * item_size() > data.size()) {
    return Status::error(StatusCode::kOutOfRange, "string index %zu is past %zu elements", index,
                         element_count());
  }
  const std::uint8_t* p = data.data() + index * item_size();
  std::string out;
  if (dtype == DType::kBytes) {
    std::size_t n = string_length;
    while (n > 0 && p[n - 1] == 0) --n;
    out.assign(reinterpret_cast<const char*>(p), n);
    return out;
  }
  std::size_t n = string_length;
  while (n > 0 && read_le(p + 4 * (n - 1), 4) == 0) --n;
  for (std::size_t i = 0; i < n; ++i) append_utf8(read_le(p + 4 * i, 4), &out);
  return out;
}

namespace {
template <typename T>
NpyArray make_array(DType dtype, std::vector<std::int64_t> shape, const std::vector<T>& values) {
  NpyArray a;
  a.dtype = dtype;
  a.shape = std::move(shape);
  a.data.resize(values.size() * sizeof(T));
  if (!values.empty()) std::memcpy(a.data.data(), values.data(), a.data.size());
  return a;
}
}  // namespace

NpyArray make_float32_array(std::vector<std::int64_t> shape, const std::vector<float>& values) {
  return make_array(DType::kFloat32, std::move(shape), values);
}
NpyArray make_float64_array(std::vector<std::int64_t> shape, const std::vector<double>& values) {
  return make_array(DType::kFloat64, std::move(shape), values);
}
NpyArray make_int32_array(std::vector<std::int64_t> shape,
                          const std::vector<std::int32_t>& values) {
  return make_array(DType::kInt32, std::move(shape), values);
}
NpyArray make_int64_array(std::vector<std::int64_t> shape,
                          const std::vector<std::int64_t>& values) {
  return make_array(DType::kInt64, std::move(shape), values);
}
NpyArray make_float64_scalar(double value) {
  return make_array(DType::kFloat64, {}, std::vector<double>{value});
}

NpyArray make_string_scalar(const std::string& text) {
  std::vector<std::uint32_t> cps = decode_utf8(text);
  NpyArray a;
  a.dtype = DType::kUnicode;
  a.string_length = cps.empty() ? 1 : cps.size();  // numpy's '<U0' is awkward; keep >= 1
  a.data.assign(a.string_length * 4, 0);
  for (std::size_t i = 0; i < cps.size(); ++i) {
    for (int b = 0; b < 4; ++b)
      a.data[4 * i + static_cast<std::size_t>(b)] = static_cast<std::uint8_t>(cps[i] >> (8 * b));
  }
  return a;
}

bool npy_holds_python_objects(const std::uint8_t* bytes, std::size_t size) {
  ParsedHeader parsed;
  std::string descr;
  if (!parse_header_fields(bytes, size, "npy", &descr, &parsed).is_ok()) return false;
  std::size_t kind =
      !descr.empty() && (descr[0] == '<' || descr[0] == '>' || descr[0] == '|' || descr[0] == '=')
          ? 1
          : 0;
  return descr.size() > kind && descr[kind] == 'O';
}

Result<NpyArray> parse_npy(const std::uint8_t* bytes, std::size_t size, const char* what) {
  T2MX_ASSIGN_OR_RETURN(ParsedHeader header, parse_header(bytes, size, what));
  std::size_t count = 0, data_bytes = 0;
  if (!checked_count(header.shape, header.info.item_size, &count, &data_bytes)) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: header field 'shape' %s overflows the address space", what,
                         shape_text(header.shape).c_str());
  }
  std::size_t available = size - header.data_offset;
  if (available != data_bytes) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: header field 'shape' %s of %s needs %zu data bytes, the array "
                         "holds %zu",
                         what, shape_text(header.shape).c_str(),
                         descr_of(header.info.dtype, header.info.string_length).c_str(), data_bytes,
                         available);
  }
  NpyArray a;
  a.dtype = header.info.dtype;
  a.string_length = header.info.string_length;
  a.shape = header.shape;
  a.data.resize(data_bytes);
  const std::uint8_t* src = bytes + header.data_offset;
  if (header.fortran_order) {
    transpose_layout(src, a.data.data(), a.shape, header.info.item_size, count, true);
  } else if (data_bytes != 0) {
    std::memcpy(a.data.data(), src, data_bytes);
  }
  if (header.info.big_endian && header.info.swap_unit > 1) {
    std::size_t unit = header.info.swap_unit;
    for (std::size_t off = 0; off + unit <= a.data.size(); off += unit) {
      for (std::size_t i = 0; i < unit / 2; ++i)
        std::swap(a.data[off + i], a.data[off + unit - 1 - i]);
    }
  }
  return a;
}

Result<std::vector<std::uint8_t>> serialize_npy(const NpyArray& array, NpyWriteOptions options) {
  for (std::int64_t d : array.shape) {
    if (d < 0) {
      return Status::error(StatusCode::kInvalidArgument, "array shape %s has a negative size",
                           shape_text(array.shape).c_str());
    }
  }
  if ((array.dtype == DType::kUnicode || array.dtype == DType::kBytes) &&
      array.string_length == 0) {
    return Status::error(StatusCode::kInvalidArgument, "string array has string_length 0");
  }
  std::size_t count = 0, data_bytes = 0;
  if (!checked_count(array.shape, array.item_size(), &count, &data_bytes) ||
      data_bytes != array.data.size()) {
    return Status::error(StatusCode::kInvalidArgument,
                         "array of shape %s and dtype %s needs %zu bytes, data holds %zu",
                         shape_text(array.shape).c_str(), dtype_name(array.dtype), data_bytes,
                         array.data.size());
  }
  std::string header = "{'descr': '" + descr_of(array.dtype, array.string_length) +
                       "', 'fortran_order': " + (options.fortran_order ? "True" : "False") +
                       ", 'shape': " + shape_text(array.shape) + ", }";
  // Pad with spaces and end in '\n' so the data starts on a 64-byte boundary.
  std::size_t prefix = 10;
  std::size_t total = prefix + header.size() + 1;
  if (total > 65535 + prefix) prefix = 12;
  total = prefix + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header.push_back('\n');
  std::vector<std::uint8_t> out(prefix + header.size() + data_bytes);
  std::memcpy(out.data(), kMagic, sizeof(kMagic));
  out[6] = prefix == 10 ? 1 : 2;
  out[7] = 0;
  std::size_t len = header.size();
  for (std::size_t b = 0; b < prefix - 8; ++b)
    out[8 + b] = static_cast<std::uint8_t>(len >> (8 * b));
  std::memcpy(out.data() + prefix, header.data(), header.size());
  std::uint8_t* dst = out.data() + prefix + header.size();
  if (options.fortran_order) {
    transpose_layout(array.data.data(), dst, array.shape, array.item_size(), count, false);
  } else if (data_bytes != 0) {
    std::memcpy(dst, array.data.data(), data_bytes);
  }
  return out;
}

Result<NpyArray> read_npy_file(const char* path) {
  T2MX_ASSIGN_OR_RETURN(platform::MappedFile file, platform::MappedFile::open(path));
  return parse_npy(file.data(), file.size(), path);
}

Status write_binary_file(const char* path, const std::vector<std::uint8_t>& bytes) {
  // Never in place: a failed or killed write leaves the old file, and a reader that has it
  // mapped keeps its bytes (platform/atomic_file.h).
  return platform::write_file_atomically(path != nullptr ? path : "", bytes.data(), bytes.size());
}

Status write_npy_file(const char* path, const NpyArray& array, NpyWriteOptions options) {
  T2MX_ASSIGN_OR_RETURN(std::vector<std::uint8_t> bytes, serialize_npy(array, options));
  return write_binary_file(path, bytes);
}

}  // namespace t2mx::exporter
