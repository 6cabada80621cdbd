// Text into a message's fixed, NUL-terminated char field (reasons, names).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <string_view>

namespace fdir::transport {

/// Copies `text` into `field` and zeroes the rest. A text longer than the field keeps its start
/// and its end, joined by "...": the end of a reason says what was decided or is in force.
template <size_t N>
void SetText(std::array<char, N>& field, std::string_view text) {
  static_assert(N >= 8, "a text field holds at least a few characters and the NUL");
  constexpr size_t kCap = N - 1;
  field.fill('\0');
  if (text.size() <= kCap) {
    std::copy(text.begin(), text.end(), field.begin());
    return;
  }
  constexpr std::string_view kCut = "...";
  constexpr size_t kTail = std::min<size_t>(40, (kCap - kCut.size()) / 2);
  constexpr size_t kHead = kCap - kCut.size() - kTail;
  auto out = std::copy_n(text.begin(), kHead, field.begin());
  out = std::copy(kCut.begin(), kCut.end(), out);
  std::copy(text.end() - kTail, text.end(), out);
}

}  // namespace fdir::transport
