#include "supervisor_free/actuator_sets.h"

#include <algorithm>
#include <cmath>

#include <sstream>

#include "supervisor_free/design_error.h"

namespace fdir::supervisor_free {

namespace {
// Concatenates its arguments as an ostream would print them (the messages name fields and values).
template <typename... Parts>
std::string Cat(const Parts&... parts) {
  std::ostringstream out;
  out.precision(10);
  (out << ... << parts);
  return out.str();
}
}  // namespace

std::vector<std::vector<int>> IndistinguishableSets(const Eigen::Ref<const Eigen::MatrixXd>& B, double rel_tol) {
  if (B.size() == 0 || !B.allFinite()) throw DesignError("IndistinguishableSets: B must be non-empty and finite");
  if (!(rel_tol >= 0.0 && rel_tol < 1.0)) throw DesignError(Cat("IndistinguishableSets: rel_tol = ", rel_tol, " is not in [0, 1)"));
  const Eigen::Index m = B.cols();
  double scale = 0.0;
  for (Eigen::Index k = 0; k < m; ++k) scale = std::max(scale, B.col(k).norm());
  const double tol = rel_tol * scale;
  std::vector<std::vector<int>> sets;
  std::vector<bool> placed(static_cast<size_t>(m), false);
  for (Eigen::Index k = 0; k < m; ++k) {
    if (placed[static_cast<size_t>(k)]) continue;
    std::vector<int> set{static_cast<int>(k) + 1};
    placed[static_cast<size_t>(k)] = true;
    const Eigen::VectorXd bk = B.col(k);
    for (Eigen::Index l = k + 1; l < m; ++l) {
      if (placed[static_cast<size_t>(l)]) continue;
      const Eigen::VectorXd bl = B.col(l);
      if ((bk - bl).norm() <= tol) {
        set.push_back(static_cast<int>(l) + 1);
        placed[static_cast<size_t>(l)] = true;
        continue;
      }
      // Parallel but not identical: |bk' bl| = |bk| |bl| (both non-zero).
      const double nk = bk.norm(), nl = bl.norm();
      if (nk > tol && nl > tol && std::fabs(std::fabs(bk.dot(bl)) - nk * nl) <= rel_tol * nk * nl)
        throw DesignError(Cat("IndistinguishableSets: columns ", k + 1, " and ", l + 1, " of B are parallel (ratio ",
                                  bk.dot(bl) / (nk * nk), ") but not identical; only identical columns have a set vocabulary"));
    }
    sets.push_back(std::move(set));
  }
  return sets;
}

bool HasIndistinguishableActuators(const std::vector<std::vector<int>>& sets) {
  for (const auto& s : sets)
    if (s.size() >= 2) return true;
  return false;
}

std::string SetName(const std::vector<int>& actuators) {
  std::string out;
  for (size_t i = 0; i < actuators.size(); ++i) {
    if (i > 0) out += i + 1 == actuators.size() ? " or " : ", ";
    out += std::to_string(actuators[i]);
  }
  return out;
}

std::string SetFaultProblem(int m, const ActuatorSetFault& f) {
  if (f.actuators.size() < 2) return Cat("set fault: actuators has ", f.actuators.size(), " member(s), a set needs at least 2");
  for (size_t i = 0; i < f.actuators.size(); ++i) {
    const int k = f.actuators[i];
    if (k < 1 || k > m) return Cat("set fault: actuator ", k, " is outside 1..", m);
    if (i > 0 && k <= f.actuators[i - 1]) return Cat("set fault: actuators {", SetName(f.actuators), "} are not strictly ascending");
  }
  if (f.member != 0 && std::find(f.actuators.begin(), f.actuators.end(), f.member) == f.actuators.end())
    return Cat("set fault {", SetName(f.actuators), "}: member = ", f.member, " is not one of its actuators");
  const double g = static_cast<double>(f.actuators.size());
  if (!std::isfinite(f.effectiveness) || !std::isfinite(f.bound) || !std::isfinite(f.stuck_value) || !std::isfinite(f.confidence))
    return "set fault {" + SetName(f.actuators) + "}: a value is not finite";
  switch (f.type) {
    case FaultType::kLoe:
      if (!(f.effectiveness > 0.0 && f.effectiveness < 1.0))
        return Cat("set fault {", SetName(f.actuators), "}: effectiveness = ", f.effectiveness, " must be in (0, 1) for loe");
      if (f.bound < 0.0) return Cat("set fault {", SetName(f.actuators), "}: bound = ", f.bound, " must be >= 0");
      return "";
    case FaultType::kOutage:
      if (f.effectiveness != 0.0)
        return Cat("set fault {", SetName(f.actuators), "}: effectiveness = ", f.effectiveness, " must be 0 for outage");
      if (f.member != 0) return Cat("set fault {", SetName(f.actuators), "}: member = ", f.member, " but outage means every member out");
      return "";
    case FaultType::kStuck:
      if (std::fabs(f.effectiveness - (g - 1.0) / g) > 1e-12)
        return Cat("set fault {", SetName(f.actuators), "}: effectiveness = ", f.effectiveness, " must be (g - 1) / g = ", (g - 1.0) / g,
                   " for stuck (one member stuck, the others healthy)");
      return "";
    case FaultType::kNone: break;
  }
  return Cat("set fault {", SetName(f.actuators), "}: type ", ToString(f.type), " is not a set fault (loe, outage or stuck)");
}

std::vector<std::vector<ActuatorFault>> SetHypotheses(int m, const ActuatorSetFault& f, double lost_max) {
  if (const std::string problem = SetFaultProblem(m, f); !problem.empty()) throw DesignError("SetHypotheses: " + problem);
  const double g = static_cast<double>(f.actuators.size());
  std::vector<std::vector<ActuatorFault>> out;
  auto single = [](int k, FaultType type, double gamma, double stuck) {
    ActuatorFault a;
    a.actuator = k;
    a.type = type;
    a.effectiveness = type == FaultType::kLoe ? gamma : 1.0;
    a.stuck_value = type == FaultType::kStuck ? stuck : 0.0;
    return a;
  };
  switch (f.type) {
    case FaultType::kLoe: {
      const double alone = g * f.effectiveness - (g - 1.0);  // one member carries the whole loss
      if (alone >= 0.0)
        for (int k : f.actuators)
          if (f.member == 0 || k == f.member)
            out.push_back({alone < lost_max ? single(k, FaultType::kOutage, 0.0, 0.0) : single(k, FaultType::kLoe, alone, 0.0)});
      if (f.member != 0) {
        if (out.empty())
          throw DesignError(Cat("SetHypotheses: set {", SetName(f.actuators), "}: member ", f.member, " alone cannot give a = ",
                                f.effectiveness));
        break;
      }
      std::vector<ActuatorFault> all;
      for (int k : f.actuators) all.push_back(single(k, FaultType::kLoe, f.effectiveness, 0.0));
      out.push_back(all);
      break;
    }
    case FaultType::kOutage: {
      std::vector<ActuatorFault> all;
      for (int k : f.actuators) all.push_back(single(k, FaultType::kOutage, 0.0, 0.0));
      out.push_back(all);
      break;
    }
    default:  // kStuck: one member stuck at c, the others healthy
      for (int k : f.actuators)
        if (f.member == 0 || k == f.member) out.push_back({single(k, FaultType::kStuck, 0.0, f.stuck_value)});
  }
  return out;
}

}  // namespace fdir::supervisor_free
