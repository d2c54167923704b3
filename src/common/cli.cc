#include "common/cli.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "fmp_version.h"

namespace fmp {

void UsageError(const std::string& message) { throw Error(ExitCode::kUsage, "", message); }

bool Args::Has(const std::string& name) const { return values_.count(name) > 0; }

std::string Args::Get(const std::string& name) const {
  auto it = values_.find(name);
  if (it != values_.end()) return it->second;
  for (const OptionSpec& o : spec_->options)
    if (o.long_name == name) return o.default_value;
  return "";
}

double Args::GetDouble(const std::string& name) const {
  std::string text = Get(name);
  char* end = nullptr;
  errno = 0;
  double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(value))
    UsageError("option --" + name + " expects a finite number, got '" + text + "'");
  return value;
}

long GetIntImpl(const std::string& name, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE)
    UsageError("option --" + name + " expects an integer, got '" + text + "'");
  return value;
}

long Args::GetInt(const std::string& name) const { return GetIntImpl(name, Get(name)); }

std::vector<std::pair<std::string, std::string>> Args::Effective() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const OptionSpec& o : spec_->options) {
    if (o.value_name.empty()) {
      if (Has(o.long_name)) out.emplace_back(o.long_name, "true");
    } else if (Has(o.long_name) || !o.default_value.empty()) {
      out.emplace_back(o.long_name, Get(o.long_name));
    }
  }
  return out;
}

namespace {

std::vector<OptionSpec> StandardOptions(const ToolSpec& spec) {
  std::vector<OptionSpec> std_opts = {
      {"help", 'h', "", "print this help and exit", ""},
      {"version", 0, "", "print the version and exit", ""},
      {"verbose", 'v', "", "print more about what is done, on stderr", ""},
      {"quiet", 0, "", "print nothing but errors and warnings", ""},
      {"list-inputs", 0, "", "print the input files one per line and exit", ""},
  };
  if (spec.has_output)
    std_opts.push_back({"output", 'o', "FILE", "write the result to FILE ('-': stdout)", "-"});
  return std_opts;
}

void PrintHelp(const ToolSpec& spec) {
  std::ostringstream out;
  out << "usage: " << spec.name << " " << spec.usage << "\n\n" << spec.summary << "\n";
  if (!spec.description.empty()) out << "\n" << spec.description << "\n";
  auto print = [&](const std::vector<OptionSpec>& opts) {
    for (const OptionSpec& o : opts) {
      std::string left = "  ";
      left += o.short_name ? std::string("-") + o.short_name + ", " : "    ";
      left += "--" + o.long_name;
      if (!o.value_name.empty()) left += " " + o.value_name;
      out << left;
      if (left.size() < 28) out << std::string(28 - left.size(), ' ');
      else out << "\n" << std::string(28, ' ');
      out << o.help;
      if (!o.default_value.empty() && o.long_name != "output")
        out << " (default " << o.default_value << ")";
      out << "\n";
    }
  };
  if (!spec.options.empty()) {
    out << "\noptions:\n";
    print(spec.options);
  }
  out << "\nstandard options:\n";
  print(StandardOptions(spec));
  out << "\nexit codes: 0 ok, 1 usage, 2 invalid data, 3 i/o error, 4 wrong artefact kind or\n"
         "version, 5 lineage mismatch, 6 no plan exists, 7 internal error (see README.md)\n";
  std::cout << out.str();
}

}  // namespace

int RunTool(const ToolSpec& spec, int argc, char** argv,
            const std::function<int(const Args&)>& body) {
  SetToolName(spec.name);
  try {
    Args args;
    args.spec_ = &spec;
    std::vector<OptionSpec> all = StandardOptions(spec);
    all.insert(all.end(), spec.options.begin(), spec.options.end());
    auto find_long = [&](const std::string& n) -> const OptionSpec* {
      for (const OptionSpec& o : all)
        if (o.long_name == n) return &o;
      return nullptr;
    };
    auto find_short = [&](char c) -> const OptionSpec* {
      for (const OptionSpec& o : all)
        if (o.short_name == c) return &o;
      return nullptr;
    };
    bool only_positional = false;
    for (int i = 1; i < argc; ++i) {
      std::string a = argv[i];
      if (only_positional || a == "-" || a.empty() || a[0] != '-') {
        args.positional_.push_back(a);
        continue;
      }
      if (a == "--") {
        only_positional = true;
        continue;
      }
      const OptionSpec* o = nullptr;
      std::string value;
      bool has_inline_value = false;
      if (a.rfind("--", 0) == 0) {
        std::string name = a.substr(2);
        size_t eq = name.find('=');
        if (eq != std::string::npos) {
          value = name.substr(eq + 1);
          name = name.substr(0, eq);
          has_inline_value = true;
        }
        o = find_long(name);
        if (!o) UsageError("unknown option '" + a + "' (see --help)");
      } else {
        o = a.size() == 2 ? find_short(a[1]) : nullptr;
        if (!o) UsageError("unknown option '" + a + "' (see --help)");
      }
      if (o->value_name.empty()) {
        if (has_inline_value) UsageError("option --" + o->long_name + " takes no value");
        value = "true";
      } else if (!has_inline_value) {
        if (i + 1 >= argc) UsageError("option --" + o->long_name + " needs a value " + o->value_name);
        value = argv[++i];
      }
      if (o->long_name == "help") {
        PrintHelp(spec);
        return 0;
      }
      if (o->long_name == "version") {
        std::cout << spec.name << " (fmp) " << FMP_VERSION_STRING << "\n";
        return 0;
      }
      if (o->long_name == "verbose") args.verbose_ = true;
      else if (o->long_name == "quiet") args.quiet_ = true;
      else if (o->long_name == "output") args.output_ = value;
      else args.values_[o->long_name] = value;
    }
    int n = static_cast<int>(args.positional_.size());
    if (n < spec.min_positional)
      UsageError("missing argument: expected " + spec.usage + " (see --help)");
    if (spec.max_positional >= 0 && n > spec.max_positional)
      UsageError("unexpected argument '" + args.positional_[spec.max_positional] + "'");
    if (args.values_.count("list-inputs")) {
      std::vector<std::string> inputs =
          spec.inputs_of ? spec.inputs_of(args.positional_) : args.positional_;
      for (const std::string& p : inputs) std::cout << p << "\n";
      return 0;
    }
    if (args.output_.empty()) UsageError("option --output needs a file name ('-' for stdout)");
    return body(args);
  } catch (const Error& e) {
    std::cout.flush();
    std::cerr << FormatDiagnostic(spec.name, "error", e.file(), e.what()) << "\n";
    return ToInt(e.code());
  } catch (const std::exception& e) {
    std::cerr << FormatDiagnostic(spec.name, "error", "",
                                  std::string("internal error: ") + e.what())
              << "\n";
    return ToInt(ExitCode::kInternal);
  }
}

}  // namespace fmp
