#include "planning/synthesis.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/error.h"
#include "graph/arcs.h"
#include "graph/index.h"
#include "graph/search.h"
#include "planning/plan_path.h"
#include "planning/tolerances.h"

namespace fmp::planning {

using fmp::v1::CellPoint;
using fmp::v1::PlanArc;
using geometry::Vec2;
using graph::CellArc;
using graph::CellKind;
using graph::Config;

namespace {

// A connection arc at most this long in q joins a point to the node it coincides with (mm).
constexpr double kSameConfigurationMm = 1e-9;
// The guarded move into contact starts this many times the contact's CCD radius out along its
// normal (the first that is free and shares a prism with the contact node), so that only the
// contact itself is compatible where the motion may meet it.
constexpr double kApproachHeights[] = {1.2, 1.6, 2.5, 4.0};
// A point lies in a prism when its cell coordinates are within this of the triangle (rounding).
constexpr double kInPrismSlack = 1e-9;
// A straight free motion crosses at most this many prisms; the prism it enters is found at this
// fraction of the segment beyond the crossing.
constexpr int kMaxStraightPieces = 64;
constexpr double kStraightProbe = 1e-7;
// An arc moves against a face's outward normal when the cosine between its tangent (in x, y) and
// the normal is below minus this: well beyond the normals' turn under the samples' placement
// bounds (about 1 degree), and far from a tangent motion.
constexpr double kAgainstNormal = 0.5;
// An event's contacts locate M in both directions when two of their faces' unit normals cross by
// more than this (sine of the angle between them).
constexpr double kSpanningNormals = 0.5;

struct Anchor {
  int prism = -1;
  CellPoint at;  // the configuration in the prism's coordinates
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

Config FromConfiguration(const fmp::v1::Configuration& c) { return {c.x(), c.y(), c.phi_rad()}; }

bool Ambiguous(const PlanArc& a) { return a.label() == fmp::v1::ARC_LABEL_AMBIGUOUS; }

bool IsFlatNode(const fmp::v1::Node& n) {
  return n.kind() == fmp::v1::Node::KIND_FLAT_MIDDLE || n.kind() == fmp::v1::Node::KIND_FLAT_END;
}

int CountAmbiguous(const std::vector<PlanArc>& arcs) {
  return static_cast<int>(std::count_if(arcs.begin(), arcs.end(), Ambiguous));
}

double Cost(const std::vector<PlanArc>& arcs) {
  double c = 0;
  for (const PlanArc& a : arcs) c += a.cost();
  return c;
}

std::string Fmt(const char* fmt, double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, fmt, std::fabs(v) < kPrintedZero ? 0.0 : v);
  return buf;
}

std::string ConfigText(const fmp::v1::Configuration& c) {
  return "(" + Fmt("%.4f", c.x()) + ", " + Fmt("%.4f", c.y()) + ", " + Fmt("%.4f", c.phi_rad() * 180 / M_PI) + " deg)";
}

// A search's end: a graph node, reached from the anchor by a connection arc (Cf) or directly (Cc).
struct Endpoint {
  int node = -1;
  std::optional<PlanArc> arc;
  double cost() const { return arc ? arc->cost() : 0; }
};

// What Find-Path returns: the path (arcs evaluated), its nodes, its ambiguous arcs.
struct FoundPath {
  bool found = false;
  std::vector<PlanArc> arcs;
  std::vector<int> nodes;
  std::vector<int> from_node, to_node;  // per arc, the graph nodes it joins (-1: an anchor)
  int ambiguous = 0;
};

// Appends arc to path p, joining graph nodes `from` and `to` (-1: an anchor), and where it came from
// (kind 'd'|'s'|'g'|'t', index j) to origin.
void AddPathArc(const PlanArc& arc, char kind, int j, int from, int to, FoundPath* p,
                std::vector<std::pair<char, int>>* origin) {
  p->arcs.push_back(arc);
  origin->push_back({kind, j});
  p->from_node.push_back(from);
  p->to_node.push_back(to);
}

// Records path arc a (AMBIGUOUS) among the arcs removed after iteration `it`, with the configuration
// that decided it and why.
void RecordRemoved(const PlanArc& arc, int a, fmp::v1::Iteration* it) {
  auto* rm = it->add_removed();
  rm->set_path_arc(a);
  rm->set_graph_arc(arc.graph_arc());
  rm->set_cell(arc.cell());
  *rm->mutable_deciding() = arc.deciding();
  rm->set_why(arc.evaluation());
}

class Synthesis {
 public:
  Synthesis(const io::TaskModel& task, const cspace::CSpaceIndex& index, const fmp::v1::Graph& graph,
            const Evaluator* ev, const SynthesisOptions& options, fmp::v1::Plan* plan, SynthesisStats* stats,
            EvaluationCache* cache = nullptr)
      : evaluated_(cache ? *cache : own_evaluated_),
        stats_(stats),
        task_(task),
        index_(index),
        cs_(index.cspace()),
        model_(index.model()),
        graph_(graph),
        graphs_(index, graph),
        ev_(ev),
        options_(options),
        plan_(plan),
        rho_(cs_.rho_mm_per_rad()),
        budget_(options.max_configurations) {
    if (!stats_) stats_ = &own_stats_;
    // The accommodation is chosen per motion: with Control.hold_orientation every arc is also
    // evaluated with the orientation held, and gets the better of the two.
    if (ev_ && task.proto.control().hold_orientation())
      held_ = std::make_unique<Evaluator>(ev_->index().model(), ev_->bounds().OrientationHeld());
  }

  void Run();

 private:
  PlanArc FreeArc(int prism, const CellPoint& from, const CellPoint& to, int graph_arc, double cost = -1) const;
  PlanArc ContactArc(int graph_arc, bool forward) const;
  void Evaluate(PlanArc* arc);
  FoundPath FindPath(const graph::SubGraphIndex& g, const std::vector<Endpoint>& sources,
                     const std::vector<Endpoint>& targets, const std::vector<PlanArc>& direct, int patch,
                     const std::string& name);
  // Appends to p the path of search result r over g: the connection arc of its source src (sources[s]), its graph
  // arcs, the connection arc of its target dst (targets[t]); origin gets where each came from.
  void AddSearchedPath(const graph::SubGraphIndex& g, const graph::SearchResult& r, const Endpoint& src, int s,
                       const Endpoint& dst, int t, FoundPath* p, std::vector<std::pair<char, int>>* origin) const;
  std::vector<Endpoint> Connections(int prism, const CellPoint& at, bool outgoing) const;
  std::vector<Endpoint> ContactConnections(const geometry::Pose& pose, bool outgoing) const;
  PlanArc ItemConnection(int item, const CellPoint& from, const CellPoint& to,
                         const google::protobuf::RepeatedField<int>& flat_contacts) const;
  std::vector<int> FlatArcsThrough(const Config& c) const;
  // A Cc-node's coordinates in one of its items (graph.proto), without the Cc-graph's view.
  CellPoint ContactAt(int node, int item) const;
  FoundPath FreePath(int from_prism, const CellPoint& from, int from_node, int to_prism, const CellPoint& to,
                     int to_node, int patch, const std::string& name);
  std::vector<PlanArc> FindPatches(const FoundPath& path, bool* guaranteed, std::string* unfixed);
  std::optional<std::vector<PlanArc>> PatchPathSynthesis(const FoundPath& path, int first, int last, int run);
  struct Candidate {
    int item, node;
    double distance;
    bool flat = false;      // a flat node (Node.KIND_FLAT_MIDDLE) of item
    bool isolated = false;  // every contact compatible there holds there (Isolated)
  };
  std::pair<int, CellPoint> ItemPoint(const Candidate& c) const;
  FoundPath MoveIntoContact(const Candidate& e, const FoundPath& path, int first, int index);
  static std::string PatchFailure(const FoundPath& in, const FoundPath& out, const Candidate& e, const Candidate& x);
  // Every basic contact compatible with configuration c (under the uncertainty) holds at c: a
  // guarded move that ends there can meet no other.
  bool Isolated(const Config& c) const;
  std::vector<Candidate> CandidateItems(const fmp::v1::Configuration& c) const;
  // The guarded move into contact at a candidate: from a free point straight out along the
  // contact's normal, far enough that only the candidate's contact is compatible near it, down to
  // the candidate's node, inside one prism. nullopt where no such point is found.
  struct Approach {
    int prism = -1;
    CellPoint above;               // the free point, in `prism`
    std::vector<PlanArc> descent;  // above -> the node, one arc per prism crossed
  };
  std::optional<Approach> ApproachOf(const Candidate& c) const;
  std::optional<std::vector<PlanArc>> StraightFree(const geometry::Pose& a, const geometry::Pose& b) const;
  void MarkSupportLost(std::vector<PlanArc>* arcs) const;
  // Whether the arc's end moves into the contact's face (its outward normal against the tangent).
  bool ArrivesAgainst(const PlanArc& pa, int contact) const;
  bool MovesAgainst(const PlanArc& pa, const std::vector<int>& contacts) const;
  std::optional<fmp::v1::Localization> LocalizationAt(const Config& c, const std::vector<int>& contacts) const;
  const Evaluator* EvaluatorFor(const PlanArc& arc, bool held);
  std::string PatchFailures(int first) const;
  std::string NonFeasibleExplanation(const std::vector<Anchor>& starts, const std::vector<Anchor>& goals) const;
  std::string UnlearnedGoalExplanation() const;

