// The tool layer (common/cli.h): RunTool's parsing of the standard and tool options, and its
// mapping of errors to diagnostics and exit codes.
#include "common/cli.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "fmp_version.h"

namespace fmp {
namespace {

ToolSpec DemoSpec() {
  ToolSpec spec;
  spec.name = "demo";
  spec.summary = "A tool for the tests.";
  spec.usage = "[options] IN";
  spec.min_positional = 1;
  spec.max_positional = 1;
  spec.has_output = true;
  spec.options = {
      {"scale", 0, "X", "a number", "1.5"},
      {"count", 'n', "N", "an integer", ""},
      {"fast", 'f', "", "a flag", ""},
  };
  return spec;
}

struct ToolRun {
  int code = -1;
  std::string out, err;
  bool body_ran = false;
  Args args;  // a copy of what the body saw
};

ToolRun RunDemo(
    const ToolSpec& spec, std::vector<std::string> argv,
    const std::function<int(const Args&)>& body = [](const Args&) { return 0; }) {
  argv.insert(argv.begin(), "demo");
  std::vector<char*> raw;
  for (std::string& a : argv) raw.push_back(a.data());
  raw.push_back(nullptr);
  ToolRun r;
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  r.code = RunTool(spec, static_cast<int>(argv.size()), raw.data(), [&](const Args& args) {
    r.body_ran = true;
    r.args = args;
    return body(args);
  });
  r.out = testing::internal::GetCapturedStdout();
  r.err = testing::internal::GetCapturedStderr();
  return r;
}

// Args keeps a pointer to its ToolSpec (for the defaults), so the spec outlives the run.
ToolRun RunDemo(std::vector<std::string> argv) {
  static const ToolSpec spec = DemoSpec();
  return RunDemo(spec, std::move(argv));
}

TEST(RunToolTest, Help) {
  for (const char* flag : {"--help", "-h"}) {
    ToolRun r = RunDemo({flag});
    EXPECT_EQ(r.code, 0);
    EXPECT_FALSE(r.body_ran);
    EXPECT_EQ(r.out.rfind("usage: demo [options] IN\n\nA tool for the tests.\n", 0), 0u) << r.out;
    EXPECT_NE(r.out.find("--scale X"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("(default 1.5)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("-o, --output FILE"), std::string::npos) << r.out;
    EXPECT_EQ(r.err, "");
  }
}

TEST(RunToolTest, HelpWinsOverAMissingArgument) {
  // No IN given: --help is handled while the options are read, before the count is checked.
  ToolRun r = RunDemo({"--help"});
  EXPECT_EQ(r.code, 0);
}

TEST(RunToolTest, Version) {
  ToolRun r = RunDemo({"--version"});
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, std::string("demo (fmp) ") + FMP_VERSION_STRING + "\n");
  EXPECT_EQ(r.err, "");
}

TEST(RunToolTest, UsageErrors) {
  struct Case {
    std::vector<std::string> argv;
    std::string err;
  };
  const std::vector<Case> cases = {
      {{"in", "--nope"}, "demo: error: unknown option '--nope' (see --help)\n"},
      {{"in", "-x"}, "demo: error: unknown option '-x' (see --help)\n"},
      {{"in", "-fn"}, "demo: error: unknown option '-fn' (see --help)\n"},  // no bundling
      {{}, "demo: error: missing argument: expected [options] IN (see --help)\n"},
      {{"a", "b"}, "demo: error: unexpected argument 'b'\n"},
      {{"in", "--scale"}, "demo: error: option --scale needs a value X\n"},
      {{"in", "--fast=yes"}, "demo: error: option --fast takes no value\n"},
      {{"in", "-o", ""}, "demo: error: option --output needs a file name ('-' for stdout)\n"},
  };
  for (const Case& c : cases) {
    ToolRun r = RunDemo(c.argv);
    EXPECT_EQ(r.code, 1) << c.err;
    EXPECT_EQ(r.err, c.err);
    EXPECT_EQ(r.out, "");
    EXPECT_FALSE(r.body_ran) << c.err;
  }
}

TEST(RunToolTest, OptionValues) {
  ToolRun r = RunDemo({"--scale", "2.5", "-n", "7", "-f", "-o", "out.pb", "-v", "in"});
  ASSERT_TRUE(r.body_ran);
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.args.positional(), std::vector<std::string>{"in"});
  EXPECT_DOUBLE_EQ(r.args.GetDouble("scale"), 2.5);
  EXPECT_EQ(r.args.GetInt("count"), 7);
  EXPECT_TRUE(r.args.Has("fast"));
  EXPECT_EQ(r.args.output(), "out.pb");
  EXPECT_TRUE(r.args.verbose());
  EXPECT_FALSE(r.args.quiet());
}

TEST(RunToolTest, InlineValuesAndDefaults) {
  ToolRun r = RunDemo({"in", "--count=3", "--output=-", "--quiet"});
  ASSERT_TRUE(r.body_ran);
  EXPECT_FALSE(r.args.Has("scale"));
  EXPECT_EQ(r.args.Get("scale"), "1.5");  // the default
  EXPECT_DOUBLE_EQ(r.args.GetDouble("scale"), 1.5);
  EXPECT_EQ(r.args.GetInt("count"), 3);
  EXPECT_FALSE(r.args.Has("fast"));
  EXPECT_EQ(r.args.output(), "-");
  EXPECT_TRUE(r.args.quiet());
  // Effective options: those with a value or a default, and the flags that are set.
  using Pairs = std::vector<std::pair<std::string, std::string>>;
  EXPECT_EQ(r.args.Effective(), (Pairs{{"scale", "1.5"}, {"count", "3"}}));
}

TEST(RunToolTest, DashIsAPositionalAndDoubleDashEndsOptions) {
  ToolRun stdin_run = RunDemo({"-"});
  ASSERT_TRUE(stdin_run.body_ran);
  EXPECT_EQ(stdin_run.args.positional(), std::vector<std::string>{"-"});
  ToolRun r = RunDemo({"--", "-f"});
  ASSERT_TRUE(r.body_ran);
  EXPECT_EQ(r.args.positional(), std::vector<std::string>{"-f"});
  EXPECT_FALSE(r.args.Has("fast"));
}

TEST(RunToolTest, BadNumbersInTheBodyAreUsageErrors) {
  auto body = [](const Args& args) {
    args.GetDouble("scale");
    return 0;
  };
  ToolRun r = RunDemo(DemoSpec(), {"in", "--scale", "2.5mm"}, body);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "demo: error: option --scale expects a finite number, got '2.5mm'\n");
  auto int_body = [](const Args& args) {
    args.GetInt("count");
    return 0;
  };
  r = RunDemo(DemoSpec(), {"in", "-n", "1.5"}, int_body);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "demo: error: option --count expects an integer, got '1.5'\n");
}

TEST(RunToolTest, ListInputs) {
  ToolRun r = RunDemo({"in.txtpb", "--list-inputs"});
  EXPECT_EQ(r.code, 0);
  EXPECT_FALSE(r.body_ran);
  EXPECT_EQ(r.out, "in.txtpb\n");
  // A tool whose first positional is a command lists only the files.
  ToolSpec spec = DemoSpec();
  spec.min_positional = 2;
  spec.max_positional = -1;
  spec.inputs_of = [](const std::vector<std::string>& pos) {
    return std::vector<std::string>(pos.begin() + 1, pos.end());
  };
  r = RunDemo(spec, {"dump", "a.pb", "b.pb", "--list-inputs"});
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, "a.pb\nb.pb\n");
  // The argument count is still checked.
  r = RunDemo(spec, {"dump", "--list-inputs"});
  EXPECT_EQ(r.code, 1);
}

