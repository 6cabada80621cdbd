// The strict number readers, the CLI11 conventions (--help, --version, unknown and repeated
// flags) and the shared flag table, through the functions every binary calls.
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fdir/runtime/cli.h"
#include "fdir/runtime/exit_codes.h"
#include "fdir/runtime/process_main.h"
#include "fdir/runtime/process_options.h"
#include "fdir/version.h"

namespace fdir::runtime {
namespace {

// The message of the UsageError `f` throws ("" when it throws none).
template <class F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(ParseIntFlag, ReadsDecimalIntegersInRange) {
  EXPECT_EQ(ParseIntFlag("--domain", "0", 0, 232), 0);
  EXPECT_EQ(ParseIntFlag("--domain", "232", 0, 232), 232);
  EXPECT_EQ(ParseIntFlag("--domain", "+7", 0, 232), 7);
  EXPECT_EQ(ParseIntFlag("--x", "-3", -5, 5), -3);
  EXPECT_EQ(ParseIntFlag("--domain", "010", 0, 232), 10);  // decimal, not octal 8
}

TEST(ParseIntFlag, RefusesEverythingElseNamingTheFlagAndText) {
  for (const std::string bad : {"", "0x10", "1e3", "5x", " 5", "5 ", "1.0", "1_0", "+", "-", "nan", "0b1"}) {
    const std::string message = ErrorOf([&] { ParseIntFlag("--domain", bad, 0, 232); });
    EXPECT_NE(message.find("--domain: '" + bad + "' is not an integer"), std::string::npos) << "'" << bad << "': " << message;
  }
  EXPECT_EQ(ErrorOf([] { ParseIntFlag("--domain", "233", 0, 232); }), "--domain: 233 is outside 0..232");
  EXPECT_EQ(ErrorOf([] { ParseIntFlag("--vehicle", "-1", 0, 63); }), "--vehicle: -1 is outside 0..63");
  EXPECT_NE(ErrorOf([] { ParseIntFlag("--vehicle", "99999999999999999999999", 0, 63); }).find("outside 0..63"),
            std::string::npos);
}

TEST(ParseNumberFlag, ReadsDecimalNumbers) {
  EXPECT_EQ(ParseNumberFlag("--warp", "2", NumberRule::kPositive), 2.0);
  EXPECT_EQ(ParseNumberFlag("--warp", "2.5", NumberRule::kPositive), 2.5);
  EXPECT_EQ(ParseNumberFlag("--warp", ".5", NumberRule::kPositive), 0.5);
  EXPECT_EQ(ParseNumberFlag("--warp", "5.", NumberRule::kPositive), 5.0);
  EXPECT_EQ(ParseNumberFlag("--warp", "1e3", NumberRule::kPositive), 1000.0);
  EXPECT_EQ(ParseNumberFlag("--at", "-1.5E-1", NumberRule::kFinite), -0.15);
  EXPECT_EQ(ParseNumberFlag("--u0-max", "0", NumberRule::kNonNegative), 0.0);
}

TEST(ParseNumberFlag, RefusesMalformedAndNonFiniteText) {
  for (const std::string bad : {"", "nan", "inf", "-inf", "0x1p3", "0x10", "1e", "e3", ".", " 1", "1 ", "1_0", "1,5", "2s"}) {
    const std::string message = ErrorOf([&] { ParseNumberFlag("--warp", bad, NumberRule::kFinite); });
    EXPECT_NE(message.find("--warp: '" + bad + "' is not a number"), std::string::npos) << "'" << bad << "': " << message;
  }
  EXPECT_EQ(ErrorOf([] { ParseNumberFlag("--warp", "1e400", NumberRule::kFinite); }), "--warp: 1e400 is not a finite number");
}

TEST(ParseNumberFlag, AppliesTheRule) {
  EXPECT_EQ(ErrorOf([] { ParseNumberFlag("--warp", "0", NumberRule::kPositive); }), "--warp: must be > 0, got 0");
  EXPECT_EQ(ErrorOf([] { ParseNumberFlag("--timeout", "-2", NumberRule::kPositive); }), "--timeout: must be > 0, got -2");
  EXPECT_EQ(ErrorOf([] { ParseNumberFlag("--u0-max", "-0.1", NumberRule::kNonNegative); }),
            "--u0-max: must be >= 0, got -0.1");
  EXPECT_EQ(ParseNumberFlag("--at", "-4", NumberRule::kFinite), -4.0);
}

TEST(ParseNumberFlag, UncheckedPassesNonFiniteWordsOnly) {
  EXPECT_TRUE(std::isnan(ParseNumberFlag("--value", "nan", NumberRule::kUnchecked)));
  EXPECT_EQ(ParseNumberFlag("--value", "-inf", NumberRule::kUnchecked), -INFINITY);
  EXPECT_EQ(ParseNumberFlag("--value", "Infinity", NumberRule::kUnchecked), INFINITY);
  EXPECT_EQ(ParseNumberFlag("--value", "0.25", NumberRule::kUnchecked), 0.25);
  EXPECT_NE(ErrorOf([] { ParseNumberFlag("--value", "nanx", NumberRule::kUnchecked); }), "");
  EXPECT_NE(ErrorOf([] { ParseNumberFlag("--value", "0x1p3", NumberRule::kUnchecked); }), "");
}

struct Parsed {
  std::optional<int> status;
  std::string out, err;
};

Parsed Parse(CLI::App& app, const std::vector<std::string>& args) {
  std::ostringstream out, err;
  Parsed p;
  p.status = ParseCommandLine(app, args, out, err);
  p.out = out.str();
  p.err = err.str();
  return p;
}

TEST(ParseCommandLine, HelpAndVersionExitZero) {
  CLI::App app{"a tool"};
  ConfigureApp(app, "some_tool", "Exit status: 0 fine.");
  int n = 0;
  AddIntFlag(app, "--count", &n, 1, 9, "how many");
  const Parsed help = Parse(app, {"--help"});
  ASSERT_EQ(help.status, exit_code::kOk);
  EXPECT_NE(help.out.find("--count"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("Exit status: 0 fine."), std::string::npos) << help.out;
  CLI::App app2{"a tool"};
  ConfigureApp(app2, "some_tool");
  const Parsed version = Parse(app2, {"--version"});
  ASSERT_EQ(version.status, exit_code::kOk);
  EXPECT_EQ(version.out, std::string("some_tool (fdir_team) ") + kVersion + "\n");
  EXPECT_EQ(VersionLine("x"), std::string("x (fdir_team) ") + kVersion);
}

TEST(ParseCommandLine, RefusesUnknownAbbreviatedRepeatedAndExtraArguments) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--bogus", "1"}, {"--cou", "2"}, {"--count", "2", "--count", "3"}, {"stray"},
        {"--count"}, {"--count", "0x2"}, {"--count="}}) {
    CLI::App app{"a tool"};
    ConfigureApp(app, "some_tool");
    int n = 0;
    AddIntFlag(app, "--count", &n, 1, 9, "how many");
    const Parsed p = Parse(app, args);
    EXPECT_EQ(p.status, exit_code::kBadInput) << args[0];
    EXPECT_EQ(p.err.rfind("some_tool: ", 0), 0u) << p.err;
  }
  CLI::App app{"a tool"};
  ConfigureApp(app, "some_tool");
  int n = 0;
  AddIntFlag(app, "--count", &n, 1, 9, "how many");
  const Parsed p = Parse(app, {"--count=4"});
  EXPECT_EQ(p.status, std::nullopt) << p.err;
  EXPECT_EQ(n, 4);
}