  EvaluationCache own_evaluated_;  // when the caller shares none
  EvaluationCache& evaluated_;
  SynthesisStats own_stats_;
  SynthesisStats* stats_;
  const io::TaskModel& task_;
  const cspace::CSpaceIndex& index_;
  const fmp::v1::CSpace& cs_;
  const cspace::Model& model_;
  const fmp::v1::Graph& graph_;
  graph::GraphIndex graphs_;  // the Cf-graph's and (when a patch needs it) the Cc-graph's view
  const Evaluator* ev_;
  std::unique_ptr<Evaluator> held_;                              // the same bounds, the orientation held (or none)
  std::map<std::string, std::unique_ptr<Evaluator>> localized_;  // by Localization and held
  SynthesisOptions options_;
  fmp::v1::Plan* plan_;
  double rho_;
  EvaluationBudget budget_;
  // For an initial or goal configuration in contact: contact arcs between it and the Cc-nodes of
  // its C-items (empty for one in free space), so that a patch can start or end there in contact.
  std::vector<Endpoint> contact_initial_, contact_goal_;  // Arc-Evaluation is deterministic: each arc once
};

PlanArc Synthesis::FreeArc(int prism, const CellPoint& from, const CellPoint& to, int graph_arc, double cost) const {
  PlanArc pa;
  pa.set_space(PlanArc::SPACE_FREE);
  pa.set_kind(fmp::v1::Arc::KIND_IN_CELL);
  pa.set_graph_arc(graph_arc);
  pa.set_cell(prism);
  for (int e : cs_.prisms(prism).cedges()) *pa.add_cedges() = cs_.cedges(e);
  *pa.mutable_from_at() = from;
  *pa.mutable_to_at() = to;
  CellArc arc = CellArcOf(pa);
  *pa.mutable_from() = ToConfiguration(graph::AtArc(model_, arc, 0));
  *pa.mutable_to() = ToConfiguration(graph::AtArc(model_, arc, 1));
  pa.set_cost(cost >= 0 ? cost : graph::ArcLength(model_, arc, rho_));
  pa.set_label(fmp::v1::ARC_LABEL_UNEVALUATED);
  return pa;
}

PlanArc Synthesis::ContactArc(int graph_arc, bool forward) const {
  return CcPlanArc(index_, graphs_.cc(), graph_arc, forward);
}

// A contact arc followed by one that trades some of its contacts for others (a slide that reaches
// the end of its face, where another face takes over: a peg sliding off a top face into its hole)
// ends when its support is lost (PlanArc.until_support_lost). The contacts it releases then cannot
// recur while the arcs after it move against their faces' normals (the part stays below the face's
// level, past its end): those arcs carry them as departed_contacts.
void Synthesis::MarkSupportLost(std::vector<PlanArc>* arcs) const {
  for (PlanArc& pa : *arcs) pa.clear_departed_contacts();
  for (size_t a = 0; a + 1 < arcs->size(); ++a) {
    PlanArc& pa = (*arcs)[a];
    const PlanArc& next = (*arcs)[a + 1];
    pa.set_until_support_lost(false);
    if (pa.space() != PlanArc::SPACE_CONTACT || next.space() != PlanArc::SPACE_CONTACT) continue;
    std::vector<int> mine = ArcContacts(pa), theirs = ArcContacts(next);
    std::sort(mine.begin(), mine.end());
    std::sort(theirs.begin(), theirs.end());
    const bool drops = !std::includes(theirs.begin(), theirs.end(), mine.begin(), mine.end());
    const bool adds = !std::includes(mine.begin(), mine.end(), theirs.begin(), theirs.end());
    // A contact the next arc adds that the arc's end moves into is met by force (TCF ends the arc
    // there), not found where a support ends (pocket-field: a corner slide into the pocket's wall).
    std::vector<int> added;
    std::set_difference(theirs.begin(), theirs.end(), mine.begin(), mine.end(), std::back_inserter(added));
    const bool met = std::any_of(added.begin(), added.end(), [&](int k) { return ArrivesAgainst(pa, k); });
    // Nor where every contact it drops is taken over on the same line (a flush section followed by
    // the next one along the same face): the support goes on, no force is lost.
    std::vector<int> dropped;
    std::set_difference(mine.begin(), mine.end(), theirs.begin(), theirs.end(), std::back_inserter(dropped));
    const Config end = FromConfiguration(pa.to());
    const bool continues = ev_ && !dropped.empty() && std::all_of(dropped.begin(), dropped.end(), [&](int k) {
                             return OnFaceOf(model_, k, theirs, end, rho_);
                           });
    pa.set_until_support_lost(drops && adds && !met && !continues);
    if (!pa.until_support_lost()) continue;
    std::vector<int> departed;
    std::set_difference(mine.begin(), mine.end(), theirs.begin(), theirs.end(), std::back_inserter(departed));
    for (size_t b = a + 1; b < arcs->size(); ++b) {
      PlanArc& later = (*arcs)[b];
      if (!MovesAgainst(later, departed)) break;
      for (int d : departed) later.add_departed_contacts(d);
    }
    // Where the support ended, M stood against the object on both faces: located there.
    std::vector<int> both = mine;
    both.insert(both.end(), theirs.begin(), theirs.end());
    std::optional<fmp::v1::Localization> where = LocalizationAt(FromConfiguration(pa.to()), both);
    if (where)
      for (size_t b = a + 1; b < arcs->size(); ++b) *(*arcs)[b].mutable_localized() = *where;
  }
}

// The located points of an event at configuration c in the contacts (model ids): under the
// placement model, where their faces' normals span both directions and they touch one static
// object, at a static vertex one of them touches (type A) or at M's vertex (type B).
std::optional<fmp::v1::Localization> Synthesis::LocalizationAt(const Config& c,
                                                               const std::vector<int>& contacts) const {
  if (!ev_ || task_.deviation != io::DeviationModel::kPlacement || contacts.empty()) return std::nullopt;
  const int object = model_.contacts()[contacts[0]].proto.static_object();
  std::vector<Vec2> normals;
  for (int k : contacts) {
    const cspace::ContactDef& d = model_.contacts()[k];
    if (d.proto.type() == fmp::v1::Contact::TYPE_BOUND || d.proto.static_object() != object) return std::nullopt;
    normals.push_back(uncertainty::FrameOf(d, {c.x, c.y}, c.phi, rho_).normal);
  }
  bool spans = false;
  for (size_t i = 0; i < normals.size(); ++i)
    for (size_t j = i + 1; j < normals.size(); ++j)
      spans = spans || std::fabs(geometry::Cross(normals[i], normals[j])) > kSpanningNormals;
  if (!spans) return std::nullopt;
  const cspace::ContactDef& d = model_.contacts()[contacts[0]];
  const Vec2 p{c.x, c.y};
  Vec2 world, own;
  auto type_a = std::find_if(contacts.begin(), contacts.end(),
                             [&](int k) { return model_.contacts()[k].proto.type() == fmp::v1::Contact::TYPE_A; });
  if (type_a != contacts.end()) {
    world = model_.contacts()[*type_a].b0;
    own = geometry::Rotate(-c.phi, world - p);
  } else {
    own = d.a0;
    world = p + geometry::Rotate(c.phi, own);
  }
  fmp::v1::Localization out;
  out.mutable_static_point()->set_x(world.x), out.mutable_static_point()->set_y(world.y);
  out.mutable_manipulated_point()->set_x(own.x), out.mutable_manipulated_point()->set_y(own.y);
  const auto& control = task_.proto.control();
  const double speed = control.nominal_speed_mm_s() > 0 ? control.nominal_speed_mm_s() : 5;
  const double period = control.control_period_s() > 0 ? control.control_period_s() : 0.032;
  out.set_residual_mm(speed * period + ev_->bounds().statics.sigma_mm + ev_->bounds().manipulated.sigma_mm);
  return out;
}

// The evaluator of an arc: the task's bounds, or those since the event that located the arc's
// start (PlanArc.localized), with the orientation held or not.
const Evaluator* Synthesis::EvaluatorFor(const PlanArc& arc, bool held) {
  if (!arc.has_localized()) return held ? held_.get() : ev_;
  const fmp::v1::Localization& l = arc.localized();
  const std::string key = l.SerializeAsString() + (held ? "h" : "f");
  auto it = localized_.find(key);
  if (it == localized_.end()) {
    uncertainty::Bounds b =
        ev_->bounds().Localized({l.static_point().x(), l.static_point().y()},
                                {l.manipulated_point().x(), l.manipulated_point().y()}, l.residual_mm());
    if (held) b = b.OrientationHeld();
    it = localized_.emplace(key, std::make_unique<Evaluator>(ev_->index().model(), b)).first;
  }
  return it->second.get();
}

// Whether the arc moves against the outward normal of every one of the contacts' faces (by more
// than the normals' turn under the uncertainty) at its start, middle and end.
bool Synthesis::ArrivesAgainst(const PlanArc& pa, int contact) const {
  if (!ev_) return false;
  const CellArc arc = CellArcOf(pa);
  const Config c = graph::AtArc(model_, arc, 1);
  const uncertainty::Vec3 t = ArcTangent(model_, arc, 1, rho_);
  const uncertainty::ContactFrame f = uncertainty::FrameOf(model_.contacts()[contact], {c.x, c.y}, c.phi, rho_);
  // In q (the turn included: a turning part can press a face its translation slides along).
  const double speed = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
  const double n = std::sqrt(f.N[0] * f.N[0] + f.N[1] * f.N[1] + f.N[2] * f.N[2]);
  return speed > 0 && n > 0 && (f.N[0] * t[0] + f.N[1] * t[1] + f.N[2] * t[2]) / n < -kAgainstNormal * speed;
}

bool Synthesis::MovesAgainst(const PlanArc& pa, const std::vector<int>& contacts) const {
  if (!ev_) return false;
  const CellArc arc = CellArcOf(pa);
  for (double s : {0.0, 0.5, 1.0}) {
    const Config c = graph::AtArc(model_, arc, s);
    const uncertainty::Vec3 t = ArcTangent(model_, arc, s, rho_);
    const double speed = std::hypot(t[0], t[1]);
    if (!(speed > 0)) return false;
    for (int k : contacts) {
      const uncertainty::ContactFrame f = uncertainty::FrameOf(model_.contacts()[k], {c.x, c.y}, c.phi, rho_);
      if (!(f.normal.x * t[0] + f.normal.y * t[1] < -kAgainstNormal * speed)) return false;
    }
  }
  return true;
}

// Arc-Evaluation, thesis 4.3.1, of a plan arc: its label, and for GUARDED and AMBIGUOUS the
// deciding configuration with motion-eval's line (its contacts and why).
void Synthesis::Evaluate(PlanArc* arc) {
  if (!ev_) return;  // the nominal plan
  for (const auto& r : options_.rejected) {
    if (RejectionKey(r.arc) != RejectionKey(*arc)) continue;
    arc->set_label(fmp::v1::ARC_LABEL_AMBIGUOUS);
    *arc->mutable_deciding() = arc->to();
    arc->set_evaluation(r.why);
    return;
  }
  const std::string key = arc->SerializeAsString();
  auto hit = evaluated_.find(key);
  if (hit != evaluated_.end()) {
    *arc = hit->second;
    ++stats_->reuses;
    return;
  }
  budget_.Charge(*ev_, CellArcOf(*arc), task_.path,
                 std::string(arc->space() == PlanArc::SPACE_FREE ? "an arc in prism " : "an arc on cell ") +
                     std::to_string(arc->cell()));
  const auto t0 = std::chrono::steady_clock::now();
  const Evaluator* by = EvaluatorFor(*arc, /*held=*/false);
  ArcVerdict v = by->ArcEvaluation(*arc, /*explain=*/false);
  double work = v.work;
  const double charged = budget_.last_charge();
  bool held = false;
  if (held_ && v.label != Label::kCompliant) {
    // The better label wins (COMPLIANT, GUARDED, AMBIGUOUS in that order); a tie of GUARDED
    // verdicts holds the orientation (the verdict is taken along the nominal arc, and under the
    // task's damping a guarded slide may turn M off it on the way: peg-in-hole's peg tipped 18
    // degrees sliding down the hole's wall). Between two AMBIGUOUS verdicts, the one decided further
    // along the arc (which tells more of what stands in the way).
    const Evaluator* h_ev = EvaluatorFor(*arc, /*held=*/true);
    ArcVerdict h = h_ev->ArcEvaluation(*arc, /*explain=*/false);
    work += h.work;
    if (static_cast<int>(h.label) < static_cast<int>(v.label) ||
        (h.label == Label::kGuarded && v.label == Label::kGuarded) ||
        (h.label == Label::kAmbiguous && v.label == Label::kAmbiguous && h.deciding_s > v.deciding_s))
      v = std::move(h), by = h_ev, held = true;
  }
  arc->set_orientation_held(held);
  budget_.Settle(charged, work);
  stats_->work += work;
  stats_->evaluation_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++stats_->evaluations;
  arc->set_label(ToArcLabel(v.label));
  if (v.deciding >= 0) {
    *arc->mutable_deciding() = ToConfiguration({v.decided.c.x, v.decided.c.y, v.decided.c.phi});
    std::string line = ArcVerdictText(*by, 0, *arc, v);
    while (!line.empty() && line.back() == '\n') line.pop_back();
    // "arc 0 free LABEL configurations N decided at ..." -> from "decided".
    size_t at = line.find("decided at");
    arc->set_evaluation(at == std::string::npos ? line : line.substr(at));
  }
  evaluated_.emplace(key, *arc);
}

// Find-Path(C-graph, n_i, n_g), thesis 4.3.2: Search-Graph, Arc-Evaluation of every arc of the
// path, removal of the AMBIGUOUS ones (graph arcs, connection arcs and direct arcs alike) and a
// new search, until a path has none (FREE) or no path is left; then the path with fewest
// ambiguous arcs (the first found among equals). At most options_.max_iterations rounds.
FoundPath Synthesis::FindPath(const graph::SubGraphIndex& g, const std::vector<Endpoint>& sources,
                              const std::vector<Endpoint>& targets, const std::vector<PlanArc>& direct, int patch,
                              const std::string& name) {
  graph::SearchGraph<graph::SubGraphIndex> search(g);
  std::vector<bool> source_live(sources.size(), true), target_live(targets.size(), true),
      direct_live(direct.size(), true);
  FoundPath best;
  for (int k = 1;; ++k) {
    if (k > options_.max_iterations) {
      plan_->set_iteration_cap_hit(true);
      if (plan_->iterations_size() > 0)
        plan_->mutable_iterations(plan_->iterations_size() - 1)
            ->set_note("stopped: --max-iterations " + std::to_string(options_.max_iterations) + " reached");
      break;
    }
    std::vector<std::pair<int, double>> s, t;
    std::vector<int> s_of, t_of;
    for (size_t j = 0; j < sources.size(); ++j)
      if (source_live[j]) s.push_back({sources[j].node, sources[j].cost()}), s_of.push_back(j);
    for (size_t j = 0; j < targets.size(); ++j)
      if (target_live[j]) t.push_back({targets[j].node, targets[j].cost()}), t_of.push_back(j);
    graph::SearchResult r = search.ShortestPath(s, t);
    int d = -1;
    for (size_t j = 0; j < direct.size(); ++j)
      if (direct_live[j] && (d < 0 || direct[j].cost() < direct[d].cost())) d = j;
    const bool take_direct = d >= 0 && (!r.found || direct[d].cost() <= r.cost);
    if (!take_direct && !r.found) break;
    // The path, with where each arc came from (to remove it): -2 - j direct, -1 connection.
    FoundPath p;
    p.found = true;
    std::vector<std::pair<char, int>> origin;  // ('d'|'s'|'g'|'t', index)
    if (take_direct)
      AddPathArc(direct[d], 'd', d, -1, -1, &p, &origin);
    else
      AddSearchedPath(g, r, sources[s_of[r.source]], s_of[r.source], targets[t_of[r.target]], t_of[r.target], &p,
                      &origin);
    auto* it = plan_->add_iterations();
    it->set_index(k);
    it->set_graph(name);
    it->set_patch(patch);
    MarkSupportLost(&p.arcs);
    for (size_t a = 0; a < p.arcs.size(); ++a) {
      Evaluate(&p.arcs[a]);
      it->add_path_graph_arcs(p.arcs[a].graph_arc());
      it->add_path_labels(p.arcs[a].label());
      if (!Ambiguous(p.arcs[a])) continue;
      ++p.ambiguous;
      auto [kind, j] = origin[a];
      if (kind == 'g') search.RemoveArc(j), it->add_removed_graph_arcs(j);
      if (kind == 's') source_live[j] = false;
      if (kind == 't') target_live[j] = false;
      if (kind == 'd') direct_live[j] = false;
      RecordRemoved(p.arcs[a], static_cast<int>(a), it);
    }
    it->set_cost(Cost(p.arcs));
    it->set_arcs(static_cast<int>(p.arcs.size()));
    it->set_ambiguous_arcs(p.ambiguous);
    if (!ev_) it->set_note("nominal path; its arcs are not evaluated under uncertainty (UNEVALUATED)");
    if (!best.found || p.ambiguous < best.ambiguous) best = p;
    if (p.ambiguous == 0) break;
  }
  return best;
}

void Synthesis::AddSearchedPath(const graph::SubGraphIndex& g, const graph::SearchResult& r, const Endpoint& src, int s,
                                const Endpoint& dst, int t, FoundPath* p,
                                std::vector<std::pair<char, int>>* origin) const {
  const bool contact_space = g.space() == graph::Space::kContact;
  if (src.arc) AddPathArc(*src.arc, 's', s, -1, src.node, p, origin);
  for (size_t a = 0; a < r.arcs.size(); ++a) {
    p->from_node.push_back(r.nodes[a]);
    p->to_node.push_back(r.nodes[a + 1]);
    if (contact_space) {
      p->arcs.push_back(ContactArc(r.arcs[a], r.forward[a]));
    } else {
      const int ga = r.arcs[a];
      const CellPoint from = g.FromAt(ga), to = g.ToAt(ga);
      p->arcs.push_back(FreeArc(g.arc(ga).cell, r.forward[a] ? from : to, r.forward[a] ? to : from, ga, g.cost(ga)));
    }
    origin->push_back({'g', r.arcs[a]});
  }
  if (dst.arc) AddPathArc(*dst.arc, 't', t, dst.node, -1, p, origin);
  p->nodes = r.nodes;
}

// The C-items closest to a configuration (Patch-Path-Synthesis step 1: "the middle configuration
// of a C-item closest to c_i"), closest first in q, at most options_.patch_candidates; the middle
// of a flat section (two flush contacts at a parallel orientation, Node.KIND_FLAT_MIDDLE) is a
// candidate like an item's middle, reached by a free move at that orientation. The thesis
// takes one of the prism that contains c_i; that prism may have none (a prism of open free
// space), so we take the closest anywhere and reach it by a free path (FreePath).
std::vector<Synthesis::Candidate> Synthesis::CandidateItems(const fmp::v1::Configuration& c) const {
  std::vector<Candidate> out;
  const fmp::v1::SubGraph& cc = graph_.cc();
  for (int n = 0; n < cc.nodes_size(); ++n) {
    const fmp::v1::Node& node = cc.nodes(n);
    const bool flat = node.kind() == fmp::v1::Node::KIND_FLAT_MIDDLE;
    if ((node.kind() != fmp::v1::Node::KIND_ITEM_MIDDLE && !flat) || node.cells_size() == 0) continue;
    int item = node.cells(0);
    Candidate cand{item, n, graph::QDistance({node.x(), node.y(), node.phi()}, FromConfiguration(c), rho_), flat};
    cand.isolated = Isolated({node.x(), node.y(), node.phi()});
    out.push_back(cand);
  }
  // Isolated contacts first (where a guarded move can only meet that contact), closest first.
  std::sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) {
    if (a.isolated != b.isolated) return a.isolated;
    return a.distance != b.distance ? a.distance < b.distance : a.item < b.item;
  });
  if (static_cast<int>(out.size()) > options_.patch_candidates) out.resize(options_.patch_candidates);
  return out;
}

