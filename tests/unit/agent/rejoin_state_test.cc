// The files a restarted agent rejoins from (agent/include/fdir/agent/rejoin_state.h): what is
// written is read back bit for bit, and a torn, corrupt or foreign file is refused naming it.
#include "fdir/agent/rejoin_state.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace fdir::agent {
namespace {

const RejoinIdentity kWho{3, 0x1234abcdULL, 4, 2};

std::string Folder(const std::string& name) {
  const std::string dir = std::filesystem::temp_directory_path() / ("rejoin_state_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir + "/agent_state");
  return dir;
}

JournalStep Step(long step) {
  JournalStep s;
  s.measurement.vehicle = kWho.vehicle;
  s.measurement.step = step;
  s.measurement.t = 0.05 * static_cast<double>(step);
  s.measurement.n = kWho.n;
  s.measurement.x[2] = 500.0 + 1e-13 * static_cast<double>(step);
  s.measurement.x[3] = std::nan("");  // a sensor dropout is a valid measurement
  transport::FdirStatus report;
  report.vehicle = 1;
  report.event = transport::kFdirReconfigured;
  s.neighbour_reports.push_back(report);
  TeamAdoption a;
  a.certified = true;
  a.K = Eigen::MatrixXd::Random(2, 4);
  a.FF = Eigen::MatrixXd::Identity(2, 2);
  a.P = Eigen::MatrixXd::Random(4, 4);
  a.B_eff = Eigen::MatrixXd::Random(4, 2);
  a.ubar = Eigen::VectorXd::Random(2);
  a.margin = -0.1234567890123;
  a.team_code = transport::kTeamSearched;
  a.team_margin = std::nan("");
  s.adoptions.push_back(a);
  s.input.t = s.measurement.t;
  s.input.x = Eigen::VectorXd::Random(4);
  s.input.u0 = Eigen::VectorXd::Random(2);
  s.input.neighbours = {Eigen::VectorXd::Random(4), Eigen::VectorXd::Random(4)};
  s.command.vehicle = kWho.vehicle;
  s.command.step = step;
  s.command.m = kWho.m;
  s.command.u[0] = 0.1 / 3.0;
  s.command.u[1] = -2.0 / 7.0;
  s.fdir_reports = 2;
  return s;
}

void ExpectRefused(const std::function<void()>& load, const std::string& file, const std::string& why) {
  try {
    load();
    FAIL() << "accepted; want refused with '" << why << "'";
  } catch (const RejoinError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file), std::string::npos) << what;
    EXPECT_NE(what.find(why), std::string::npos) << what;
  }
}

