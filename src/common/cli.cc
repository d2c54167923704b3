#include "common/cli.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <sstream>

#include "common/temp_file.h"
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

long GetIntImpl(const std::string& name, const std::string& text, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0])) || *end != '\0')
    UsageError("option --" + name + " expects an integer, got '" + text + "'");
  if (errno == ERANGE || value < lo || value > hi)
    UsageError("option --" + name + " expects an integer from " + std::to_string(lo) + " to " + std::to_string(hi) +
               ", got '" + text + "'");
  return value;
}

long Args::GetInt(const std::string& name, long lo, long hi) const { return GetIntImpl(name, Get(name), lo, hi); }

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
      {"quiet", 0, "", "print nothing but errors, warnings and the answer asked for (a report or query on stdout)", ""},
      {"list-inputs", 0, "", "print the input files one per line and exit", ""},
  };
  if (spec.has_output) std_opts.push_back({"output", 'o', "FILE", "write the result to FILE ('-': stdout)", "-"});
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
      if (left.size() < 28)
        out << std::string(28 - left.size(), ' ');
      else
        out << "\n" << std::string(28, ' ');
      out << o.help;
      if (!o.default_value.empty() && o.long_name != "output") out << " (default " << o.default_value << ")";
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
         "version, 5 lineage mismatch, 6 no plan exists, 7 internal error, 8 damaged artefact\n"
         "(see README.md)\n";
  std::cout << out.str();
}

std::vector<std::string> InputsOf(const ToolSpec& spec, const std::vector<std::string>& positional) {
  return spec.inputs_of ? spec.inputs_of(positional) : positional;
}

// stdin can be read once: refuses '-' for two inputs.
void CheckStdinOnce(const std::vector<std::string>& inputs) {
  int dashes = 0;
  for (const std::string& p : inputs) dashes += p == "-";
  if (dashes > 1)
    UsageError("'-' (stdin) is given for " + std::to_string(dashes) + " inputs; stdin can be read for one only");
}

// Refuses an output that is one of the inputs (the same file by device and inode, so also
// through a link): writing it would destroy the input.
void CheckOutputIsNoInput(const std::string& output, const std::vector<std::string>& inputs) {
  struct stat out;
  if (output == "-" || ::stat(output.c_str(), &out) != 0 || !S_ISREG(out.st_mode)) return;
  for (const std::string& p : inputs) {
    struct stat in;
    if (p != "-" && ::stat(p.c_str(), &in) == 0 && in.st_dev == out.st_dev && in.st_ino == out.st_ino)
      UsageError("output " + output + " is the input " + p + " (the same file); write the output elsewhere");
  }
}

// Flushes stdout and checks that everything written to it arrived (a full disk, /dev/full, a
// closed pipe): kIoError otherwise. The descriptor stays open (a duplicate is closed, which
// reports a deferred write error as close(stdout) would).
void CheckStdout() {
  std::cout.flush();
  bool ok = static_cast<bool>(std::cout) && std::fflush(stdout) == 0 && !std::ferror(stdout);
  int err = errno;
  if (ok) {
    int fd = ::dup(STDOUT_FILENO);
    if (fd >= 0 && ::close(fd) != 0) ok = false, err = errno;
  }
  if (!ok) throw Error(ExitCode::kIoError, "<stdout>", std::string("write failed: ") + std::strerror(err));
}

// The files an internal error concerns: the inputs of the run (an internal error names the
// stage, which is the tool, and what it was working on).
std::string InputsText(const std::vector<std::string>& inputs) {
  std::string text;
  for (const std::string& p : inputs) text += (text.empty() ? "" : ", ") + p;
  return text;
}

// The command line, parsed: what it asks for (help or the version are printed and done), the
// positional arguments and the options' values.
struct CommandLine {
  enum class Ask { kRun, kHelp, kVersion } ask = Ask::kRun;
  std::vector<std::string> positional;
  std::map<std::string, std::string> values;
  std::string output = "-";
  bool output_given = false;
  bool verbose = false, quiet = false;
};