// The straight motion from a to b at one orientation through free space (b may be a contact), as
// free arcs, one per prism it crosses: at a fixed orientation a prism's cell coordinates are affine
// in (x, y), so the segment leaves a prism where one of them reaches 0. nullopt where it meets an
// obstacle or crosses more than kMaxStraightPieces prisms.
std::optional<std::vector<PlanArc>> Synthesis::StraightFree(const geometry::Pose& a, const geometry::Pose& b) const {
  const double phi = a.phi_rad;
  auto at = [&](double t) { return Vec2{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)}; };
  auto coords = [&](int prism, double t) {
    const fmp::v1::CellPoint c = graph::PrismPoint(model_, graph::PrismCEdges(cs_, prism), at(t), phi);
    return std::array<double, 3>{c.alpha(), c.beta(), 1 - c.alpha() - c.beta()};
  };
  auto inside = [&](const std::array<double, 3>& w) {
    return w[0] >= -kInPrismSlack && w[1] >= -kInPrismSlack && w[2] >= -kInPrismSlack;
  };
  std::vector<PlanArc> out;
  double t = 0;
  int previous = -1;
  for (int piece = 0; piece < kMaxStraightPieces; ++piece) {
    // The prism holding the segment just after t (not the one it just left).
    const Vec2 probe = at(std::min(1.0, t + kStraightProbe));
    int prism = -1;
    for (int p : index_.Locate(probe.x, probe.y, phi).prisms)
      if (p != previous && inside(coords(p, t))) prism = p;
    if (prism < 0) return std::nullopt;
    const std::array<double, 3> w0 = coords(prism, t), w1 = coords(prism, 1);
    double exit = 1;
    for (int k = 0; k < 3; ++k)
      if (w1[k] < -kInPrismSlack && w0[k] > w1[k]) exit = std::min(exit, t + (1 - t) * w0[k] / (w0[k] - w1[k]));
    const Vec2 p0 = at(t), p1 = at(exit);
    const auto& cedges = graph::PrismCEdges(cs_, prism);
    out.push_back(
        FreeArc(prism, graph::PrismPoint(model_, cedges, p0, phi), graph::PrismPoint(model_, cedges, p1, phi), -1));
    if (exit >= 1) return out;
    if (!(exit > t)) return std::nullopt;
    t = exit;
    previous = prism;
  }
  return std::nullopt;
}

