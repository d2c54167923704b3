// The shared tool layer: every fmp executable is a thin main over RunTool().
//
// Standard options on every tool: -h/--help, --version, -o/--output FILE ('-' is stdout),
// -v/--verbose, --quiet, --list-inputs (prints the input files one per line, for Makefiles).
// An input path '-' is stdin (for one input at most). Errors are printed by RunTool as
// `tool: error: file: message` on stderr with the exit code of common/exit_codes.h; stdout stays
// empty. RunTool also refuses an output that is one of the inputs (same device and inode), checks
// that everything written to stdout arrived (exit 3 otherwise, also for --help), and removes the
// temporary file of an interrupted write on SIGINT/SIGTERM/SIGHUP (common/temp_file.h).
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "common/error.h"

namespace fmp {

struct OptionSpec {
  std::string long_name;   // without dashes, e.g. "phi-deg"
  char short_name = 0;     // 0: none
  std::string value_name;  // empty: a flag without value
  std::string help;
  std::string default_value;  // shown in --help and returned by Get() when absent
};

struct ToolSpec {
  std::string name;         // e.g. "task-check"
  std::string summary;      // one line
  std::string usage;        // e.g. "[options] TASK"
  std::string description;  // free text after the usage, may be empty
  int min_positional = 0;
  int max_positional = 0;           // -1: unbounded
  bool has_output = false;          // whether -o/--output applies
  std::vector<OptionSpec> options;  // tool-specific options
  // Which positional arguments are input files (for --list-inputs). Default: all of them.
  std::function<std::vector<std::string>(const std::vector<std::string>&)> inputs_of;
};

class Args {
 public:
  const std::vector<std::string>& positional() const { return positional_; }
  const std::string& output() const { return output_; }
  // Whether -o/--output was given (output() is "-" both when it was given as '-' and when absent).
  bool output_given() const { return output_given_; }
  bool verbose() const { return verbose_; }
  bool quiet() const { return quiet_; }
  bool Has(const std::string& name) const;
  std::string Get(const std::string& name) const;
  double GetDouble(const std::string& name) const;  // throws a usage Error if not a number
  // Throws a usage Error if not an integer in [lo, hi] (by default the range of int, so that a
  // value never wraps when a tool stores it in an int: --per-cell 4294967297 is refused).
  long GetInt(const std::string& name, long lo = -2147483647L - 1, long hi = 2147483647L) const;
  // Effective options (after defaults), for the artefact header.
  std::vector<std::pair<std::string, std::string>> Effective() const;

 private:
  friend int RunTool(const ToolSpec&, int, char**, const std::function<int(const Args&)>&);
  const ToolSpec* spec_ = nullptr;
  std::vector<std::string> positional_;
  std::map<std::string, std::string> values_;
  std::string output_ = "-";
  bool output_given_ = false;
  bool verbose_ = false;
  bool quiet_ = false;
};

// Parses argv against spec, handles the standard options, runs body and maps fmp::Error (and any
// other exception, as an internal error) to a diagnostic and exit code.
int RunTool(const ToolSpec& spec, int argc, char** argv, const std::function<int(const Args&)>& body);

// Throws a usage error (exit code 1).
[[noreturn]] void UsageError(const std::string& message);

}  // namespace fmp
