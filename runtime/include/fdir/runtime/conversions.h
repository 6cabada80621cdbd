// Small conversions the process nodes share: Eigen vectors to and from the
// fixed message arrays, seconds to a std::chrono duration. Codes and message
// packing are in wire_codec.h.
#pragma once

#include <chrono>

#include <Eigen/Dense>

#include "fdir/transport/messages.h"

namespace fdir::runtime {

/// Copies v into the first v.size() entries of a message array.
template <typename Array>
void CopyTo(const Eigen::VectorXd& v, Array* out) {
  for (Eigen::Index i = 0; i < v.size(); ++i) (*out)[static_cast<size_t>(i)] = v(i);
}

/// The first n entries of a message array.
template <typename Array>
Eigen::VectorXd ToVector(const Array& a, int n) {
  return Eigen::Map<const Eigen::VectorXd>(a.data(), n);
}

inline std::chrono::nanoseconds Seconds(double s) { return std::chrono::nanoseconds(static_cast<long long>(s * 1e9)); }

}  // namespace fdir::runtime