bool Synthesis::Isolated(const Config& c) const {
  if (!ev_) return false;
  std::vector<int> here = ev_->locator().At(c);
  std::sort(here.begin(), here.end());
  for (int k : ev_->index().CompatibleContacts({c.x, c.y, c.phi}))
    if (!std::binary_search(here.begin(), here.end(), ev_->index().contacts()[k].id)) return false;
  return true;
}

std::optional<Synthesis::Approach> Synthesis::ApproachOf(const Candidate& cand) const {
  if (!ev_ || cand.node < 0) return std::nullopt;
  const fmp::v1::Node& n = graph_.cc().nodes(cand.node);
  const int contact = cs_.items(cand.item).contact();
  const cspace::ContactDef& def = model_.contacts()[contact];
  if (def.proto.type() == fmp::v1::Contact::TYPE_BOUND) return std::nullopt;
  const uncertainty::ContactFrame frame = uncertainty::FrameOf(def, {n.x(), n.y()}, n.phi(), rho_);
  // The contact's own reach (its CCD radius) sets how far out the descent starts.
  double reach = 0;
  for (int k = 0; k < static_cast<int>(ev_->index().contacts().size()); ++k)
    if (ev_->index().contacts()[k].id == contact) reach = std::max(reach, ev_->index().Radius(k));
  if (!(reach > 0)) return std::nullopt;
  const geometry::Pose node{n.x(), n.y(), n.phi()};
  for (double factor : kApproachHeights) {
    const double d = factor * reach;
    const geometry::Pose above{n.x() + d * frame.normal.x, n.y() + d * frame.normal.y, n.phi()};
    if (above.x < task_.x_min || above.x > task_.x_max || above.y < task_.y_min || above.y > task_.y_max) continue;
    if (io::CheckPlacementExact(task_, above).state != io::PlacementCheck::State::kFree) continue;
    std::optional<std::vector<PlanArc>> descent = StraightFree(above, node);
    if (!descent) continue;
    Approach out;
    out.prism = descent->front().cell();
    out.above = descent->front().from_at();
    out.descent = std::move(*descent);
    return out;
  }
  return std::nullopt;
}

