#include "planning/synthesis.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "common/error.h"
#include "graph/arcs.h"
#include "graph/build.h"
#include "graph/search.h"

namespace fmp::planning {

using fmp::v1::CellPoint;
using graph::CellArc;
using graph::CellKind;
using graph::Config;

namespace {

struct Anchor {
  int prism = -1;
  CellPoint at;     // the configuration in the prism's coordinates
  std::string how;  // "free" or "contact"
};

// Path-Synthesis step 1's cells of a configuration: every C-prism it touches (on a cell side or a
// slab boundary it lies in several, and the search starts from all of them; a configuration on a
// C-item starts from the item's prism).
std::vector<Anchor> Connect(const io::TaskModel& task, const cspace::CSpaceIndex& index, const geometry::Pose& pose,
                            const std::string& label) {
  double phi = pose.phi_rad;
  if (index.cspace().full_circle()) {
    phi = std::remainder(phi, 2 * M_PI);
    if (phi >= M_PI) phi -= 2 * M_PI;
  }
  cspace::CSpaceIndex::Location loc = index.Locate(pose.x, pose.y, phi);
  if (loc.prisms.empty())
    throw Error(ExitCode::kDataError, task.path,
                "the " + label + " configuration lies in no cell of the decomposition (located " +
                    cspace::LocationText(loc) + ")");
  std::vector<Anchor> out;
  for (int prism : loc.prisms) {
    Anchor a;
    a.prism = prism;
    a.how = loc.kind == cspace::CSpaceIndex::Location::Kind::kContact ? "contact" : "free";
    a.at = graph::PrismPoint(index.model(), graph::PrismCEdges(index.cspace(), prism), {pose.x, pose.y}, phi);
    if (std::isfinite(a.at.alpha()) && std::isfinite(a.at.beta())) out.push_back(a);
  }
  if (out.empty())
    throw Error(ExitCode::kInternal, task.path,
                "plan-synth: the " + label + " configuration has no finite coordinates in its " +
                    std::to_string(loc.prisms.size()) + " prisms");
  return out;
}

fmp::v1::Configuration ToConfiguration(const Config& c) {
  fmp::v1::Configuration out;
  out.set_x(c.x);
  out.set_y(c.y);
  out.set_phi_rad(c.phi);
  return out;
}

}  // namespace

fmp::v1::Plan SynthesizeNominal(const io::TaskModel& task, const cspace::CSpaceIndex& index,
                                const fmp::v1::Graph& graph) {
  const fmp::v1::CSpace& cs = index.cspace();
  const cspace::Model& model = index.model();
  const double rho = cs.rho_mm_per_rad();
  fmp::v1::Plan plan;
  plan.mutable_task()->CopyFrom(cs.task());
  plan.set_rho_mm_per_rad(rho);

  const std::vector<Anchor> starts = Connect(task, index, task.initial, "initial");
  const std::vector<Anchor> goals = Connect(task, index, task.goal, "goal");

  const fmp::v1::SubGraph& cf = graph.cf();
  auto prism_cedges = [&](int p) { return graph::PrismCEdges(cs, p); };
  // Connection arcs from the anchors to every node of their prisms (Path-Synthesis step 1; we
  // connect to all of them and let the search choose, which gives the minimum over the thesis'
  // choice of the closest node too).
  struct Connection {
    int node, anchor;
    CellPoint at;  // the node in the anchor's prism
    double cost;
  };
  auto connections = [&](const std::vector<Anchor>& anchors, bool outgoing) {
    std::vector<Connection> out;
    for (size_t k = 0; k < anchors.size(); ++k) {
      const Anchor& a = anchors[k];
      for (int n = 0; n < cf.nodes_size(); ++n) {
        const auto& node = cf.nodes(n);
        for (int c = 0; c < node.cells_size(); ++c) {
          if (node.cells(c) != a.prism) continue;
          CellArc arc{CellKind::kPrism, prism_cedges(a.prism), outgoing ? a.at : node.at(c),
                      outgoing ? node.at(c) : a.at};
          out.push_back({n, static_cast<int>(k), node.at(c), graph::ArcLength(model, arc, rho)});
        }
      }
    }
    return out;
  };
  const std::vector<Connection> source_arcs = connections(starts, true), target_arcs = connections(goals, false);
  auto costs = [](const std::vector<Connection>& c) {
    std::vector<std::pair<int, double>> out;
    for (const auto& x : c) out.push_back({x.node, x.cost});
    return out;
  };
  std::vector<std::pair<int, double>> sources = costs(source_arcs), targets = costs(target_arcs);

  graph::SearchGraph search(cf);
  graph::SearchGraph::Result r = search.ShortestPath(sources, targets);
  // A direct arc where an initial and a goal prism coincide.
  double direct_cost = INFINITY;
  CellArc direct;
  int direct_prism = -1;
  for (const Anchor& s0 : starts)
    for (const Anchor& g0 : goals) {
      if (s0.prism != g0.prism) continue;
      CellArc arc{CellKind::kPrism, prism_cedges(s0.prism), s0.at, g0.at};
      double cost = graph::ArcLength(model, arc, rho);
      if (cost < direct_cost) {
        direct_cost = cost;
        direct = arc;
        direct_prism = s0.prism;
      }
    }
  const bool take_direct = direct_prism >= 0 && (!r.found || direct_cost <= r.cost);
  const Anchor& start = take_direct ? *std::find_if(starts.begin(), starts.end(), [&](const Anchor& a) {
    return a.prism == direct_prism;
  }) : r.found ? starts[source_arcs[r.source].anchor] : starts[0];
  const Anchor& goal = take_direct ? *std::find_if(goals.begin(), goals.end(), [&](const Anchor& a) {
    return a.prism == direct_prism;
  }) : r.found ? goals[target_arcs[r.target].anchor] : goals[0];
  plan.set_initial_cell(start.prism);
  plan.set_goal_cell(goal.prism);

  auto add_arc = [&](const CellArc& arc, int graph_arc, int cell, double cost) {
    auto* pa = plan.add_arcs();
    pa->set_space(fmp::v1::PlanArc::SPACE_FREE);
    pa->set_kind(fmp::v1::Arc::KIND_IN_CELL);
    pa->set_graph_arc(graph_arc);
    pa->set_cell(cell);
    for (int e : cs.prisms(cell).cedges()) *pa->add_cedges() = cs.cedges(e);
    *pa->mutable_from_at() = arc.from;
    *pa->mutable_to_at() = arc.to;
    *pa->mutable_from() = ToConfiguration(graph::AtArc(model, arc, 0));
    *pa->mutable_to() = ToConfiguration(graph::AtArc(model, arc, 1));
    pa->set_cost(cost);
    pa->set_label(fmp::v1::ARC_LABEL_UNEVALUATED);
  };

  auto* it = plan.add_iterations();
  it->set_index(1);
  if (take_direct) {
    add_arc(direct, -1, start.prism, direct_cost);
    plan.set_cost(direct_cost);
  } else if (r.found) {
    const Connection& first = source_arcs[r.source];
    const Connection& last = target_arcs[r.target];
    add_arc({CellKind::kPrism, prism_cedges(start.prism), start.at, first.at}, -1, start.prism, first.cost);
    for (size_t k = 0; k < r.arcs.size(); ++k) {
      const auto& ga = cf.arcs(r.arcs[k]);
      CellArc arc{CellKind::kPrism, prism_cedges(ga.cell()), r.forward[k] ? ga.from_at() : ga.to_at(),
                  r.forward[k] ? ga.to_at() : ga.from_at()};
      add_arc(arc, r.arcs[k], ga.cell(), ga.cost());
    }
    add_arc({CellKind::kPrism, prism_cedges(goal.prism), last.at, goal.at}, -1, goal.prism, last.cost);
    for (int n : r.nodes) plan.add_cf_nodes(n);
    plan.set_cost(r.cost);
  }

  if (plan.arcs_size() == 0) {
    plan.set_flag(fmp::v1::PLAN_FLAG_NON_FEASIBLE);
    // Which connected components the two configurations lie in: prisms joined by Cf-arcs.
    std::vector<int> comp = search.Components();
    std::map<int, std::set<int>> prisms_of;
    std::map<int, int> comp_of_prism;
    for (int n = 0; n < cf.nodes_size(); ++n)
      for (int p : cf.nodes(n).cells()) {
        prisms_of[comp[n]].insert(p);
        comp_of_prism[p] = comp[n];
      }
    auto describe = [&](int prism) {
      auto c = comp_of_prism.find(prism);
      if (c == comp_of_prism.end()) return std::string("isolated (no Cf-graph node)");
      return "component " + std::to_string(c->second) + " (" + std::to_string(prisms_of[c->second].size()) +
             " prisms)";
    };
    // Every cell the configuration touches, grouped by component: "prisms 13 and 30, component 0
    // (32 prisms)".
    auto join = [](const std::vector<std::string>& parts) {
      std::string out;
      for (size_t k = 0; k < parts.size(); ++k) out += (k ? (k + 1 == parts.size() ? " and " : ", ") : "") + parts[k];
      return out;
    };
    auto describe_all = [&](const std::vector<Anchor>& anchors) {
      std::vector<std::pair<std::string, std::vector<std::string>>> groups;  // in order of appearance
      for (const Anchor& a : anchors) {
        std::string where = describe(a.prism);
        auto g = std::find_if(groups.begin(), groups.end(), [&](const auto& x) { return x.first == where; });
        if (g == groups.end()) g = groups.insert(groups.end(), {where, {}});
        g->second.push_back(std::to_string(a.prism));
      }
      std::vector<std::string> parts;
      for (const auto& [where, prisms] : groups)
        parts.push_back((prisms.size() > 1 ? "prisms " : "prism ") + join(prisms) + ", " + where);
      return join(parts);
    };
    std::ostringstream why;
    why << "no free path: the initial configuration lies in " << describe_all(starts) << ", and the goal in "
        << describe_all(goals) << "; the Cf-graph has " << prisms_of.size() << " components";
    plan.set_explanation(why.str());
    it->set_note("no path in the Cf-graph");
    io::RequireFinite(plan, "plan-synth", task.path);
    return plan;
  }
  plan.set_flag(fmp::v1::PLAN_FLAG_FREE);
  it->set_cost(plan.cost());
  it->set_arcs(plan.arcs_size());
  it->set_note("nominal path; its arcs are not evaluated under uncertainty yet (UNEVALUATED)");
  io::RequireFinite(plan, "plan-synth", task.path);
  return plan;
}

}  // namespace fmp::planning
