// NumPy's .npy format: one n-dimensional array with a small text header
// (https://numpy.org/doc/stable/reference/generated/numpy.lib.format.html).
// Reads versions 1.0, 2.0 and 3.0; numeric dtypes of either byte order, strings
// (<U, |S) and bools; C or Fortran order, always handed back in C order and native
// (little-endian) byte order. Writes version 1.0 (2.0 when the header needs it).
//
// This is host-tool and loader code: NpyArray owns its bytes in a std::vector, and
// parsing allocates. Every malformed input is a Status naming the field at fault.
//
// Namespace t2mx::exporter (the component folder is runtime/export; `export` itself
// is a C++ keyword).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "runtime/core/result.h"

namespace t2mx::exporter {

// Element types. Strings keep numpy's fixed width (in characters) per element.
enum class DType : std::uint8_t {
  kBool,     // |b1
  kInt8,     // |i1
  kUInt8,    // |u1
  kInt16,    // <i2
  kUInt16,   // <u2
  kInt32,    // <i4
  kUInt32,   // <u4
  kInt64,    // <i8
  kUInt64,   // <u8
  kFloat16,  // <f2 (IEEE half; stored as raw 16-bit patterns)
  kFloat32,  // <f4
  kFloat64,  // <f8
  kUnicode,  // <U<n>: n UTF-32 code units per element
  kBytes,    // |S<n>: n bytes per element, NUL-padded
};

// Short name of a dtype ("float32"), for messages.
const char* dtype_name(DType dtype);

// One array. `data` is C order, little-endian, tightly packed:
// data.size() == element_count() * item_size().
struct NpyArray {
  DType dtype = DType::kFloat32;
  // Characters per element for kUnicode / kBytes; ignored otherwise.
  std::size_t string_length = 0;
  // Empty shape = a 0-d array (one element).
  std::vector<std::int64_t> shape;
  std::vector<std::uint8_t> data;

  std::size_t element_count() const;
  std::size_t item_size() const;

  // Typed view of the data; nullptr when T does not match dtype exactly
  // (the vector's storage is aligned for any scalar type).
  template <typename T>
  const T* typed() const;

  // Every element converted to float / double / int64. Integer and bool arrays
  // convert to floats; floating arrays do not convert to int64 (error), strings to
  // nothing (error).
  Result<std::vector<float>> to_float32() const;
  Result<std::vector<double>> to_float64() const;
  Result<std::vector<std::int64_t>> to_int64() const;

  // Element `index` of a kUnicode (as UTF-8) or kBytes array, trailing NULs removed.
  Result<std::string> string_at(std::size_t index) const;
};

// Makes arrays from values (copied). `shape` must match values.size() (checked by the
// writer, not here).
NpyArray make_float32_array(std::vector<std::int64_t> shape, const std::vector<float>& values);
NpyArray make_float64_array(std::vector<std::int64_t> shape, const std::vector<double>& values);
NpyArray make_int32_array(std::vector<std::int64_t> shape, const std::vector<std::int32_t>& values);
NpyArray make_int64_array(std::vector<std::int64_t> shape, const std::vector<std::int64_t>& values);
// A 0-d unicode array holding `text` (ASCII or UTF-8), as np.array('text') makes.
NpyArray make_string_scalar(const std::string& text);
// A 0-d float64 array (np.array(30.0)).
NpyArray make_float64_scalar(double value);

// Parses a whole .npy file held in `bytes` (copied into the result). `what` names the
// array in error messages (a path or an npz entry name).
// Errors (kInvalidFile unless noted): bad magic, unknown version (kUnsupportedVersion),
// truncated or unparsable header (naming the header key), unsupported dtype
// (kUnsupportedVersion, field 'descr', e.g. object '|O', complex, structured), shape
// overflow, data size that does not match shape × item size.
Result<NpyArray> parse_npy(const std::uint8_t* bytes, std::size_t size, const char* what);

// True when the header of this .npy says dtype object ('|O'): such arrays are pickled
// Python objects, which t2mx never unpickles. False for anything else or unparsable.
bool npy_holds_python_objects(const std::uint8_t* bytes, std::size_t size);

struct NpyWriteOptions {
  // Write the data in Fortran (column-major) order with 'fortran_order': True.
  bool fortran_order = false;
};

// Serialises `array` as a .npy file (version 1.0 header padded to 64 bytes, as numpy
// does). Errors: kInvalidArgument when data.size() does not match shape and dtype, or
// a shape entry is negative.
Result<std::vector<std::uint8_t>> serialize_npy(const NpyArray& array,
                                                NpyWriteOptions options = {});

// File helpers: read maps the file (platform::MappedFile); write replaces `path` atomically.
Result<NpyArray> read_npy_file(const char* path);
Status write_npy_file(const char* path, const NpyArray& array, NpyWriteOptions options = {});

// Replaces `path` with `bytes` through platform/atomic_file.h (a per-process temporary beside
// it, renamed on success): a failed write leaves an existing file as it was. kIoError names
// `path` (never the temporary) and errno's text.
Status write_binary_file(const char* path, const std::vector<std::uint8_t>& bytes);

// ---- template definitions ----
namespace detail {
// Stands for kFloat16, which has no C++ element type (typed<std::uint16_t>() is kUInt16 only).
struct NoElementType {};
// The element type of each numeric DType, in the enum's order.
using NumericElementTypes =
    std::tuple<bool, std::int8_t, std::uint8_t, std::int16_t, std::uint16_t, std::int32_t,
               std::uint32_t, std::int64_t, std::uint64_t, NoElementType, float, double>;
static_assert(static_cast<int>(DType::kFloat16) == 9 && static_cast<int>(DType::kFloat64) == 11,
              "NumericElementTypes follows the order of DType");

// Index of T in NumericElementTypes, or -1.
template <typename T, std::size_t... I>
constexpr int numeric_index(std::index_sequence<I...>) {
  int found = -1;
  ((found = std::is_same_v<T, std::tuple_element_t<I, NumericElementTypes>> ? static_cast<int>(I)
                                                                            : found),
   ...);
  return found;
}
// The DType whose elements are T; a compile error when there is none.
template <typename T>
constexpr DType dtype_of() {
  constexpr int index =
      numeric_index<T>(std::make_index_sequence<std::tuple_size_v<NumericElementTypes>>{});
  static_assert(index >= 0 && !std::is_same_v<T, NoElementType>,
                "NpyArray::typed<T>: T is not the element type of a numeric dtype");
  return static_cast<DType>(index);
}
}  // namespace detail

template <typename T>
const T* NpyArray::typed() const {
  if (dtype != detail::dtype_of<T>() || data.size() != element_count() * sizeof(T)) {
    return nullptr;
  }
  return reinterpret_cast<const T*>(data.data());
}

}  // namespace t2mx::exporter