// Connection arcs between a point of a prism and every Cf-node of that prism (Path-Synthesis step
// 1; we connect to all of them and let the search choose, which gives the minimum over the
// thesis' closest node too).
std::vector<Endpoint> Synthesis::Connections(int prism, const CellPoint& at, bool outgoing) const {
  std::vector<Endpoint> out;
  const graph::SubGraphIndex& cf = graphs_.cf();
  for (int n : cf.CellNodes(prism)) {
    const CellPoint node_at = cf.At(n, prism);
    PlanArc arc = outgoing ? FreeArc(prism, at, node_at, -1) : FreeArc(prism, node_at, at, -1);
    // The point is the node itself: the search starts (ends) there, with no arc.
    if (arc.cost() <= kSameConfigurationMm)
      out.push_back({n, std::nullopt});
    else
      out.push_back({n, arc});
  }
  return out;
}

// A contact arc of item `item` between two of its points, not a graph arc; flat (KIND_FLAT, both
// contacts kept) when flat_contacts are given.
PlanArc Synthesis::ItemConnection(int item, const CellPoint& from, const CellPoint& to,
                                  const google::protobuf::RepeatedField<int>& flat_contacts) const {
  PlanArc pa;
  pa.set_space(PlanArc::SPACE_CONTACT);
  pa.set_kind(flat_contacts.empty() ? fmp::v1::Arc::KIND_IN_CELL : fmp::v1::Arc::KIND_FLAT);
  pa.set_graph_arc(-1);
  pa.set_cell(item);
  for (int e : cs_.items(item).cedges()) *pa.add_cedges() = cs_.cedges(e);
  *pa.mutable_flat_contacts() = flat_contacts;
  *pa.mutable_from_at() = from;
  *pa.mutable_to_at() = to;
  CellArc arc = CellArcOf(pa);
  *pa.mutable_from() = ToConfiguration(graph::AtArc(model_, arc, 0));
  *pa.mutable_to() = ToConfiguration(graph::AtArc(model_, arc, 1));
  pa.set_cost(graph::ArcLength(model_, arc, rho_));
  pa.set_label(fmp::v1::ARC_LABEL_UNEVALUATED);
  return pa;
}

CellPoint Synthesis::ContactAt(int node, int item) const {
  const fmp::v1::Node& n = graph_.cc().nodes(node);
  for (int k = 0; k < n.cells_size(); ++k)
    if (n.cells(k) == item) return graph::NodeCellPoint(index_, graph::Space::kContact, n, k);
  throw std::logic_error("plan-synth: Cc-node " + std::to_string(node) + " is not in item " + std::to_string(item));
}

// The flat Cc-arcs (KIND_FLAT) whose segment holds the configuration c.
std::vector<int> Synthesis::FlatArcsThrough(const Config& c) const {
  std::vector<int> out;
  const fmp::v1::SubGraph& cc = graph_.cc();
  for (int a = 0; a < cc.arcs_size(); ++a) {
    const fmp::v1::Arc& ga = cc.arcs(a);
    const fmp::v1::Node &p = cc.nodes(ga.from()), &q = cc.nodes(ga.to());
    if (ga.kind() != fmp::v1::Arc::KIND_FLAT || p.phi() != c.phi) continue;
    const Config cp{p.x(), p.y(), p.phi()}, cq{q.x(), q.y(), q.phi()};
    if (graph::QDistance(cp, c, rho_) + graph::QDistance(c, cq, rho_) <=
        graph::QDistance(cp, cq, rho_) + kSameConfigurationMm)
      out.push_back(a);
  }
  return out;
}

// Contact arcs between a configuration on C-items and every Cc-node of those items (none when it
// lies in free space): none when it is a Cc-node itself (the search starts or ends there); on a
// flat section, flat arcs to the ends of the flat arc that holds it, and no in-item arc along it.
std::vector<Endpoint> Synthesis::ContactConnections(const geometry::Pose& pose, bool outgoing) const {
  std::vector<Endpoint> out;
  cspace::CSpaceIndex::Location loc = index_.Locate(pose.x, pose.y, pose.phi_rad);
  if (loc.kind != cspace::CSpaceIndex::Location::Kind::kContact) return out;
  const fmp::v1::SubGraph& cc = graph_.cc();
  const Config here{pose.x, pose.y, pose.phi_rad};
  for (int n = 0; n < cc.nodes_size(); ++n)
    if (graph::QDistance({cc.nodes(n).x(), cc.nodes(n).y(), cc.nodes(n).phi()}, here, rho_) <= kSameConfigurationMm)
      out.push_back({n, std::nullopt});
  if (!out.empty()) return out;
  const std::vector<int> flat = FlatArcsThrough(here);
  for (int a : flat) {
    const fmp::v1::Arc& ga = cc.arcs(a);
    CellPoint at = graph::ItemPoint(model_, graph::ItemCEdges(cs_, ga.cell()), {pose.x, pose.y}, pose.phi_rad);
    for (const auto& [node, end] : {std::make_pair(ga.from(), ContactAt(ga.from(), ga.cell())),
                                    std::make_pair(ga.to(), ContactAt(ga.to(), ga.cell()))})
      out.push_back({node, outgoing ? ItemConnection(ga.cell(), at, end, ga.flat_contacts())
                                    : ItemConnection(ga.cell(), end, at, ga.flat_contacts())});
  }
  for (int item : loc.items) {
    std::vector<cspace::CEdgeDef> cedges = graph::ItemCEdges(cs_, item);
    CellPoint at = graph::ItemPoint(model_, cedges, {pose.x, pose.y}, pose.phi_rad);
    if (!std::isfinite(at.alpha())) continue;
    for (int n = 0; n < cc.nodes_size(); ++n)
      for (int c = 0; c < cc.nodes(n).cells_size(); ++c) {
        if (cc.nodes(n).cells(c) != item) continue;
        if (!flat.empty() && IsFlatNode(cc.nodes(n)) && cc.nodes(n).phi() == pose.phi_rad) continue;
        const CellPoint node_at = graph::NodeCellPoint(index_, graph::Space::kContact, cc.nodes(n), c);
        out.push_back({n, outgoing ? ItemConnection(item, at, node_at, {}) : ItemConnection(item, node_at, at, {})});
      }
  }
  return out;
}

// Find-Path over the Cf-graph between two points of prisms (each possibly a Cf-node itself:
// from_node, to_node >= 0), with the direct arc when they share a prism.
FoundPath Synthesis::FreePath(int from_prism, const CellPoint& from, int from_node, int to_prism, const CellPoint& to,
                              int to_node, int patch, const std::string& name) {
  std::vector<Endpoint> sources = Connections(from_prism, from, true), targets = Connections(to_prism, to, false);
  if (from_node >= 0) sources.push_back({from_node, std::nullopt});
  if (to_node >= 0) targets.push_back({to_node, std::nullopt});
  std::vector<PlanArc> direct;
  if (from_prism == to_prism) direct.push_back(FreeArc(from_prism, from, to, -1));
  return FindPath(graphs_.cf(), sources, targets, direct, patch, name);
}

// Patch-Path-Synthesis(c_pi, c_pg), thesis 4.3.2, for the ambiguous run path[first..last]: for
// each pair of candidate C-items (closest to c_pi, closest to c_pg), free arcs from c_pi into
// contact at the entry item's middle ("Cf-in"), Find-Path over the Cc-graph to the exit item's
// middle ("Cc"), free arcs out to c_pg ("Cf-out"); each of them an arc evaluated like any other.
// Every patch tried is recorded; the first whose every arc is non-ambiguous is returned (none:
// nullopt).
// A candidate's Cc-node as a point of the prism of its item.
std::pair<int, CellPoint> Synthesis::ItemPoint(const Candidate& c) const {
  const fmp::v1::Node& n = graph_.cc().nodes(c.node);
  const int prism = cs_.items(c.item).prism();
  return {prism, graph::PrismPoint(model_, graph::PrismCEdges(cs_, prism), {n.x(), n.y()}, n.phi())};
}

