// render: SVG pictures of fmp artefacts, one subcommand per kind of picture.
//   render slice CSPACE --phi-deg D -o FILE.svg    one C-space slice at orientation D
//   render slices CSPACE [--count N] -o FILE.svg   a grid of N slices over the phi range
//   render plan PLAN -o FILE.svg                   a plan's path over its task
//   render commands COMMANDS -o FILE.svg           cmd-gen's motions: arcs, TCC domains, v_f
//   render graph CSPACE GRAPH --phi-deg D -o FILE.svg  the Cf-graph over the slice at D
//   render config CSPACE --config X,Y,PHI_DEG --velocity VX,VY,WZ_DEG_S -o FILE.svg  one evaluation
//   render execution TRACE [--trial K] -o FILE.svg  a kept trial of execute, animated
//   render trials TRACE [--around goal|task] -o FILE.svg  the final positions of all trials
// A subcommand is one entry of Commands() below: its name, its inputs, the options that apply to
// it and the function that draws (in src/render/). Adding a picture (`render plan`, `render
// graph`) is adding an entry; the usage line, --help, the argument count and the check that an
// option applies to the command follow from the table.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "command_line.h"
#include "common/cli.h"
#include "cspace/query.h"
#include "io/artefact.h"
#include "io/validate.h"
#include "render/commands.h"
#include "render/config.h"
#include "render/execution.h"
#include "render/graph_view.h"
#include "render/plan.h"
#include "render/slice.h"

namespace {

struct Command {
  std::string name;
  std::string args;                           // for messages, e.g. "CSPACE"
  int inputs;                                 // positional arguments after the command name
  std::set<std::string> options;              // the tool options that apply to it
  std::string help;                           // lines for --help
  std::string (*run)(const fmp::Args& args);  // returns the SVG document
};

// Reads a cspace artefact and rebuilds its contact model.
struct LoadedCSpace {
  explicit LoadedCSpace(const std::string& path) : path(path) {
    digest = fmp::io::ReadArtefact(path, fmp::v1::ARTEFACT_KIND_CSPACE, &cspace);
    index = std::make_unique<fmp::cspace::CSpaceIndex>(cspace, path);
  }
  std::string path;
  fmp::v1::CSpace cspace;
  std::string digest;  // its payload digest, for lineage checks
  std::unique_ptr<fmp::cspace::CSpaceIndex> index;
};

void Verbose(const fmp::Args& args, const std::string& text) {
  if (args.verbose() && !args.quiet()) std::cerr << "render: " << text << "\n";
}

std::string Summary(const fmp::render::SliceSummary& s) {
  return "slab " + std::to_string(s.slab) + ": " + std::to_string(s.prisms) + " prisms, " + std::to_string(s.items) +
         " items, " + std::to_string(s.labels) + " item labels placed, " + std::to_string(s.labels_skipped) +
         " left out";
}

// --view X0,Y0,X1,Y1 (mm): the world region drawn.
bool ParseView(const fmp::Args& args, fmp::geometry::BBox* view) {
  if (!args.Has("view")) return false;
  const std::string text = args.Get("view");
  double v[4];
  char tail;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &v[3], &tail) != 4 ||
      !(v[0] < v[2] && v[1] < v[3]) || !std::isfinite(v[0] + v[1] + v[2] + v[3]))
    fmp::UsageError("option --view expects X0,Y0,X1,Y1 in mm with X0 < X1 and Y0 < Y1, got '" + text + "'");
  *view = fmp::geometry::BBox{v[0], v[1], v[2], v[3]};
  return true;
}

// --width for `command`, within [lo, hi] px; leaves *width_px alone when not given.
void ParseWidth(const fmp::Args& args, double lo, double hi, const std::string& command, double* width_px) {
  if (!args.Has("width")) return;
  *width_px = args.GetDouble("width");
  if (!(*width_px >= lo && *width_px <= hi))
    fmp::UsageError("option --width expects " + fmp::Num(lo) + ".." + fmp::Num(hi) + " px for " + command + ", got " +
                    args.Get("width"));
}

