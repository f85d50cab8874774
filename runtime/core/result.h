// Result<T>: a value or the Status that says why there is none (ExecuTorch's Result, in
// small). T must be movable; no heap is used by Result itself.
#pragma once

#include <new>
#include <type_traits>
#include <utility>

#include "runtime/core/status.h"

namespace t2mx {

template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : has_value_(true) { new (&storage_) T(std::move(value)); }  // NOLINT
  Result(Status status) : status_(status) {                                    // NOLINT
    if (status_.is_ok()) status_ = Status::error(StatusCode::kInternal, "Result made from OK");
  }
  Result(Result&& other) noexcept : status_(other.status_), has_value_(other.has_value_) {
    if (has_value_) new (&storage_) T(std::move(other.value()));
  }
  Result(const Result&) = delete;
  Result& operator=(const Result&) = delete;
  Result& operator=(Result&&) = delete;
  ~Result() {
    if (has_value_) value().~T();
  }

  bool ok() const { return has_value_; }
  const Status& status() const { return status_; }
  T& value() & { return *std::launder(reinterpret_cast<T*>(&storage_)); }
  const T& value() const& { return *std::launder(reinterpret_cast<const T*>(&storage_)); }
  T&& value() && { return std::move(*std::launder(reinterpret_cast<T*>(&storage_))); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }

 private:
  Status status_;
  bool has_value_ = false;
  typename std::aligned_storage<sizeof(T), alignof(T)>::type storage_;
};

}  // namespace t2mx

// `T2MX_ASSIGN_OR_RETURN(auto x, make())` binds x to the value or returns the error.
#define T2MX_CONCAT_INNER_(a, b) a##b
#define T2MX_CONCAT_(a, b) T2MX_CONCAT_INNER_(a, b)
#define T2MX_ASSIGN_OR_RETURN(decl, expr) \
  T2MX_ASSIGN_OR_RETURN_IMPL_(T2MX_CONCAT_(t2mx_result_, __LINE__), decl, expr)
#define T2MX_ASSIGN_OR_RETURN_IMPL_(tmp, decl, expr) \
  auto tmp = (expr);                                 \
  if (!tmp.ok()) return tmp.status();                \
  decl = std::move(tmp).value()
