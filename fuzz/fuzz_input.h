// Fuzz-input reader shared by the fuzz targets: fixed-size fields taken in order from the bytes
// (zero once the input is exhausted), so one input decodes to one message deterministically.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace fdir::fuzz {

class FuzzInput {
 public:
  FuzzInput(const uint8_t* data, size_t size) : data_(data), size_(size) {}

  template <typename T>
  T Take() {
    T value{};
    const size_t n = std::min(sizeof(T), size_ - used_);
    if (n) std::memcpy(&value, data_ + used_, n);
    used_ += n;
    return value;
  }
  void TakeBytes(void* out, size_t count) {
    const size_t n = std::min(count, size_ - used_);
    std::memset(out, 0, count);
    if (n) std::memcpy(out, data_ + used_, n);
    used_ += n;
  }
  std::string Rest() {
    std::string s(reinterpret_cast<const char*>(data_ + used_), size_ - used_);
    used_ = size_;
    return s;
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t used_ = 0;
};

}  // namespace fdir::fuzz