TEST(ParseCommandLine, SwitchesTakeNoValueAndTextIsNotEmpty) {
  CLI::App app{"a tool"};
  ConfigureApp(app, "some_tool");
  bool on = false;
  std::string name;
  AddSwitch(app, "--json", &on, "json");
  AddTextFlag(app, "--name", &name, "a name");
  EXPECT_EQ(Parse(app, {"--json=false"}).status, exit_code::kBadInput);
  CLI::App app2{"a tool"};
  ConfigureApp(app2, "some_tool");
  AddTextFlag(app2, "--name", &name, "a name");
  const Parsed p = Parse(app2, {"--name", ""});
  EXPECT_EQ(p.status, exit_code::kBadInput);
  EXPECT_NE(p.err.find("--name: empty value"), std::string::npos) << p.err;
}

TEST(SharedFlags, EveryProcessFlagIsReadAndChecked) {
  CLI::App app{"p"};
  ConfigureApp(app, "p");
  ProcessOptions o;
  AddSharedFlags(app, &o, kProcessFlags);
  const Parsed p = Parse(app, {"--scenario", "s.yaml", "--dds", "fast", "--domain", "7", "--mode", "realtime", "--warp",
                               "2.5", "--max-warp", "4", "--dds-interface", "10.0.0.2", "--dds-peer", "10.0.0.3",
                               "--dds-peer", "host-b", "--log-level", "warn"});
  ASSERT_EQ(p.status, std::nullopt) << p.err;
  EXPECT_EQ(o.scenario_path, "s.yaml");
  EXPECT_EQ(o.participant.backend, transport::Backend::kFastDds);
  EXPECT_EQ(o.participant.domain_id, 7);
  EXPECT_EQ(o.mode, scenario::TimeMode::kRealtime);
  EXPECT_EQ(o.warp, 2.5);
  EXPECT_EQ(o.max_warp, 4.0);
  EXPECT_EQ(o.participant.network.interface_address, "10.0.0.2");
  EXPECT_EQ(o.participant.network.peers, (std::vector<std::string>{"10.0.0.3", "host-b"}));
  EXPECT_EQ(o.log_level, "warn");
}

