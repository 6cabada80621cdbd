// The command line of every fdir-team binary, on CLI11: one set of conventions and one strict
// reading of numbers.
//
// Conventions (ConfigureApp): long flags only, "--flag value" or "--flag=value"; --help prints the
// usage and exits 0; --version prints "<name> (fdir_team) <version>" and exits 0; an unknown flag,
// an abbreviation, a repeated single-value flag or an extra argument is refused with exit 2
// (exit_code::kBadInput) and a message naming it.
//
// Numbers (ParseIntFlag, ParseNumberFlag) are read strictly: CLI11's own conversion reads "0x10"
// as 16, "010" as 8 and "1e3" as an integer, and std::stod skips leading blanks; here an integer is
// an optional sign and decimal digits, a number is decimal with an optional exponent, and nothing
// else (no blanks, no trailing text, not empty). Every error is a UsageError naming the flag and
// the text given.
#pragma once

#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace fdir::runtime {

/// A command-line problem (bad input: exit_code::kBadInput); what() names the flag and the value.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Vehicle ids are 0..kMaxVehicleId (the scenario loader's range; one bit each in the messages' 64-bit masks).
inline constexpr int kMaxVehicleId = 63;

/// The decimal integer `text` of `flag` (e.g. "--domain"), within [lo, hi]. @throws UsageError.
int ParseIntFlag(const std::string& flag, const std::string& text, int lo, int hi);

/// What a number flag accepts besides the syntax.
enum class NumberRule {
  kFinite,       ///< any finite number
  kPositive,     ///< finite and > 0 (durations, warp factors, timeouts)
  kNonNegative,  ///< finite and >= 0
  kUnchecked,    ///< also nan and inf: the receiver judges the value and answers with its reason
};

/// The decimal number `text` of `flag` under `rule`. @throws UsageError.
double ParseNumberFlag(const std::string& flag, const std::string& text, NumberRule rule);

/// Adds an integer flag in [lo, hi] stored in *out. The returned option can be marked required().
CLI::Option* AddIntFlag(CLI::App& app, const std::string& flag, int* out, int lo, int hi, const std::string& help);
CLI::Option* AddIntFlag(CLI::App& app, const std::string& flag, std::optional<int>* out, int lo, int hi,
                        const std::string& help);
/// Adds a number flag stored in *out.
CLI::Option* AddNumberFlag(CLI::App& app, const std::string& flag, double* out, NumberRule rule, const std::string& help);
CLI::Option* AddNumberFlag(CLI::App& app, const std::string& flag, std::optional<double>* out, NumberRule rule,
                           const std::string& help);
/// Adds a text flag stored in *out; an empty text is refused.
CLI::Option* AddTextFlag(CLI::App& app, const std::string& flag, std::string* out, const std::string& help);
/// Adds a flag that takes one of `choices`, stored in *out.
CLI::Option* AddChoiceFlag(CLI::App& app, const std::string& flag, std::string* out, const std::vector<std::string>& choices,
                           const std::string& help);

/// Adds a flag without a value ("--json"), setting *out; "--json=VALUE" is refused.
CLI::Option* AddSwitch(CLI::App& app, const std::string& flag, bool* out, const std::string& help);

/// "<name> (fdir_team) <version>", the --version line of every binary and launch script.
std::string VersionLine(const std::string& name);

/// Applies the conventions above to `app` (its name is the binary's name) and adds --version.
/// `footer` (e.g. the exit statuses) ends the --help text.
void ConfigureApp(CLI::App& app, const std::string& name, const std::string& footer = "");

/// Parses `args` (without the program name). Returns nullopt to go on, or the exit status to stop
/// with: kOk after --help or --version (printed on `out`), kBadInput after a parse error or a
/// UsageError (printed on `err` as "<name>: <problem>" with a pointer to --help).
std::optional<int> ParseCommandLine(CLI::App& app, const std::vector<std::string>& args, std::ostream& out,
                                    std::ostream& err);
/// The same on argv, printing on std::cout / std::cerr.
std::optional<int> ParseCommandLine(CLI::App& app, int argc, const char* const* argv);

}  // namespace fdir::runtime