// The move into contact at candidate e from the start of path arc `first`: a free path to a point
// straight out from the candidate, then the straight guarded descent onto it; or, where there is
// none (or it is ambiguous), a free path to it directly, whichever has fewer ambiguous arcs.
FoundPath Synthesis::MoveIntoContact(const Candidate& e, const FoundPath& path, int first, int index) {
  const PlanArc& a0 = path.arcs[first];
  FoundPath into;
  std::optional<Approach> approach = ApproachOf(e);
  if (approach) {
    into =
        FreePath(a0.cell(), a0.from_at(), path.from_node[first], approach->prism, approach->above, -1, index, "Cf-in");
    if (into.found)
      for (PlanArc descent : approach->descent) {
        Evaluate(&descent);
        into.ambiguous += Ambiguous(descent);
        into.arcs.push_back(descent);
      }
  }
  if (!approach || !into.found || into.ambiguous > 0) {
    auto [prism, at] = ItemPoint(e);
    FoundPath direct = FreePath(a0.cell(), a0.from_at(), path.from_node[first], prism, at, -1, index, "Cf-in");
    if (!into.found || (direct.found && direct.ambiguous < into.ambiguous)) into = direct;
  }
  return into;
}

// Why a patch with entry e and exit x was not made, for Patch.result (PatchFailures counts these).
std::string Synthesis::PatchFailure(const FoundPath& in, const FoundPath& out, const Candidate& e, const Candidate& x) {
  if (!in.found) return "no free path into contact at item " + std::to_string(e.item);
  if (!out.found) return "no free path out of contact from item " + std::to_string(x.item);
  if (in.ambiguous > 0)
    return "rejected: the move into contact at item " + std::to_string(e.item) + " has " +
           std::to_string(in.ambiguous) + " ambiguous arcs (Cc-graph not searched)";
  if (out.ambiguous > 0)
    return "rejected: the move out of contact from item " + std::to_string(x.item) + " has " +
           std::to_string(out.ambiguous) + " ambiguous arcs (Cc-graph not searched)";
  return "no path in the Cc-graph from item " + std::to_string(e.item) + " to item " + std::to_string(x.item);
}

std::optional<std::vector<PlanArc>> Synthesis::PatchPathSynthesis(const FoundPath& path, int first, int last, int run) {
  const PlanArc& a0 = path.arcs[first];
  const PlanArc& a1 = path.arcs[last];
  // A run that starts at an initial configuration in contact (ends at a goal in contact) starts
  // (ends) the patch there, in contact: its one candidate is the configuration itself (item -1).
  const bool from_contact = first == 0 && !contact_initial_.empty();
  const bool to_contact = last + 1 == static_cast<int>(path.arcs.size()) && !contact_goal_.empty();
  const std::vector<Candidate> entries = from_contact ? std::vector<Candidate>{{-1, -1, 0}} : CandidateItems(a0.from());
  const std::vector<Candidate> exits = to_contact ? std::vector<Candidate>{{-1, -1, 0}} : CandidateItems(a1.to());
  std::map<int, FoundPath> into, out_of;  // by candidate index, computed once
  for (size_t i = 0; i < entries.size(); ++i)
    for (size_t j = 0; j < exits.size(); ++j) {
      const Candidate& e = entries[i];
      const Candidate& x = exits[j];
      const int index = plan_->patches_size();
      auto* rec = plan_->add_patches();
      rec->set_run(run);
      rec->set_first_arc(first);
      rec->set_last_arc(last);
      rec->set_entry_item(e.item);
      rec->set_exit_item(x.item);
      rec->set_entry_flat(e.flat);
      rec->set_exit_flat(x.flat);
      if (from_contact) {
        into[i].found = true;
      } else if (!into.count(i)) {
        into[i] = MoveIntoContact(e, path, first, index);
      }
      if (to_contact) {
        out_of[j].found = true;
      } else if (!out_of.count(j)) {
        auto [prism, at] = ItemPoint(x);
        out_of[j] = FreePath(prism, at, -1, a1.cell(), a1.to_at(), path.to_node[last], index, "Cf-out");
      }
      const FoundPath& in = into[i];
      const FoundPath& out = out_of[j];
      FoundPath cc;
      if (in.found && out.found && in.ambiguous == 0 && out.ambiguous == 0)
        cc = FindPath(graphs_.cc(), from_contact ? contact_initial_ : std::vector<Endpoint>{{e.node, std::nullopt}},
                      to_contact ? contact_goal_ : std::vector<Endpoint>{{x.node, std::nullopt}}, {}, index, "Cc");
      rec = plan_->mutable_patches(index);
      if (!in.found || !out.found || !cc.found) {
        rec->set_ambiguous_arcs(-1);
        rec->set_result(PatchFailure(in, out, e, x));
        continue;
      }
      if (cc.arcs.empty() && !from_contact && !to_contact) {
        // Into contact and straight out again at the same node: no motion through contact space.
        rec->set_ambiguous_arcs(-1);
        rec->set_result("rejected: no Cc-arc between item " + std::to_string(e.item) + " and item " +
                        std::to_string(x.item) + " (into contact and out again at once)");
        continue;
      }
      std::vector<PlanArc> arcs = in.arcs;
      arcs.insert(arcs.end(), cc.arcs.begin(), cc.arcs.end());
      arcs.insert(arcs.end(), out.arcs.begin(), out.arcs.end());
      const int ambiguous = CountAmbiguous(arcs);
      rec->set_arcs(static_cast<int>(arcs.size()));
      rec->set_ambiguous_arcs(ambiguous);
      rec->set_cost(Cost(arcs));
      if (ambiguous == 0) {
        rec->set_accepted(true);
        rec->set_guaranteed(true);
        rec->set_result("accepted: every arc COMPLIANT or GUARDED");
        for (PlanArc& a : arcs) a.set_patch(index);
        return arcs;
      }
      std::string which;
      for (const PlanArc& a : cc.arcs)
        if (Ambiguous(a))
          which +=
              std::string(which.empty() ? "" : "; ") + "Cc arc " + std::to_string(a.graph_arc()) + " " + a.evaluation();
      rec->set_result("rejected: " + std::to_string(ambiguous) + " ambiguous arcs in the Cc-graph path: " + which);
    }
  return std::nullopt;
}

// The arcs of an ambiguous run with the configurations that decided them.
std::string RunText(const FoundPath& path, int first, int last) {
  std::string out;
  for (int k = first; k <= last; ++k) {
    const PlanArc& a = path.arcs[k];
    out += std::string(k > first ? "; " : "") +
           (a.graph_arc() < 0 ? "connection arc" : "Cf arc " + std::to_string(a.graph_arc())) + " in prism " +
           std::to_string(a.cell()) + " AMBIGUOUS " + a.evaluation();
  }
  return out;
}

// Why the patches tried for a run (Plan.patches from `first`) failed, counted by stage.
std::string Synthesis::PatchFailures(int first) const {
  int in = 0, out = 0, cc = 0, none = 0;
  for (int p = first; p < plan_->patches_size(); ++p) {
    const std::string& r = plan_->patches(p).result();
    if (r.find("move into contact") != std::string::npos)
      ++in;
    else if (r.find("move out of contact") != std::string::npos)
      ++out;
    else if (r.find("Cc-graph path") != std::string::npos)
      ++cc;
    else
      ++none;
  }
  const int tried = plan_->patches_size() - first;
  if (tried == 0) return "no C-item to patch through";
  return std::to_string(tried) + " patches tried: " + std::to_string(in) + " with an ambiguous move into contact, " +
         std::to_string(out) + " with an ambiguous move out of contact, " + std::to_string(cc) +
         " with ambiguous arcs in the Cc-graph, " + std::to_string(none) + " without a path";
}