TEST(SharedFlags, DefaultsWhenAbsent) {
  CLI::App app{"p"};
  ConfigureApp(app, "p");
  ProcessOptions o;
  AddSharedFlags(app, &o, kProcessFlags);
  ASSERT_EQ(Parse(app, {}).status, std::nullopt);
  EXPECT_EQ(o.participant.domain_id, 0);
  EXPECT_EQ(o.participant.network.peers, transport::ParticipantOptions{}.network.peers);
  EXPECT_FALSE(o.mode);
  EXPECT_FALSE(o.warp);
  EXPECT_EQ(o.log_level, "info");
}

TEST(SharedFlags, BadValuesAreRefusedNamingTheFlag) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--domain", ""}, "--domain: '' is not an integer"},
      {{"--domain", "0x10"}, "--domain: '0x10' is not an integer"},
      {{"--domain", "1e3"}, "--domain: '1e3' is not an integer"},
      {{"--domain", "233"}, "--domain: 233 is outside 0..232"},
      {{"--dds", "opensplice"}, "--dds: "},
      {{"--mode", "fast"}, "--mode"},
      {{"--warp", "0"}, "--warp: must be > 0"},
      {{"--warp", "nan"}, "--warp: 'nan' is not a number"},
      {{"--max-warp", "inf"}, "--max-warp: 'inf' is not a number"},
      {{"--log-level", "loud"}, "--log-level: 'loud'"},
      {{"--dds-peer", "a;b"}, "--dds-peer: 'a;b' is not a host name"},
      {{"--dds-interface", ""}, "--dds-interface: empty value"},
      {{"--scenario", ""}, "--scenario: empty value"},
  };
  for (const auto& [args, needle] : cases) {
    CLI::App app{"p"};
    ConfigureApp(app, "p");
    ProcessOptions o;
    AddSharedFlags(app, &o, kProcessFlags);
    const Parsed p = Parse(app, args);
    EXPECT_EQ(p.status, exit_code::kBadInput) << args[0] << " " << args[1];
    EXPECT_NE(p.err.find(needle), std::string::npos) << args[0] << " " << args[1] << ": " << p.err;
  }
}

TEST(SharedFlags, AGroupNotTakenIsRefused) {
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--mode", "lockstep"}, {"--warp", "2"},
                                              {"--scenario", "s.yaml"}, {"--log-level", "info"}}) {
    CLI::App app{"operator tool"};
    ConfigureApp(app, "tool");
    ProcessOptions o;
    AddSharedFlags(app, &o, kParticipantFlags);
    const Parsed p = Parse(app, args);
    EXPECT_EQ(p.status, exit_code::kBadInput) << args[0];
    EXPECT_NE(p.err.find(args[0]), std::string::npos) << p.err;
  }
}

TEST(ExitStatusOf, InputErrorsAreBadInputEverythingElseFailed) {
  EXPECT_EQ(ExitStatusOf(UsageError("--x: bad")), exit_code::kBadInput);
  EXPECT_EQ(ExitStatusOf(scenario::ScenarioError("timing.duration", "must be finite")), exit_code::kBadInput);
  EXPECT_EQ(ExitStatusOf(std::runtime_error("solver failed")), exit_code::kFailed);
  EXPECT_EQ(ExitStatusOf(std::invalid_argument("internal")), exit_code::kFailed);
}

}  // namespace
}  // namespace fdir::runtime