TEST(RejoinState, JournalReadsBackBitForBit) {
  const std::string dir = Folder("roundtrip");
  const std::string path = JournalPath(dir, kWho.vehicle);
  std::vector<JournalStep> written = {Step(0), Step(1), Step(2)};
  {
    StepJournal journal(path, kWho);
    for (const JournalStep& s : written) journal.Append(s);
    EXPECT_EQ(journal.records(), 3);
  }
  const JournalContents read = ReadJournal(path, kWho);
  ASSERT_EQ(read.steps.size(), 3u);
  EXPECT_EQ(read.torn_bytes, 0);
  EXPECT_EQ(read.bytes, static_cast<long>(std::filesystem::file_size(path)));
  for (size_t k = 0; k < 3; ++k) {
    const JournalStep &a = written[k], &b = read.steps[k];
    EXPECT_EQ(b.measurement.step, a.measurement.step);
    EXPECT_EQ(b.measurement.x[2], a.measurement.x[2]);
    EXPECT_TRUE(std::isnan(b.measurement.x[3]));
    EXPECT_EQ(b.command.u, a.command.u);
    ASSERT_EQ(b.adoptions.size(), 1u);
    EXPECT_EQ(b.adoptions[0].K, a.adoptions[0].K);
    EXPECT_EQ(b.adoptions[0].P, a.adoptions[0].P);
    EXPECT_EQ(b.adoptions[0].margin, a.adoptions[0].margin);
    EXPECT_TRUE(std::isnan(b.adoptions[0].team_margin));
    EXPECT_EQ(b.input.x, a.input.x);
    ASSERT_TRUE(b.input.u0.has_value());
    EXPECT_EQ(*b.input.u0, *a.input.u0);
    EXPECT_FALSE(b.input.x_leader.has_value());
    ASSERT_EQ(b.input.neighbours.size(), 2u);
    EXPECT_EQ(b.input.neighbours[1], a.input.neighbours[1]);
    EXPECT_EQ(b.neighbour_reports.size(), 1u);
    EXPECT_EQ(b.fdir_reports, 2);
  }
  // A rejoined agent continues the same journal after its last whole record; under a switching
  // topology a record also holds what the agent follows of the graph (when it changed).
  JournalStep switched = Step(3);
  FollowedTopology f;
  f.inbox.sets = {NeighbourSet{0, 0, 0.0, true, {1}}, NeighbourSet{1, 80, 4.0, false, {2, 4}}};
  f.inbox.pending = {NeighbourSet{2, transport::kPendingStep, 9.5, false, {4}}};
  f.inbox.in_force = 1;
  f.inbox.neighbourhood = {1, false, {2, 4}};
  f.inbox.states = {0, 2, 4};
  f.inbox.fdir = {2, 4};
  f.inbox.fdir_from = {{4, 80L, 3}};
  f.inbox.fdir_taken = {{2, 1}, {4, 0}};
  f.reader_from_step = {{0, 0L}, {2, 0L}, {4, 79L}};
  switched.followed = f;
  {
    StepJournal journal(path, read.bytes);
    journal.Append(switched);
  }
  const JournalContents again = ReadJournal(path, kWho);
  ASSERT_EQ(again.steps.size(), 4u);
  EXPECT_FALSE(again.steps[2].followed.has_value());
  ASSERT_TRUE(again.steps[3].followed.has_value());
  EXPECT_EQ(*again.steps[3].followed, f);
}

TEST(RejoinState, TornLastRecordIsDroppedAndCorruptRecordRefused) {
  const std::string dir = Folder("torn");
  const std::string path = JournalPath(dir, kWho.vehicle);
  {
    StepJournal journal(path, kWho);
    for (long k = 0; k < 3; ++k) journal.Append(Step(k));
  }
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size - 10);  // the process died inside its last write
  const JournalContents torn = ReadJournal(path, kWho);
  EXPECT_EQ(torn.steps.size(), 2u);
  EXPECT_GT(torn.torn_bytes, 0);
  // A flipped byte inside a middle record is corruption, not a torn end.
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(torn.bytes / 2));
    f.put('\x5a');
  }
  ExpectRefused([&] { ReadJournal(path, kWho); }, path, "corrupt (checksum)");
}

TEST(RejoinState, ForeignJournalsAreRefused) {
  const std::string dir = Folder("foreign");
  const std::string path = JournalPath(dir, kWho.vehicle);
  {
    StepJournal journal(path, kWho);
    journal.Append(Step(0));
  }
  RejoinIdentity other_run = kWho;
  other_run.run_id = 0x99;
  ExpectRefused([&] { ReadJournal(path, other_run); }, path, "is another run");
  RejoinIdentity other_vehicle = kWho;
  other_vehicle.vehicle = 4;
  ExpectRefused([&] { ReadJournal(path, other_vehicle); }, path, "vehicle 3 (this agent is vehicle 4)");
  RejoinIdentity other_model = kWho;
  other_model.n = 6;
  ExpectRefused([&] { ReadJournal(path, other_model); }, path, "model dimensions");
  std::ofstream(path, std::ios::trunc) << "not a journal at all, but long enough to hold a header......";
  ExpectRefused([&] { ReadJournal(path, kWho); }, path, "bad magic");
  ExpectRefused([&] { ReadJournal(dir + "/missing.journal", kWho); }, dir + "/missing.journal", "cannot be read");
}

