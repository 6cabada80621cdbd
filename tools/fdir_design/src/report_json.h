// JSON helpers shared by the fdir_design reports (internal to the tool).
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

namespace fdir::design_tool::report_json {

// NaN and infinities have no JSON literal; nlohmann prints them as null, so do it explicitly.
inline nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

inline nlohmann::json Rows(const Eigen::MatrixXd& M) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < M.cols(); ++j) row.push_back(Number(M(i, j)));
    rows.push_back(row);
  }
  return rows;
}

inline nlohmann::json Vector(const Eigen::VectorXd& v) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(Number(v(i)));
  return out;
}

/// 0-based channels -> 1-based (thesis numbering).
inline nlohmann::json OneBased(const std::vector<int>& channels) {
  nlohmann::json out = nlohmann::json::array();
  for (int k : channels) out.push_back(k + 1);
  return out;
}

}  // namespace fdir::design_tool::report_json
