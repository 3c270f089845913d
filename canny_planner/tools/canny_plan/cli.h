#pragma once
/// \file
/// \brief Small shared pieces of the canny_plan command line: flag parsing
/// (`--flag value` and `--flag=value`, negative values allowed), joint-value
/// lists, JSON output, and the subcommand registry. Each subcommand lives in
/// its own cmd_<name>.cpp and registers itself.

#include <functional>
#include <map>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace canny::cli {

/// Thrown for bad command lines; main() prints it as {"error": ...} and exits 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Args {
public:
  /// \param[in] argv the arguments after the subcommand name.
  /// \param[in] booleanFlags flags that take no value (e.g. "joint-linear").
  Args(const std::vector<std::string>& argv, const std::vector<std::string>& booleanFlags);

  bool has(const std::string& flag) const;
  /// The flag's value; throws UsageError naming the flag when it is missing.
  std::string required(const std::string& flag) const;
  std::optional<std::string> optional(const std::string& flag) const;
  /// Comma-separated doubles ("-1.2,0.4"); throws UsageError naming the flag and
  /// the bad entry when a value does not parse or is not finite.
  std::vector<double> doubles(const std::string& flag) const;
  std::optional<std::vector<double>> optionalDoubles(const std::string& flag) const;
  double number(const std::string& flag, double fallback) const;
  /// Throws UsageError for any flag not in `known`.
  void allowOnly(const std::vector<std::string>& known) const;

private:
  std::map<std::string, std::string> values_;
};

std::vector<double> parseDoubleList(const std::string& text, const std::string& what);

/// JSON string literal with escapes.
std::string jsonString(const std::string& s);
/// A finite double with round-trip precision, or null for NaN/inf.
std::string jsonNumber(double v);
std::string jsonArray(const std::vector<double>& v);

using CommandFn = std::function<int(const Args& args, std::ostream& out)>;
struct Command {
  std::string usage;                 ///< one line, shown by `canny_plan help`
  std::vector<std::string> booleanFlags;
  CommandFn run;
};

/// Registers a subcommand at static-initialization time; returns true.
bool registerCommand(const std::string& name, Command command);
const std::map<std::string, Command>& commands();

} // namespace canny::cli