// The options of a single slice picture (render slice, render graph).
fmp::render::SliceOptions SliceOptionsFrom(const fmp::Args& args, const std::string& command) {
  if (!args.Has("phi-deg")) fmp::UsageError("render " + command + " needs --phi-deg D (the orientation, degrees)");
  fmp::render::SliceOptions options;
  options.phi_rad = args.GetDouble("phi-deg") * M_PI / 180;
  options.ids = args.Has("ids");
  options.has_view = ParseView(args, &options.view);
  ParseWidth(args, 200, 20000, command, &options.width_px);
  return options;
}

std::string RunSlice(const fmp::Args& args) {
  fmp::render::SliceOptions options = SliceOptionsFrom(args, "slice");
  LoadedCSpace in(args.positional()[1]);
  fmp::render::SliceSummary summary;
  std::string svg = fmp::render::RenderSlice(*in.index, in.path, options, &summary);
  Verbose(args, Summary(summary));
  return svg;
}

std::string RunSlices(const fmp::Args& args) {
  fmp::render::SlicesOptions options;
  long count = args.GetInt("count");
  if (count < 1 || count > 64) fmp::UsageError("option --count expects 1..64, got " + std::to_string(count));
  options.count = static_cast<int>(count);
  options.ids = args.Has("ids");
  options.has_view = ParseView(args, &options.view);
  ParseWidth(args, 160, 5000, "slices", &options.panel_width_px);
  LoadedCSpace in(args.positional()[1]);
  std::vector<fmp::render::SliceSummary> summaries;
  std::string svg = fmp::render::RenderSlices(*in.index, in.path, options, &summaries);
  for (const auto& s : summaries) Verbose(args, Summary(s));
  return svg;
}

std::string RunPlan(const fmp::Args& args) {
  fmp::render::PlanOptions options;
  ParseWidth(args, 200, 20000, "plan", &options.width_px);
  const std::string path = args.positional()[1];
  fmp::v1::Plan plan;
  fmp::io::ReadArtefact(path, fmp::v1::ARTEFACT_KIND_PLAN, &plan);
  fmp::render::PlanSummary summary;
  std::string svg = fmp::render::RenderPlan(plan, path, options, &summary);
  Verbose(args, std::to_string(summary.arcs) + " arcs (" + std::to_string(summary.free_arcs) + " free, " +
                    std::to_string(summary.contact_arcs) + " contact), " + std::to_string(summary.labels) +
                    " node labels placed, " + std::to_string(summary.labels_skipped) + " left out");
  return svg;
}

std::string RunCommands(const fmp::Args& args) {
  fmp::render::CommandsOptions options;
  ParseWidth(args, 200, 20000, "commands", &options.width_px);
  const std::string path = args.positional()[1];
  fmp::v1::Commands commands;
  fmp::io::ReadArtefact(path, fmp::v1::ARTEFACT_KIND_COMMANDS, &commands);
  Verbose(args, std::to_string(commands.motions_size()) + " motions");
  return fmp::render::RenderCommands(commands, path, options);
}

std::string RunGraph(const fmp::Args& args) {
  fmp::render::SliceOptions options = SliceOptionsFrom(args, "graph");
  LoadedCSpace in(args.positional()[1]);
  const std::string graph_path = args.positional()[2];
  fmp::v1::Graph graph;
  fmp::io::ReadArtefact(graph_path, fmp::v1::ARTEFACT_KIND_GRAPH, &graph);
  fmp::io::CheckLineage(graph.header(), graph_path, "cspace", in.digest, in.path);
  fmp::io::ValidateGraphFor(graph, graph_path, in.cspace);
  fmp::render::GraphSummary summary;
  std::string svg = fmp::render::RenderGraph(*in.index, in.path, graph, graph_path, options, &summary);
  Verbose(args, "slab " + std::to_string(summary.slab) + ": " + std::to_string(summary.nodes) + " Cf-nodes (" +
                    std::to_string(summary.overlap_nodes) + " slab-overlap), " + std::to_string(summary.arcs) +
                    " Cf-arcs");
  return svg;
}

std::string RunConfig(const fmp::Args& args) {
  fmp::render::ConfigOptions options;
  ParseWidth(args, 300, 20000, "config", &options.width_px);
  const std::string path = args.positional()[1];
  fmp::v1::CSpace cspace;
  fmp::io::ReadArtefact(path, fmp::v1::ARTEFACT_KIND_CSPACE, &cspace);
  if (!args.Has("config") || !args.Has("velocity"))
    fmp::UsageError("render config needs --config X,Y,PHI_DEG and --velocity VX,VY,WZ_DEG_S");
  const fmp::planning::CommandEvaluation e = fmp::tools::EvaluateCommandOptions(args, cspace, path);
  Verbose(args, std::to_string(e.verdict.situations.size()) + " compatible situations, " +
                    fmp::planning::LabelName(e.verdict.label));
  return fmp::render::RenderConfig(e.task, e.ev, e.verdict, options);
}