TEST(RunToolTest, ErrorsFromTheBody) {
  ToolRun r = RunDemo(DemoSpec(), {"in"}, [](const Args&) -> int {
    throw Error(ExitCode::kDataError, "in.txtpb", "field 'x' is nan; numbers must be finite");
  });
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "demo: error: in.txtpb: field 'x' is nan; numbers must be finite\n");
  r = RunDemo(DemoSpec(), {"in"},
              [](const Args&) -> int { throw Error(ExitCode::kLineageMismatch, "", "no file named"); });
  EXPECT_EQ(r.code, 5);
  EXPECT_EQ(r.err, "demo: error: no file named\n");
  r = RunDemo(DemoSpec(), {"in"}, [](const Args&) -> int { throw std::logic_error("boom"); });
  EXPECT_EQ(r.code, 7);
  // An internal error names the inputs of the run (the tool is the stage).
  EXPECT_EQ(r.err, "demo: error: in: internal error: boom\n");
  // The body's own exit code passes through.
  r = RunDemo(DemoSpec(), {"in"}, [](const Args&) { return 6; });
  EXPECT_EQ(r.code, 6);
  EXPECT_EQ(r.err, "");
}

TEST(RunToolTest, SetsTheToolNameForWarnings) {
  RunDemo({"in"});
  EXPECT_EQ(ToolName(), "demo");
  testing::internal::CaptureStderr();
  Warn(ToolName(), "f.txtpb", "something odd");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "demo: warning: f.txtpb: something odd\n");
}

TEST(NumTest, ShortestExactText) {
  EXPECT_EQ(Num(5), "5");
  EXPECT_EQ(Num(-0.1), "-0.1");
  EXPECT_EQ(Num(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(Num(1e-7), "1e-07");
}

}  // namespace
}  // namespace fmp
