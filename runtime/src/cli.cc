#include "fdir/runtime/cli.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>

#include "fdir/runtime/exit_codes.h"
#include "fdir/version.h"

namespace fdir::runtime {
namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// [sign] digits; the whole text.
bool IsDecimalInteger(const std::string& s) {
  size_t i = (!s.empty() && (s[0] == '+' || s[0] == '-')) ? 1 : 0;
  if (i == s.size()) return false;
  for (; i < s.size(); ++i)
    if (!IsDigit(s[i])) return false;
  return true;
}

// [sign] (digits [. digits*] | . digits) [(e|E) [sign] digits]; the whole text.
bool IsDecimalNumber(const std::string& s) {
  size_t i = (!s.empty() && (s[0] == '+' || s[0] == '-')) ? 1 : 0;
  size_t mantissa_digits = 0;
  while (i < s.size() && IsDigit(s[i])) ++i, ++mantissa_digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && IsDigit(s[i])) ++i, ++mantissa_digits;
  }
  if (mantissa_digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    size_t exponent_digits = 0;
    while (i < s.size() && IsDigit(s[i])) ++i, ++exponent_digits;
    if (exponent_digits == 0) return false;
  }
  return i == s.size();
}

// nan, inf, infinity in any case, with an optional sign (what std::strtod reads as non-finite).
bool IsNonFiniteWord(const std::string& s) {
  std::string w = (!s.empty() && (s[0] == '+' || s[0] == '-')) ? s.substr(1) : s;
  for (char& c : w) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return w == "nan" || w == "inf" || w == "infinity";
}

std::string Quoted(const std::string& text) { return "'" + text + "'"; }

}  // namespace

int ParseIntFlag(const std::string& flag, const std::string& text, int lo, int hi) {
  const std::string range = std::to_string(lo) + ".." + std::to_string(hi);
  if (!IsDecimalInteger(text))
    throw UsageError(flag + ": " + Quoted(text) + " is not an integer (decimal digits, in " + range + ")");
  errno = 0;
  const long long v = std::strtoll(text.c_str(), nullptr, 10);
  if (errno == ERANGE || v < lo || v > hi) throw UsageError(flag + ": " + text + " is outside " + range);
  return static_cast<int>(v);
}

double ParseNumberFlag(const std::string& flag, const std::string& text, NumberRule rule) {
  const bool word = rule == NumberRule::kUnchecked && IsNonFiniteWord(text);
  if (!word && !IsDecimalNumber(text)) throw UsageError(flag + ": " + Quoted(text) + " is not a number");
  errno = 0;
  const double v = std::strtod(text.c_str(), nullptr);
  if (rule == NumberRule::kUnchecked) return v;
  if (errno == ERANGE && !std::isfinite(v)) throw UsageError(flag + ": " + text + " is not a finite number");
  if (rule == NumberRule::kPositive && !(v > 0)) throw UsageError(flag + ": must be > 0, got " + text);
  if (rule == NumberRule::kNonNegative && !(v >= 0)) throw UsageError(flag + ": must be >= 0, got " + text);
  return v;
}

CLI::Option* AddIntFlag(CLI::App& app, const std::string& flag, int* out, int lo, int hi, const std::string& help) {
  return app.add_option_function<std::string>(
                flag, [flag, out, lo, hi](const std::string& text) { *out = ParseIntFlag(flag, text, lo, hi); }, help)
      ->type_name("INT");
}

CLI::Option* AddIntFlag(CLI::App& app, const std::string& flag, std::optional<int>* out, int lo, int hi,
                        const std::string& help) {
  return app.add_option_function<std::string>(
                flag, [flag, out, lo, hi](const std::string& text) { *out = ParseIntFlag(flag, text, lo, hi); }, help)
      ->type_name("INT");
}

CLI::Option* AddNumberFlag(CLI::App& app, const std::string& flag, double* out, NumberRule rule, const std::string& help) {
  return app.add_option_function<std::string>(
                flag, [flag, out, rule](const std::string& text) { *out = ParseNumberFlag(flag, text, rule); }, help)
      ->type_name("NUMBER");
}

CLI::Option* AddNumberFlag(CLI::App& app, const std::string& flag, std::optional<double>* out, NumberRule rule,
                           const std::string& help) {
  return app.add_option_function<std::string>(
                flag, [flag, out, rule](const std::string& text) { *out = ParseNumberFlag(flag, text, rule); }, help)
      ->type_name("NUMBER");
}

CLI::Option* AddTextFlag(CLI::App& app, const std::string& flag, std::string* out, const std::string& help) {
  return app.add_option_function<std::string>(
                flag,
                [flag, out](const std::string& text) {
                  if (text.empty()) throw UsageError(flag + ": empty value");
                  *out = text;
                },
                help)
      ->type_name("TEXT");
}

CLI::Option* AddChoiceFlag(CLI::App& app, const std::string& flag, std::string* out, const std::vector<std::string>& choices,
                           const std::string& help) {
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : "|") + c;
  return app.add_option_function<std::string>(
                flag,
                [flag, out, choices, list](const std::string& text) {
                  for (const auto& c : choices)
                    if (c == text) {
                      *out = text;
                      return;
                    }
                  throw UsageError(flag + ": " + Quoted(text) + " (expected " + list + ")");
                },
                help)
      ->type_name(list);
}

CLI::Option* AddSwitch(CLI::App& app, const std::string& flag, bool* out, const std::string& help) {
  return app.add_flag(flag, *out, help)->disable_flag_override();
}

std::string VersionLine(const std::string& name) { return name + " (fdir_team) " + kVersion; }

void ConfigureApp(CLI::App& app, const std::string& name, const std::string& footer) {
  app.name(name);
  app.set_help_flag("-h,--help", "Print this help and exit");
  app.set_version_flag("--version", VersionLine(name), "Print the version and exit");
  app.allow_extras(false);
  app.allow_windows_style_options(false);
  if (!footer.empty()) app.footer(footer);
}

std::optional<int> ParseCommandLine(CLI::App& app, const std::vector<std::string>& args, std::ostream& out,
                                    std::ostream& err) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes the vector in reverse
  try {
    app.parse(reversed);
    return std::nullopt;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) {  // --help, --version
      app.exit(e, out, err);
      return exit_code::kOk;
    }
    err << app.get_name() << ": " << e.what() << "\n(run " << app.get_name() << " --help for the usage)\n";
    return exit_code::kBadInput;
  } catch (const UsageError& e) {
    err << app.get_name() << ": " << e.what() << "\n(run " << app.get_name() << " --help for the usage)\n";
    return exit_code::kBadInput;
  }
}

std::optional<int> ParseCommandLine(CLI::App& app, int argc, const char* const* argv) {
  return ParseCommandLine(app, std::vector<std::string>(argv + (argc > 0 ? 1 : 0), argv + argc), std::cout, std::cerr);
}

}  // namespace fdir::runtime