fmp::v1::Trace ReadTrace(const std::string& path) {
  fmp::v1::Trace trace;
  fmp::io::ReadArtefact(path, fmp::v1::ARTEFACT_KIND_TRACE, &trace);
  return trace;
}

std::string RunExecution(const fmp::Args& args) {
  fmp::render::ExecutionOptions options;
  ParseWidth(args, 300, 20000, "execution", &options.width_px);
  if (args.Has("trial")) {
    const long k = args.GetInt("trial");
    if (k < 0) fmp::UsageError("option --trial expects a trial number >= 0, got " + args.Get("trial"));
    options.trial = static_cast<int>(std::min<long>(k, 1L << 30));
  }
  const std::string path = args.positional()[1];
  const fmp::v1::Trace trace = ReadTrace(path);
  Verbose(args, std::to_string(trace.series_size()) + " kept trials");
  return fmp::render::RenderExecution(trace, path, options);
}

std::string RunTrials(const fmp::Args& args) {
  fmp::render::TrialsOptions options;
  ParseWidth(args, 300, 20000, "trials", &options.width_px);
  const std::string around = args.Get("around");
  if (around != "goal" && around != "task")
    fmp::UsageError("option --around expects goal or task, got '" + around + "'");
  options.around_task = around == "task";
  const std::string path = args.positional()[1];
  const fmp::v1::Trace trace = ReadTrace(path);
  Verbose(args, std::to_string(trace.trials_size()) + " trials");
  return fmp::render::RenderTrials(trace, path, options);
}

const std::vector<Command>& Commands() {
  static const std::vector<Command> commands = {
      {"slice",
       "CSPACE",
       1,
       {"phi-deg", "width", "view", "ids"},
       "  slice CSPACE --phi-deg D    the slice of the decomposition at orientation D degrees:\n"
       "                              workspace box, static objects, C-obstacle, the C-prisms\n"
       "                              and C-items of the slab holding D, the initial and goal\n"
       "                              configurations, a legend and a mm scale bar\n",
       RunSlice},
      {"slices",
       "CSPACE",
       1,
       {"count", "width", "view", "ids"},
       "  slices CSPACE [--count N]   N slices side by side: the goal's orientation and the\n"
       "                              middle of slabs spread evenly over the phi range\n",
       RunSlices},
      {"plan",
       "PLAN",
       1,
       {"width"},
       "  plan PLAN                   a plan over its task: workspace box, static objects, the\n"
       "                              reference point's trace along each arc (free / contact),\n"
       "                              M at each path node and at the initial and goal, a title\n"
       "                              with the flag, arcs and cost (NON_FEASIBLE: the reason)\n",
       RunPlan},
      {"commands",
       "COMMANDS",
       1,
       {"width"},
       "  commands COMMANDS           cmd-gen's motions over their task: each nominal arc (the\n"
       "                              reference point's trace) by type (compliant / guarded,\n"
       "                              dotted: not guaranteed), its TCC domain at the arc's end (the\n"
       "                              eps_pr circle, x-y projection) and the accommodation\n"
       "                              direction v_f on contact arcs\n",
       RunCommands},
      {"graph",
       "CSPACE GRAPH",
       2,
       {"phi-deg", "width", "view", "ids"},
       "  graph CSPACE GRAPH --phi-deg D\n"
       "                              the Cf-graph of the slab holding D over its slice (drawn as\n"
       "                              by slice): the Cf-nodes of the slab's prisms at their (x, y)\n"
       "                              and its Cf-arcs as straight segments (a projection)\n",
       RunGraph},
      {"config",
       "CSPACE",
       1,
       {"config", "velocity", "uncertainty-scale", "width"},
       "  config CSPACE --config X,Y,PHI_DEG --velocity VX,VY,WZ_DEG_S\n"
       "                              one Configuration-Evaluation (as motion-eval): M at the\n"
       "                              observed configuration, the commanded velocity, each\n"
       "                              compatible situation as a ghost of M at its contact\n"
       "                              configuration (green compliant, red not) and each contact's\n"
       "                              force domain as a wedge of reaction directions\n",
       RunConfig},
      {"execution",
       "TRACE",
       1,
       {"trial", "width"},
       "  execution TRACE [--trial K]  one trial kept by execute (--keep) as an SVG animation:\n"
       "                              M moving at its real configuration over the static objects,\n"
       "                              the measured force as an arrow, and below a plot of |F| and\n"
       "                              of the distance to the world's goal over time with the\n"
       "                              motion boundaries and the outcome (default: the first kept)\n",
       RunExecution},
      {"trials",
       "TRACE",
       1,
       {"around", "width"},
       "  trials TRACE [--around goal|task]\n"
       "                              the final real positions of all trials coloured by outcome\n"
       "                              (M's outline for the first 200), the world goals as crosses,\n"
       "                              a legend with the count of each outcome\n",
       RunTrials},
  };
  return commands;
}

}  // namespace