// Find-Patches(P, N), thesis 4.3.2, as DESIGN.md section 8 reads it: scan the maximal runs of
// ambiguous arcs once, patch each, return after the loop. A run no patch fixes stays in the path
// as it is (AMBIGUOUS) and the result is NON-GUARANTEED.
std::vector<PlanArc> Synthesis::FindPatches(const FoundPath& path, bool* guaranteed, std::string* unfixed) {
  std::vector<PlanArc> out;
  *guaranteed = true;
  const int n = static_cast<int>(path.arcs.size());
  int run = 0;
  int floor = 0;  // the first path arc a patch may replace: after the previous run
  for (int i = 0; i < n;) {
    if (!Ambiguous(path.arcs[i])) {
      out.push_back(path.arcs[i++]);
      continue;
    }
    int z = i;
    while (z + 1 < n && Ambiguous(path.arcs[z + 1])) ++z;
    const int first_patch = plan_->patches_size();
    // The patch replaces the run; where none is found for it because every move into (out of)
    // contact from the run's start (to its end) is ambiguous, it replaces one more path arc before
    // (after) the run and tries again, up to kPatchWidenArcs times: the run's ends may lie too close
    // to the parts for any move into or out of contact there to be non-ambiguous, and widened to the
    // path's last arc a patch ends at a contact goal in contact.
    std::optional<std::vector<PlanArc>> patch;
    int start = i, end = z;
    for (int w = 0; w <= kPatchWidenArcs; ++w) {
      const int tried = plan_->patches_size();
      patch = PatchPathSynthesis(path, start, end, run);
      if (patch) break;
      bool into_failed = false, out_failed = false;
      for (int p = tried; p < plan_->patches_size(); ++p) {
        const std::string& r = plan_->patches(p).result();
        into_failed |= r.find("into contact") != std::string::npos;
        out_failed |= r.find("out of contact") != std::string::npos;
      }
      if (into_failed && start > floor)
        --start;
      else if (out_failed && end + 1 < n)
        ++end;
      else
        break;
    }
    if (patch) {
      out.resize(out.size() - (i - start));
      z = end;  // the arcs after the run it replaced too
      const int at = static_cast<int>(out.size());
      out.insert(out.end(), patch->begin(), patch->end());
      auto* rec = plan_->mutable_patches(plan_->patches_size() - 1);
      rec->set_plan_first_arc(at);
      rec->set_plan_last_arc(static_cast<int>(out.size()) - 1);
    } else {
      *guaranteed = false;
      *unfixed += std::string(unfixed->empty() ? "" : "; ") + "plan arcs " + std::to_string(out.size()) + "-" +
                  std::to_string(out.size() + z - i) + " (" + RunText(path, i, z) + "): " + PatchFailures(first_patch);
      for (int k = i; k <= z; ++k) out.push_back(path.arcs[k]);
    }
    i = z + 1;
    floor = i;
    ++run;
  }
  return out;
}

std::string Synthesis::NonFeasibleExplanation(const std::vector<Anchor>& starts,
                                              const std::vector<Anchor>& goals) const {
  const fmp::v1::SubGraph& cf = graph_.cf();
  graph::SearchGraph<graph::SubGraphIndex> search(graphs_.cf());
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
    return "component " + std::to_string(c->second) + " (" + std::to_string(prisms_of[c->second].size()) + " prisms)";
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
  return why.str();
}

// A free goal reached by free arcs only is reached where the robot believes it is: nothing is
// touched on the way, so nothing tells it where the goal lies in the world (Estimate-parameters
// has no contact to fit). The world's goal is the nominal one carried with its static object and
// seen through M's grip and the position sensing, so it lies up to eps_pr + eps_s + eps_m from
// there (every translation aligned: a world the declaration allows; the rotations' levers only add
// to it) and turned up to eps_phir plus the largest rigid turns of the carrier and of M in the
// grip (io::PartDeviation::RigidTurnRad; of the carrier, the least over the static objects, which
// ever carries the goal). Where either exceeds the goal's tolerance, a set of worlds of positive
// measure misses the goal: the plan is no promise (DESIGN.md section 6). Empty when it is.
std::string Synthesis::UnlearnedGoalExplanation() const {
  if (!ev_ || task_.goal_in_contact) return "";
  const uncertainty::Bounds& b = ev_->bounds();
  const io::GoalTolerance& tol = ev_->goal_tolerance();
  double carrier_turn = task_.statics.empty() ? 0 : INFINITY;
  for (const auto& s : task_.statics)
    carrier_turn = std::min(carrier_turn, b.statics.RigidTurnRad(io::VertexRadius(s.ring)));
  const double m_turn = b.manipulated.RigidTurnRad(io::VertexRadius(task_.manipulated.ring));
  const double mm = b.eps_pr_mm + b.statics.eps_mm + b.manipulated.eps_mm;
  const double rad = b.eps_phir_rad + carrier_turn + m_turn;
  if (mm <= tol.mm && rad <= tol.rad) return "";
  const double deg = 180 / M_PI;
  std::ostringstream why;
  why << "the goal is free and the plan touches nothing before it, so it is reached where the robot believes it "
         "is; in the world the goal lies up to "
      << Fmt("%.4g", mm) << " mm (eps_pr " << Fmt("%.4g", b.eps_pr_mm) << " + eps_s " << Fmt("%.4g", b.statics.eps_mm)
      << " + eps_m " << Fmt("%.4g", b.manipulated.eps_mm) << ") and " << Fmt("%.4g", rad * deg) << " deg (eps_phir "
      << Fmt("%.4g", b.eps_phir_rad * deg) << " + the static object's turn " << Fmt("%.4g", carrier_turn * deg)
      << " + M's turn in the grip " << Fmt("%.4g", m_turn * deg) << ") from there, beyond its tolerance of "
      << Fmt("%.4g", tol.mm) << " mm and " << Fmt("%.4g", tol.rad * deg)
      << " deg; a contact goal (goal_in_contact: M seated against the edges it touches there), or a tolerance of at "
         "least "
      << Fmt("%.4g", std::max(mm, tol.mm)) << " mm and " << Fmt("%.4g", std::max(rad, tol.rad) * deg)
      << " deg (control.goal_tolerance_mm, goal_tolerance_deg), would make the goal one a plan can promise";
  return why.str();
}

// Path-Synthesis(c_i, c_g), thesis 4.3.2.
void Synthesis::Run() {
  plan_->mutable_task()->CopyFrom(cs_.task());
  plan_->set_rho_mm_per_rad(rho_);
  plan_->set_evaluated(ev_ != nullptr);
  plan_->set_max_iterations(options_.max_iterations);
  plan_->set_patch_candidates(options_.patch_candidates);
  plan_->set_uncertainty_scale(options_.uncertainty_scale);
  plan_->set_cspace_prisms(cs_.prisms_size());
  plan_->set_cspace_items(cs_.items_size());
  plan_->set_cspace_cedges(cs_.cedges_size());
  const std::vector<Anchor> starts = Connect(task_, index_, task_.initial, "initial");
  const std::vector<Anchor> goals = Connect(task_, index_, task_.goal, "goal");
  contact_initial_ = ContactConnections(task_.initial, true);
  contact_goal_ = ContactConnections(task_.goal, false);
  // A contact goal is every configuration of it within its tolerance (M seated anywhere the user
  // accepts): the Cc-nodes there are goals as well as the goal itself.
  if (ev_ && task_.goal_in_contact)
    for (int n = 0; n < graph_.cc().nodes_size(); ++n) {
      const fmp::v1::Node& node = graph_.cc().nodes(n);
      if (ev_->AtContactGoal({node.x(), node.y(), node.phi()}) &&
          std::none_of(contact_goal_.begin(), contact_goal_.end(),
                       [&](const Endpoint& e) { return e.node == n && !e.arc; }))
        contact_goal_.push_back({n, std::nullopt});
    }
  // Step 1: connection arcs from the anchors to the Cf-nodes of their prisms, and a direct arc
  // where an initial and a goal prism coincide.
  std::vector<Endpoint> sources, targets;
  for (const Anchor& a : starts)
    for (Endpoint& e : Connections(a.prism, a.at, true)) sources.push_back(std::move(e));
  for (const Anchor& a : goals)
    for (Endpoint& e : Connections(a.prism, a.at, false)) targets.push_back(std::move(e));
  std::vector<PlanArc> direct;
  for (const Anchor& s : starts)
    for (const Anchor& g : goals)
      if (s.prism == g.prism) direct.push_back(FreeArc(s.prism, s.at, g.at, -1));
  // Steps 2-3: Find-Path over the Cf-graph.
  FoundPath path = FindPath(graphs_.cf(), sources, targets, direct, -1, "Cf");
  if (!path.found) {
    plan_->set_flag(fmp::v1::PLAN_FLAG_NON_FEASIBLE);
    plan_->set_initial_cell(starts[0].prism);
    plan_->set_goal_cell(goals[0].prism);
    plan_->set_explanation(NonFeasibleExplanation(starts, goals));
    if (plan_->iterations_size() == 0) plan_->add_iterations()->set_index(1);
    auto* last = plan_->mutable_iterations(plan_->iterations_size() - 1);
    if (last->note().empty()) last->set_note("no path in the Cf-graph");
    return;
  }
  plan_->set_initial_cell(path.arcs.front().cell());
  plan_->set_goal_cell(path.arcs.back().cell());
  for (int n : path.nodes) plan_->add_cf_nodes(n);
  std::vector<PlanArc> arcs = path.arcs;
  plan_->set_flag(fmp::v1::PLAN_FLAG_FREE);
  if (path.ambiguous == 0) {
    const std::string unlearned = UnlearnedGoalExplanation();
    if (!unlearned.empty()) {
      plan_->set_flag(fmp::v1::PLAN_FLAG_NON_GUARANTEED);
      plan_->set_explanation(unlearned);
    }
  }
  // Step 4: Find-Patches when the path has ambiguous arcs.
  if (path.ambiguous > 0) {
    bool guaranteed = false;
    std::string unfixed;
    arcs = FindPatches(path, &guaranteed, &unfixed);
    plan_->set_flag(guaranteed ? fmp::v1::PLAN_FLAG_GUARANTEED : fmp::v1::PLAN_FLAG_NON_GUARANTEED);
    if (!guaranteed)
      plan_->set_explanation(
          "no free path without ambiguous arcs, and no patch through contact space made every "
          "arc of these runs non-ambiguous: " +
          unfixed);
  }
  for (const PlanArc& a : arcs) *plan_->add_arcs() = a;
  plan_->set_cost(Cost(arcs));
}

