// Test helpers shared by the scenario tests: a shipped scenario's text with one
// substring replaced, and the check that parsing fails on a named field.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "fdir/scenario/scenario.h"

namespace fdir::scenario::testing {

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The file's text with the first `from` replaced by `to` (a test failure if `from` is absent).
inline std::string EditedFile(const std::string& path, const std::string& from, const std::string& to) {
  std::string text = ReadFile(path);
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << from << "' not in " << path;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

/// Expects ParseScenario to fail with an error naming `field` and containing `words`.
inline void ExpectError(const std::string& text, const std::string& field, const std::string& words) {
  try {
    ParseScenario(text, "test.yaml");
    ADD_FAILURE() << "accepted a scenario that should fail on " << field;
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field(), "test.yaml: " + field) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

}  // namespace fdir::scenario::testing
