// FieldPath: the dotted path to the field being checked ("gpt.branches[1].blocks[3].attn"),
// built on a fixed buffer as the verifier walks down and restored by scopes on the way up,
// so every error message can name its field without allocating.
#pragma once

#include <cstddef>
#include <cstdio>

namespace t2mx::model {

class FieldPath {
 public:
  // Restores the path to its length before the push when it goes out of scope.
  class Scope {
   public:
    Scope(FieldPath& path, std::size_t saved) : path_(path), saved_(saved) {}
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;
    ~Scope() { path_.truncate(saved_); }

   private:
    FieldPath& path_;
    std::size_t saved_;
  };

  // Appends ".name" ("name" at the root).
  [[nodiscard]] Scope field(const char* name) {
    std::size_t saved = length_;
    append(length_ == 0 ? "%s" : ".%s", name);
    return Scope(*this, saved);
  }
  // Appends "[index]".
  [[nodiscard]] Scope index(std::size_t i) {
    std::size_t saved = length_;
    append("[%zu]", i);
    return Scope(*this, saved);
  }
  const char* c_str() const { return buffer_; }

 private:
  static constexpr std::size_t kCapacity = 160;

  template <typename T>
  void append(const char* format, T value) {
    if (length_ + 1 >= kCapacity) return;
    int n = std::snprintf(buffer_ + length_, kCapacity - length_, format, value);
    if (n < 0) return;
    length_ += static_cast<std::size_t>(n);
    if (length_ >= kCapacity) length_ = kCapacity - 1;
  }
  void truncate(std::size_t length) {
    length_ = length;
    buffer_[length_] = '\0';
  }

  char buffer_[kCapacity] = {};
  std::size_t length_ = 0;
};

}  // namespace t2mx::model