TEST(RejoinState, CheckpointReadsBackAndBadFilesAreRefusedNamingTheField) {
  const std::string dir = Folder("checkpoint");
  const std::string path = StatePath(dir, kWho.vehicle);
  AgentCheckpoint c;
  c.who = kWho;
  c.step = 220;
  c.records = 221;
  c.fdir_reports = 5;
  c.lost_mask = 1u << 5;
  c.K = Eigen::MatrixXd::Random(2, 4);
  c.certificate = -0.18155381943484145;
  transport::FdirStatus last;
  last.event = transport::kFdirReconfigured;
  last.step = 119;
  last.t = 5.95;
  last.m = 2;
  last.fault_type[1] = transport::kChannelOutage;
  last.effectiveness = {1.0, 0.0};
  last.certified = 1;
  last.team_state = transport::kTeamSearched;
  last.team_margin = std::nan("");
  c.last_report = last;
  WriteCheckpoint(path, c);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const AgentCheckpoint r = ReadCheckpoint(path, kWho);
  EXPECT_EQ(r.step, 220);
  EXPECT_EQ(r.records, 221);
  EXPECT_EQ(r.fdir_reports, 5);
  EXPECT_EQ(r.lost_mask, c.lost_mask);
  EXPECT_EQ(r.K, c.K);  // JSON keeps every bit of a double
  EXPECT_EQ(r.certificate, c.certificate);
  ASSERT_TRUE(r.last_report.has_value());
  EXPECT_EQ(r.last_report->team_state, transport::kTeamSearched);
  EXPECT_TRUE(std::isnan(r.last_report->team_margin));
  EXPECT_EQ(r.last_report->fault_type[1], transport::kChannelOutage);

  RejoinIdentity other_run = kWho;
  other_run.run_id = 0x77;
  ExpectRefused([&] { ReadCheckpoint(path, other_run); }, path, "run_id 000000001234abcd is another run");
  auto rewrite = [&](const std::string& from, const std::string& to) {
    std::ifstream in(path);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    std::ofstream(path, std::ios::trunc) << text;
  };
  rewrite("\"certificate\": -0.18155381943484145", "\"certificate\": \"x\"");
  ExpectRefused([&] { ReadCheckpoint(path, kWho); }, path, "field 'certificate' is not a finite number");
  WriteCheckpoint(path, c);
  rewrite("\"version\": 1", "\"version\": 9");
  ExpectRefused([&] { ReadCheckpoint(path, kWho); }, path, "format version 9");
  std::ofstream(path, std::ios::trunc) << "{\"format\": \"fdir-agent-st";
  ExpectRefused([&] { ReadCheckpoint(path, kWho); }, path, "not valid JSON");
}

TEST(RejoinState, CheckpointWriterWritesTheNewestOffTheCallersThread) {
  const std::string dir = Folder("writer");
  const std::string path = StatePath(dir, kWho.vehicle);
  {
    CheckpointWriter writer(path);
    for (long step = 0; step < 50; ++step) {
      AgentCheckpoint c;
      c.who = kWho;
      c.step = step;
      c.records = step + 1;
      c.K = Eigen::MatrixXd::Constant(2, 4, static_cast<double>(step));
      writer.Submit(c);
    }
  }  // the last one is written before the writer goes
  const AgentCheckpoint r = ReadCheckpoint(path, kWho);
  EXPECT_EQ(r.step, 49);
  EXPECT_EQ(r.K(1, 3), 49.0);
  CheckpointWriter broken(dir + "/no/such/folder/vehicle_3.state");
  AgentCheckpoint c;
  c.who = kWho;
  c.records = 1;
  broken.Submit(c);
  std::string error;
  for (int k = 0; k < 200 && error.empty(); ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    error = broken.TakeError();
  }
  EXPECT_NE(error.find("no/such/folder/vehicle_3.state"), std::string::npos) << error;
}

}  // namespace
}  // namespace fdir::agent
