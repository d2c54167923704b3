// The one error type of fmp and the one diagnostic format.
//
// Library code throws fmp::Error with the exit code it maps to, the file it concerns (may be
// empty) and a message: lower-case, no trailing period, naming the offending value. The tool layer
// (common/cli.h) catches it and prints `tool: error: file: message` on stderr; stdout stays empty.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

#include "common/exit_codes.h"

namespace fmp {

class Error : public std::runtime_error {
 public:
  Error(ExitCode code, std::string file, const std::string& message)
      : std::runtime_error(message), code_(code), file_(std::move(file)) {}
  ExitCode code() const { return code_; }
  const std::string& file() const { return file_; }

 private:
  ExitCode code_;
  std::string file_;
};

// Formats `tool: severity: file: message` (the file part omitted when empty).
std::string FormatDiagnostic(const std::string& tool, const std::string& severity, const std::string& file,
                             const std::string& message);

// Prints a warning on stderr in the diagnostic format.
void Warn(const std::string& tool, const std::string& file, const std::string& message);

// Name of the running tool, set once by the tool layer; used by Warn calls deep in the library.
void SetToolName(const std::string& name);
const std::string& ToolName();

// Formats a double for messages: shortest representation that reads back exactly.
std::string Num(double value);

}  // namespace fmp
