#include "common/error.h"

#include <cstdio>
#include <iostream>

namespace fmp {
namespace {
std::string& ToolNameStorage() {
  static std::string name = "fmp";
  return name;
}
}  // namespace

std::string FormatDiagnostic(const std::string& tool, const std::string& severity, const std::string& file,
                             const std::string& message) {
  std::string out = tool + ": " + severity + ": ";
  if (!file.empty()) out += file + ": ";
  out += message;
  return out;
}

void Warn(const std::string& tool, const std::string& file, const std::string& message) {
  std::cerr << FormatDiagnostic(tool, "warning", file, message) << "\n";
}

void SetToolName(const std::string& name) { ToolNameStorage() = name; }
const std::string& ToolName() { return ToolNameStorage(); }

std::string Num(double value) {
  char buf[64];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  return buf;
}

}  // namespace fmp