int main(int argc, char** argv) {
  fmp::ToolSpec spec;
  spec.name = "render";
  spec.summary = "Draw fmp artefacts as SVG pictures.";
  std::string names;
  int max_inputs = 0;
  for (const Command& c : Commands()) {
    names += (names.empty() ? "" : "|") + c.name;
    max_inputs = std::max(max_inputs, c.inputs);
    spec.description += c.help;
  }
  spec.usage = names + " INPUT... [options] -o FILE.svg";
  spec.description +=
      "Contact labels: `B m2/s0e5` is vertex 2 of the manipulated object on edge 5 of static\n"
      "object 0, `A s0v3/m1` vertex 3 of static object 0 on edge 1 of the manipulated object\n"
      "(the task's vertex indices; edge k runs from vertex k). Hover a prism or an item in a\n"
      "browser for its id.\n"
      "render config exits as motion-eval does: 0 whatever the verdict, 1 for a --config or\n"
      "--velocity that is not three finite numbers or a zero velocity, 2 for a configuration\n"
      "outside the workspace or penetrating a static object.";
  spec.min_positional = 2;
  spec.max_positional = 1 + max_inputs;
  spec.has_output = true;
  spec.options = {
      {"phi-deg", 0, "D", "slice, graph: the orientation, degrees", ""},
      {"count", 0, "N", "slices: number of panels", "6"},
      {"width", 0, "PX", "drawing width, px (slice, graph, plan, commands: 900, slices: 480 a panel)", ""},
      {"view", 0, "X0,Y0,X1,Y1", "the world region drawn, mm (default: the workspace and the task)", ""},
      {"ids", 0, "", "also label prisms with their ids and static vertices with their indices", ""},
      {"config", 0, "X,Y,PHI_DEG", "config: the observed configuration (mm, mm, degrees)", ""},
      {"velocity", 0, "VX,VY,WZ_DEG_S", "config: the commanded velocity (mm/s, mm/s, degrees/s)", ""},
      {"uncertainty-scale", 0, "K", "config: every uncertainty bound of the task times K", ""},
      {"trial", 0, "K", "execution: the kept trial drawn (default: the first kept)", ""},
      {"around", 0, "goal|task", "trials: zoom around the goal region or show the whole task", "goal"},
  };
  spec.inputs_of = [](const std::vector<std::string>& pos) {
    return std::vector<std::string>(pos.begin() + 1, pos.end());
  };
  return fmp::RunTool(spec, argc, argv, [&](const fmp::Args& args) {
    const std::string& name = args.positional()[0];
    const Command* cmd = nullptr;
    for (const Command& c : Commands())
      if (c.name == name) cmd = &c;
    if (!cmd) fmp::UsageError("unknown command '" + name + "' (" + names + ")");
    const int inputs = static_cast<int>(args.positional().size()) - 1;
    if (inputs != cmd->inputs)
      fmp::UsageError("render " + cmd->name + " expects " + cmd->args + ", got " + std::to_string(inputs) +
                      " arguments (see --help)");
    for (const fmp::OptionSpec& o : spec.options)
      if (args.Has(o.long_name) && !cmd->options.count(o.long_name))
        fmp::UsageError("option --" + o.long_name + " does not apply to render " + cmd->name);
    std::string svg = cmd->run(args);
    fmp::io::WriteFileAtomically(args.output(), svg);
    return 0;
  });
}
