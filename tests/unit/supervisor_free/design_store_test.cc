// design_store: round trip of a chapter-5 design and rejection of a stale file.
#include "design_store/design_store.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "case_study_ch5.h"

namespace fdir::design_store {
namespace {

using Eigen::MatrixXd;

Ch5DesignInputs CaseInputs() {
  Ch5DesignInputs in;
  in.A = supervisor_free::testing::Ch5A();
  in.B = supervisor_free::testing::Ch5B();
  in.F = supervisor_free::testing::Ch5F();
  in.Q = MatrixXd::Identity(4, 4);
  in.Q2 = MatrixXd::Identity(1, 1);
  in.graphs = supervisor_free::testing::Ch5Graphs();
  in.method = "quad";
  in.x0 = Eigen::VectorXd::LinSpaced(30, -1.0, 1.0);
  return in;
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()) + ".json")).string();
}

TEST(DesignStore, Fnv1aKnownValues) {
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(InputHash(CaseInputs()).size(), 16u);
}

TEST(DesignStore, HashIsCanonicalAndSensitive) {
  Ch5DesignInputs a = CaseInputs(), b = CaseInputs();
  std::reverse(b.graphs[0].edges.begin(), b.graphs[0].edges.end());
  b.graphs[1].edges.push_back(b.graphs[1].edges.front());  // duplicate edge counts once
  EXPECT_EQ(InputHash(a), InputHash(b));
  b = CaseInputs();
  b.Q(0, 0) = std::nextafter(1.0, 2.0);  // one ulp
  EXPECT_NE(InputHash(a), InputHash(b));
  b = CaseInputs();
  b.hull.delta1 = 0.2;
  EXPECT_NE(InputHash(a), InputHash(b));
  b = CaseInputs();
  b.graphs[2].edges.pop_back();
  EXPECT_NE(InputHash(a), InputHash(b));
}

TEST(DesignStore, RoundTripAndStaleRejection) {
  Ch5DesignInputs in = CaseInputs();
  const StoredCh5Design d = ComputeCh5Design(in);
  ASSERT_TRUE(d.certificate.certified);
  const std::string path = TempPath("ch5_design");
  Save(path, d);
  const StoredCh5Design r = Load(path, in);
  EXPECT_EQ(r.method, "quad");
  EXPECT_EQ(r.follower_ids, d.follower_ids);
  ASSERT_EQ(r.K2.size(), d.K2.size());
  for (size_t i = 0; i < d.K2.size(); ++i) EXPECT_EQ(r.K2[i], d.K2[i]);  // exact (17 digits)
  EXPECT_EQ(r.c, d.c);
  EXPECT_EQ(r.Pa, d.Pa);
  EXPECT_EQ(r.Qa, d.Qa);
  EXPECT_EQ(r.bound, d.bound);
  EXPECT_EQ(r.certificate.closed_loop_max_real, d.certificate.closed_loop_max_real);
  EXPECT_TRUE(r.certificate.certified);
  EXPECT_EQ(r.input_hash, InputHash(in));

  Ch5DesignInputs changed = in;
  changed.epsilon2 = 0.02;
  try {
    Load(path, changed);
    FAIL() << "expected DesignStoreError";
  } catch (const DesignStoreError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find(path), std::string::npos) << w;
    EXPECT_NE(w.find(d.input_hash), std::string::npos) << w;
    EXPECT_NE(w.find(InputHash(changed)), std::string::npos) << w;
  }
  std::filesystem::remove(path);
  EXPECT_THROW(Load(path, in), DesignStoreError);
}

TEST(DesignStore, HullRoundTripM1) {
  Ch5DesignInputs in = CaseInputs();
  in.method = "hull";
  in.M = 1;
  in.hull.t_max = 3;
  in.x0 = supervisor_free::InitialVirtualError(supervisor_free::BuildSwitchingTopology(in.graphs), 0, 1,
                                                supervisor_free::testing::Ch5InitialStates(), Eigen::VectorXd::Zero(4));
  const StoredCh5Design d = ComputeCh5Design(in);
  EXPECT_TRUE(d.certificate.certified);
  EXPECT_LE(d.bmi_residual, 0.0);
  const std::string path = TempPath("ch5_hull");
  Save(path, d);
  const StoredCh5Design r = Load(path, in);
  ASSERT_EQ(r.P.size(), 1u);
  EXPECT_EQ(r.P[0], d.P[0]);
  EXPECT_EQ(r.lambda.size(), 3u);
  EXPECT_EQ(r.bmi_residual, d.bmi_residual);
  std::filesystem::remove(path);
}

TEST(DesignStore, MalformedFile) {
  const std::string path = TempPath("ch5_bad");
  std::ofstream(path) << "{\"format\": \"something else\"}";
  EXPECT_THROW(LoadUnchecked(path), DesignStoreError);
  std::ofstream(path) << "{ not json";
  EXPECT_THROW(LoadUnchecked(path), DesignStoreError);
  std::filesystem::remove(path);
}

// Issue 13: Save replaces a design file of this project, never anything else (detected by content).
TEST(DesignStore, SaveNeverOverwritesAForeignFile) {
  StoredCh5Design d;
  d.method = "quad";
  d.input_hash = "0123456789abcdef";
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("ch5_foreign_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  auto text_of = [](const std::filesystem::path& p) {
    std::ifstream f(p);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  const auto foreign = dir / "notes.txt";
  std::ofstream(foreign) << "precious";
  EXPECT_FALSE(IsDesignFile(foreign.string()));
  try {
    Save(foreign.string(), d);
    ADD_FAILURE() << "overwrote a file that is not a design file";
  } catch (const DesignStoreError& e) {
    EXPECT_NE(std::string(e.what()).find("refusing to overwrite"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(foreign.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(text_of(foreign), "precious");
  // JSON of another kind, and a link to the foreign file, are refused too.
  const auto other_json = dir / "other.json";
  std::ofstream(other_json) << R"({"format": "something-else", "version": 1})";
  EXPECT_THROW(Save(other_json.string(), d), DesignStoreError);
  EXPECT_EQ(text_of(other_json), R"({"format": "something-else", "version": 1})");
  const auto link = dir / "link.json";
  std::filesystem::create_symlink(foreign, link);
  EXPECT_THROW(Save(link.string(), d), DesignStoreError);
  EXPECT_EQ(text_of(foreign), "precious");
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  // A new path, then the design file itself, are written; no temporary file is left behind.
  const auto design = dir / "d.design.json";
  Save(design.string(), d);
  EXPECT_TRUE(IsDesignFile(design.string()));
  d.input_hash = "fedcba9876543210";
  Save(design.string(), d);
  EXPECT_EQ(LoadUnchecked(design.string()).input_hash, "fedcba9876543210");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 4);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fdir::design_store