std::string LabelText(fmp::v1::ArcLabel l) {
  std::string s = fmp::v1::ArcLabel_Name(l);
  return s.substr(std::string("ARC_LABEL_").size());
}

std::string FlagText(fmp::v1::PlanFlag f) {
  std::string s = fmp::v1::PlanFlag_Name(f).substr(std::string("PLAN_FLAG_").size());
  std::replace(s.begin(), s.end(), '_', '-');
  return s;
}

void ExplainIterations(const fmp::v1::Plan& plan, int patch, const std::string& indent, std::ostringstream& out) {
  for (const auto& it : plan.iterations()) {
    if (it.patch() != patch) continue;
    out << indent << it.graph() << " iteration " << it.index() << ": ";
    if (it.arcs() == 0 && it.path_graph_arcs_size() == 0) {
      out << (it.note().empty() ? "no path" : it.note()) << "\n";
      continue;
    }
    out << it.arcs() << " arcs, cost " << Fmt("%.3f", it.cost()) << " mm, " << it.ambiguous_arcs() << " ambiguous\n";
    out << indent << "  path:";
    for (int k = 0; k < it.path_graph_arcs_size(); ++k)
      out << " " << (it.path_graph_arcs(k) < 0 ? std::string("conn") : std::to_string(it.path_graph_arcs(k))) << "="
          << LabelText(it.path_labels(k)).substr(0, 1);
    out << "\n";
    for (const auto& rm : it.removed())
      out << indent << "  removed path arc " << rm.path_arc() << " ("
          << (rm.graph_arc() < 0 ? std::string("connection arc")
                                 : it.graph() + " arc " + std::to_string(rm.graph_arc()))
          << ", cell " << rm.cell() << "): " << rm.why() << "\n";
    if (!it.note().empty()) out << indent << "  " << it.note() << "\n";
  }
}

}  // namespace

PlanArc CcPlanArc(const cspace::CSpaceIndex& index, const graph::SubGraphIndex& cc, int graph_arc, bool forward) {
  const fmp::v1::CSpace& cs = index.cspace();
  const graph::ArcInfo ga = cc.arc(graph_arc);
  PlanArc pa;
  pa.set_space(PlanArc::SPACE_CONTACT);
  pa.set_kind(ga.kind);
  pa.set_graph_arc(graph_arc);
  pa.set_cell(ga.cell);
  if (ga.kind == fmp::v1::Arc::KIND_ALONG_CEDGE)
    *pa.add_cedges() = cs.cedges(ga.cell);
  else
    for (int e : cs.items(ga.cell).cedges()) *pa.add_cedges() = cs.cedges(e);
  if (ga.written >= 0) *pa.mutable_flat_contacts() = cc.proto().arcs(ga.written).flat_contacts();
  const CellPoint from = cc.FromAt(graph_arc), to = cc.ToAt(graph_arc);
  *pa.mutable_from_at() = forward ? from : to;
  *pa.mutable_to_at() = forward ? to : from;
  CellArc arc = CellArcOf(pa);
  *pa.mutable_from() = ToConfiguration(graph::AtArc(index.model(), arc, 0));
  *pa.mutable_to() = ToConfiguration(graph::AtArc(index.model(), arc, 1));
  pa.set_cost(cc.cost(graph_arc));
  pa.set_label(fmp::v1::ARC_LABEL_UNEVALUATED);
  return pa;
}

std::string RejectionKey(const fmp::v1::PlanArc& arc) {
  fmp::v1::PlanArc k;
  k.set_space(arc.space());
  k.set_kind(arc.kind());
  k.set_cell(arc.cell());
  k.set_graph_arc(arc.graph_arc());
  *k.mutable_from_at() = arc.from_at();
  *k.mutable_to_at() = arc.to_at();
  return k.SerializeAsString();
}

fmp::v1::Plan PathSynthesis(const io::TaskModel& task, const cspace::CSpaceIndex& index, const fmp::v1::Graph& graph,
                            const Evaluator& ev, const SynthesisOptions& options, SynthesisStats* stats,
                            EvaluationCache* cache) {
  fmp::v1::Plan plan;
  Synthesis(task, index, graph, &ev, options, &plan, stats, cache).Run();
  io::RequireFinite(plan, "plan-synth", task.path);
  return plan;
}

fmp::v1::Plan SynthesizeNominal(const io::TaskModel& task, const cspace::CSpaceIndex& index,
                                const fmp::v1::Graph& graph) {
  fmp::v1::Plan plan;
  SynthesisOptions options;
  options.max_iterations = 1;
  Synthesis(task, index, graph, nullptr, options, &plan, nullptr).Run();
  io::RequireFinite(plan, "plan-synth", task.path);
  return plan;
}

std::string ExplainPlan(const fmp::v1::Plan& plan) {
  std::ostringstream out;
  out << "plan: " << FlagText(plan.flag()) << ", " << plan.arcs_size() << " arcs, cost " << Fmt("%.3f", plan.cost())
      << " mm\n";
  out << "settings: uncertainty scale " << Fmt("%g", plan.uncertainty_scale()) << ", max iterations "
      << plan.max_iterations() << (plan.iteration_cap_hit() ? " (HIT: some search stopped there)" : "")
      << ", patch candidates " << plan.patch_candidates() << (plan.evaluated() ? "" : ", arcs not evaluated") << "\n";
  out << "Find-Path over the Cf-graph (thesis 4.3.2):\n";
  ExplainIterations(plan, -1, "  ", out);
  if (plan.patches_size() > 0) out << "Find-Patches:\n";
  for (int p = 0; p < plan.patches_size(); ++p) {
    const auto& pt = plan.patches(p);
    out << "  patch " << p << " for run " << pt.run() << " (path arcs " << pt.first_arc() << "-" << pt.last_arc()
        << "): into " << (pt.entry_flat() ? "the flat section of item " : "item ") << pt.entry_item()
        << ", Cc-graph, out of " << (pt.exit_flat() ? "the flat section of item " : "item ") << pt.exit_item() << ": ";
    if (pt.ambiguous_arcs() >= 0) out << pt.arcs() << " arcs, cost " << Fmt("%.3f", pt.cost()) << " mm; ";
    out << pt.result() << "\n";
    ExplainIterations(plan, p, "    ", out);
  }
  out << "final path:\n";
  for (int a = 0; a < plan.arcs_size(); ++a) {
    const auto& pa = plan.arcs(a);
    out << "  arc " << a << " " << (pa.space() == PlanArc::SPACE_FREE ? "free    prism " : "contact ")
        << (pa.space() == PlanArc::SPACE_FREE             ? ""
            : pa.kind() == fmp::v1::Arc::KIND_ALONG_CEDGE ? "cedge "
                                                          : "item ")
        << pa.cell() << (pa.kind() == fmp::v1::Arc::KIND_FLAT ? " flat" : "") << " " << LabelText(pa.label()) << " to "
        << ConfigText(pa.to());
    if (pa.has_patch()) out << " [patch " << pa.patch() << "]";
    if (pa.orientation_held()) out << " (orientation held)";
    if (!pa.evaluation().empty()) out << ": " << pa.evaluation();
    out << "\n";
  }
  if (plan.confirmation().worlds() > 0) {
    const auto& c = plan.confirmation();
    out << "confirmation: " << FlagText(c.model_flag()) << " by the model; " << c.successes() << " of " << c.judged()
        << " sampled worlds succeeded (" << c.worlds() << " run, seed " << c.seed() << "; synthesis round "
        << std::max(1, c.rounds()) << ")\n";
    for (const auto& r : c.rejected()) out << "  rejected in " << r << "\n";
  }
  out << "flag: " << FlagText(plan.flag()) << "\n";
  if (!plan.explanation().empty()) out << "explanation: " << plan.explanation() << "\n";
  return out.str();
}

}  // namespace fmp::planning
