// The one exception type of supervisor_free.
#pragma once

#include <stdexcept>
#include <string>

namespace fdir::supervisor_free {

/// Thrown by every design, solver and graph function when its input is invalid or the problem has
/// no solution. The message names the function, the condition that failed and, where known, why
/// (e.g. "SolveCare: no stabilising solution: the Hamiltonian has eigenvalues on the imaginary
/// axis, (A, B) is not stabilisable or (A, Q) has unobservable modes on it").
class DesignError : public std::runtime_error {
 public:
  explicit DesignError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace fdir::supervisor_free