// One option argument argv[*i] ('-x', '--name', '--name=value'): its spec and value (the next
// argument for an option that takes one; *i moves past it).
const OptionSpec& ParseOption(const std::vector<OptionSpec>& all, int argc, char** argv, int* i, std::string* value) {
  const std::string a = argv[*i];
  const OptionSpec* o = nullptr;
  bool has_inline_value = false;
  if (a.rfind("--", 0) == 0) {
    std::string name = a.substr(2);
    const size_t eq = name.find('=');
    if (eq != std::string::npos) {
      *value = name.substr(eq + 1);
      name = name.substr(0, eq);
      has_inline_value = true;
    }
    for (const OptionSpec& c : all)
      if (!o && c.long_name == name) o = &c;
  } else if (a.size() == 2) {  // no bundling: "-fn" is no option
    for (const OptionSpec& c : all)
      if (!o && c.short_name == a[1]) o = &c;
  }
  if (!o) UsageError("unknown option '" + a + "' (see --help)");
  if (o->value_name.empty()) {
    if (has_inline_value) UsageError("option --" + o->long_name + " takes no value");
    *value = "true";
  } else if (!has_inline_value) {
    if (*i + 1 >= argc) UsageError("option --" + o->long_name + " needs a value " + o->value_name);
    *value = argv[++*i];
  }
  return *o;
}

// Parses argv in order: '-', '' and everything after '--' are positional arguments; --help and
// --version stop the parsing (what follows them is not looked at).
CommandLine ParseArguments(const ToolSpec& spec, int argc, char** argv) {
  std::vector<OptionSpec> all = StandardOptions(spec);
  all.insert(all.end(), spec.options.begin(), spec.options.end());
  CommandLine cl;
  bool only_positional = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (only_positional || a == "-" || a.empty() || a[0] != '-') {
      cl.positional.push_back(a);
      continue;
    }
    if (a == "--") {
      only_positional = true;
      continue;
    }
    std::string value;
    const OptionSpec& o = ParseOption(all, argc, argv, &i, &value);
    if (o.long_name == "help" || o.long_name == "version") {
      cl.ask = o.long_name == "help" ? CommandLine::Ask::kHelp : CommandLine::Ask::kVersion;
      return cl;
    }
    if (o.long_name == "verbose")
      cl.verbose = true;
    else if (o.long_name == "quiet")
      cl.quiet = true;
    else if (o.long_name == "output")
      cl.output = value, cl.output_given = true;
    else
      cl.values[o.long_name] = value;
  }
  return cl;
}

// The number of positional arguments against the spec.
void CheckArgumentCount(const ToolSpec& spec, const std::vector<std::string>& positional) {
  const int n = static_cast<int>(positional.size());
  if (n < spec.min_positional) UsageError("missing argument: expected " + spec.usage + " (see --help)");
  if (spec.max_positional >= 0 && n > spec.max_positional)
    UsageError("unexpected argument '" + positional[spec.max_positional] + "'");
}

}  // namespace

int RunTool(const ToolSpec& spec, int argc, char** argv, const std::function<int(const Args&)>& body) {
  SetToolName(spec.name);
  InstallSignalCleanup();
  std::vector<std::string> inputs;  // known once the arguments are parsed
  auto finish = [](int code) {
    CheckStdout();
    return code;
  };
  try {
    CommandLine cl = ParseArguments(spec, argc, argv);
    if (cl.ask == CommandLine::Ask::kHelp) {
      PrintHelp(spec);
      return finish(0);
    }
    if (cl.ask == CommandLine::Ask::kVersion) {
      std::cout << spec.name << " (fmp) " << FMP_VERSION_STRING << "\n";
      return finish(0);
    }
    CheckArgumentCount(spec, cl.positional);
    Args args;
    args.spec_ = &spec;
    args.positional_ = std::move(cl.positional);
    args.values_ = std::move(cl.values);
    args.output_ = cl.output;
    args.output_given_ = cl.output_given;
    args.verbose_ = cl.verbose;
    args.quiet_ = cl.quiet;
    inputs = InputsOf(spec, args.positional_);
    if (args.values_.count("list-inputs")) {
      for (const std::string& p : inputs) std::cout << p << "\n";
      return finish(0);
    }
    if (args.output_.empty()) UsageError("option --output needs a file name ('-' for stdout)");
    CheckStdinOnce(inputs);
    if (spec.has_output) CheckOutputIsNoInput(args.output_, inputs);
    return finish(body(args));
  } catch (const Error& e) {
    std::cout.flush();
    // An internal error names the stage (the tool) and the inputs it was working on.
    std::string file = e.file().empty() && e.code() == ExitCode::kInternal ? InputsText(inputs) : e.file();
    std::cerr << FormatDiagnostic(spec.name, "error", file, e.what()) << "\n";
    return ToInt(e.code());
  } catch (const std::exception& e) {
    std::cerr << FormatDiagnostic(spec.name, "error", InputsText(inputs), std::string("internal error: ") + e.what())
              << "\n";
    return ToInt(ExitCode::kInternal);
  }
}

}  // namespace fmp
