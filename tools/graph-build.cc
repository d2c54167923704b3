// graph-build CSPACE -o GRAPH: the Cf-graph and Cc-graph of a decomposition.
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "common/cli.h"
#include "common/status_line.h"
#include "cspace/query.h"
#include "graph/build.h"
#include "io/artefact.h"
#include "io/validate.h"

int main(int argc, char** argv) {
  fmp::ToolSpec spec;
  spec.name = "graph-build";
  spec.summary = "Build the Cf-graph (free space) and the Cc-graph (contact space) of a decomposition.";
  spec.usage = "[options] CSPACE -o GRAPH";
  spec.description =
      "Writes a binary fmp.v1.Graph artefact (proto/graph.proto). Prints a one-line summary on\n"
      "stderr unless --quiet.";
  spec.min_positional = 1;
  spec.max_positional = 1;
  spec.has_output = true;
  return fmp::RunTool(spec, argc, argv, [&](const fmp::Args& args) {
    const std::string& path = args.positional()[0];
    // The stage and the time so far on a terminal, for large decompositions (common/status_line.h).
    auto status = std::make_unique<fmp::StatusLine>(spec.name, !args.quiet() && isatty(STDERR_FILENO));
    status->Stage("reading the C-space");
    google::protobuf::Arena arena(fmp::io::LargeArtefactArenaOptions());  // the cspace, parsed at once
    fmp::v1::CSpace& cspace = *google::protobuf::Arena::CreateMessage<fmp::v1::CSpace>(&arena);
    const std::string cspace_digest = fmp::io::ReadArtefact(path, fmp::v1::ARTEFACT_KIND_CSPACE, &cspace);
    status->Stage("indexing the C-space");
    fmp::cspace::CSpaceIndex index(cspace, path);
    status->Stage("building the Cf- and Cc-graphs");
    fmp::v1::Graph graph = fmp::graph::BuildGraph(index);
    status->Stage("writing the graph");
    *graph.mutable_header() = fmp::io::MakeHeader(fmp::v1::ARTEFACT_KIND_GRAPH, spec.name, args.Effective());
    fmp::io::AddInput(graph.mutable_header(), "cspace", fmp::v1::ARTEFACT_KIND_CSPACE, path, cspace_digest);
    fmp::io::WriteFileAtomically(args.output(), fmp::io::Serialize(graph, fmp::io::Format::kBinary), true);
    status.reset();
    if (!args.quiet())
      std::cerr << spec.name << ": Cf-graph " << graph.cf().nodes_size() << " nodes, "
                << fmp::io::GraphArcCount(graph.cf()) << " arcs; Cc-graph " << graph.cc().nodes_size() << " nodes, "
                << fmp::io::GraphArcCount(graph.cc()) << " arcs\n";
    return 0;
  });
}
