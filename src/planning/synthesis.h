// plan-synth's algorithm, thesis 4.3.2, each under its own name:
//   Path-Synthesis         PathSynthesis: connect the initial and goal configurations to the
//                          Cf-graph in their C-prisms, Find-Path, and Find-Patches when the
//                          path has ambiguous arcs;
//   Find-Path              FindPath: Search-Graph (graph/search.h, Dijkstra), Arc-Evaluation
//                          (4.3.1, planning/evaluation.h) of every arc of the path, connection
//                          arcs included, removal of the AMBIGUOUS ones, a new search; the path
//                          with fewest ambiguous arcs when no clean one exists;
//   Find-Patches           FindPatches: each maximal run of ambiguous Cf-arcs, scanned once
//                          (DESIGN.md section 8), bypassed by
//   Patch-Path-Synthesis   PatchPathSynthesis: a free arc from the run's start into contact at
//                          the middle of a C-item of its prism, Find-Path over the Cc-graph, a
//                          free arc out to the run's end; every one of them evaluated.
// The flag is FREE, GUARANTEED, NON-GUARANTEED or NON-FEASIBLE. The plan records every
// iteration (path, arcs removed and the configuration and contacts that made them ambiguous) and
// every patch tried, so that ExplainPlan can tell the story.
#pragma once

#include <map>
#include <string>

#include "cspace/query.h"
#include "graph.pb.h"
#include "graph/index.h"
#include "io/task.h"
#include "plan.pb.h"
#include "planning/evaluation.h"

namespace fmp::planning {

struct SynthesisOptions {
  // Find-Path rounds per search (the Cf search and each Cc search of a patch); the plan records
  // when a search stopped at the cap (Plan.iteration_cap_hit).
  int max_iterations = 100;
  // C-items tried at each end of an ambiguous run, closest first (so at most the square of this
  // many patches per run).
  int patch_candidates = 3;
  double uncertainty_scale = 1;  // recorded in the plan only: the Evaluator's bounds carry it
  // The configurations every Arc-Evaluation together may take (EvaluationBudget; <= 0: no limit).
  double max_configurations = kDefaultMaxConfigurations;
  // Arcs a confirmation in sampled worlds found broken (plan-synth --confirm-rounds): an arc of the
  // search with the same cell and ends (RejectionKey) is AMBIGUOUS, its evaluation `why`, so that
  // Find-Path and Find-Patches look for another way.
  struct RejectedArc {
    fmp::v1::PlanArc arc;
    std::string why;
  };
  std::vector<RejectedArc> rejected;
};

// What identifies a plan arc across syntheses of one task: its space, kind, cell, graph arc and
// the cell points of its ends (a connection arc is made the same way each time).
std::string RejectionKey(const fmp::v1::PlanArc& arc);

// Where the time went (plan-synth --verbose, the benchmark); not in the plan, which stays
// byte-identical from run to run.
struct SynthesisStats {
  double evaluation_s = 0;  // wall time inside Arc-Evaluation
  int evaluations = 0;      // arcs evaluated (each distinct arc once)
  int reuses = 0;           // evaluations answered from the cache
  double work = 0;          // their configurations, each once per compatible situation (ArcVerdict::work)
};

// Arc-Evaluation's verdicts by arc (the plan arc as the search makes it, serialised). One cache
// may serve the syntheses of one task with one Evaluator: the confirmation's rounds differ only in
// the arcs they reject, and a rejection is looked up before the cache, so over all rounds each arc
// is evaluated once. A verdict taken from the cache costs nothing of the round's
// max_configurations budget.
using EvaluationCache = std::map<std::string, fmp::v1::PlanArc>;

// Path-Synthesis(c_i, c_g), thesis 4.3.2, with every arc evaluated by `ev` (Arc-Evaluation,
// 4.3.1), through `cache` when given (else a cache of this synthesis alone). No header (the tool
// adds it).
fmp::v1::Plan PathSynthesis(const io::TaskModel& task, const cspace::CSpaceIndex& index, const fmp::v1::Graph& graph,
                            const Evaluator& ev, const SynthesisOptions& options = {}, SynthesisStats* stats = nullptr,
                            EvaluationCache* cache = nullptr);

// The nominal plan (no uncertainty evaluation): the minimum-cost free path, flag FREE with its
// arcs labelled UNEVALUATED, or NON_FEASIBLE with an explanation.
fmp::v1::Plan SynthesizeNominal(const io::TaskModel& task, const cspace::CSpaceIndex& index,
                                const fmp::v1::Graph& graph);

// The plan arc of Cc-graph arc `graph_arc` (an in-item, along-C-edge or flat arc), traversed from
// its `from` node (forward) or its `to` node, labelled UNEVALUATED.
fmp::v1::PlanArc CcPlanArc(const cspace::CSpaceIndex& index, const graph::SubGraphIndex& cc, int graph_arc,
                           bool forward);

// The plan's story for a person (plan-synth --explain): every iteration, the arcs removed and
// why, the patches tried and their result, the final path with its labels and the flag.
std::string ExplainPlan(const fmp::v1::Plan& plan);

}  // namespace fmp::planning
