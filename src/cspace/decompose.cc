#include "cspace/decompose.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <stdexcept>
#include <utility>

#include "common/error.h"
#include "cspace/cedge.h"
#include "cspace/events.h"
#include "cspace/model.h"
#include "cspace/sections.h"
#include "cspace/tolerances.h"
#include "io/artefact.h"

namespace fmp::cspace {
namespace {

using geometry::FreeSlice;

struct SliceAt {
  FreeSlice slice;
  std::vector<std::string> structure;
};

// `count` counts the exact slices computed (cspace-build -v prints it: the bulk of the cost).
SliceAt Slice(const Model& model, double phi, long* count) {
  ++*count;
  SliceAt s;
  s.slice = model.LocalFreeSliceAt(phi);  // decisions in the task-local frame
  s.structure = Model::Structure(s.slice);
  if (s.slice.pinched) s.structure.push_back("pinched");
  return s;
}

// Where the structure changes between x0 (structure s0) and x1 (another structure), to kBisectPhi.
double BisectStructure(const Model& model, double x0, double x1, const std::vector<std::string>& s0, long* count) {
  while (std::fabs(x1 - x0) > kBisectPhi) {
    double m = 0.5 * (x0 + x1);
    if (Slice(model, m, count).structure == s0)
      x0 = m;
    else
      x1 = m;
  }
  return 0.5 * (x0 + x1);
}

// A progress line on stderr for long builds, redrawn at most twice a second (only when enabled:
// the tool enables it when stderr is a terminal).
class Progress {
 public:
  Progress(bool on, double lo, double hi)
      : on_(on), lo_(lo), hi_(hi), last_(std::chrono::steady_clock::now() - std::chrono::seconds(1)) {}
  // The candidate stage, before the slabs: one line, shown at once.
  void Stage(const char* what) {
    if (!on_) return;
    shown_ = true;
    std::fprintf(stderr, "\rcspace-build: %s\033[K", what);
    std::fflush(stderr);
  }
  void Show(double phi, int slabs, int prisms) {
    if (!on_) return;
    auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(500)) return;
    last_ = now;
    shown_ = true;
    std::fprintf(stderr, "\rcspace-build: %3.0f%% of the phi range, %d slabs, %d prisms\033[K",
                 100 * (phi - lo_) / (hi_ - lo_), slabs, prisms);
    std::fflush(stderr);
  }
  void Done() {
    if (shown_) std::fprintf(stderr, "\r\033[K");
  }

 private:
  bool on_, shown_ = false;
  double lo_, hi_;
  std::chrono::steady_clock::time_point last_;
};

// Signed area of the triangle of three C-edges at phi, in the task-local frame (its vertices
// evaluated from one cosine and sine of phi).
double TriangleArea(const Model& model, const std::vector<CEdgeDef>& cedges, const std::array<int, 3>& tri, double phi,
                    double* longest2 = nullptr, double* coord = nullptr) {
  const Angle at(phi);
  Vec2 p0 = EvaluateLocal(model, cedges[tri[0]], at), p1 = EvaluateLocal(model, cedges[tri[1]], at),
       p2 = EvaluateLocal(model, cedges[tri[2]], at);
  if (longest2)
    *longest2 =
        std::max({geometry::Dot(p1 - p0, p1 - p0), geometry::Dot(p2 - p1, p2 - p1), geometry::Dot(p0 - p2, p0 - p2)});
  if (coord) *coord = 1 + std::max({geometry::Norm(p0), geometry::Norm(p1), geometry::Norm(p2)});
  return 0.5 * geometry::Cross(p1 - p0, p2 - p0);
}

// The C-edges' vertices at a fixed list of orientations, each evaluated once, when first asked
// for: the slab's fixed area samples are the same for every triangle, and each C-edge is a
// vertex of several triangles. TriangleArea's value from the same points.
class SampledVertices {
 public:
  SampledVertices(const Model& model, const std::vector<CEdgeDef>& cedges, const std::vector<double>& phis)
      : model_(model), cedges_(cedges), points_(cedges.size() * phis.size()), done_(cedges.size(), false) {
    for (double phi : phis) angles_.emplace_back(phi);
  }
  double TriangleArea(const std::array<int, 3>& tri, size_t sample) {
    const Vec2 p0 = At(tri[0], sample), p1 = At(tri[1], sample), p2 = At(tri[2], sample);
    return 0.5 * geometry::Cross(p1 - p0, p2 - p0);
  }

 private:
  Vec2 At(int cedge, size_t sample) {
    const size_t n = angles_.size();
    if (!done_[cedge]) {
      for (size_t k = 0; k < n; ++k) points_[cedge * n + k] = EvaluateLocal(model_, cedges_[cedge], angles_[k]);
      done_[cedge] = true;
    }
    return points_[cedge * n + sample];
  }
  const Model& model_;
  const std::vector<CEdgeDef>& cedges_;
  std::vector<Angle> angles_;
  std::vector<Vec2> points_;  // C-edge by C-edge, sample by sample
  std::vector<bool> done_;
};

// A loop edge of the mid-slab slice: from vertex to vertex (triangulation order), on a contact.
struct LoopEdge {
  int from, to, contact;
};

struct Interval {
  double a, b;
  fmp::v1::CriticalKind kind_a, kind_b;
  std::vector<int> contacts_a, contacts_b;
};

class Builder {
 public:
  Builder(const io::TaskModel& task, const BuildOptions& options) : task_(task), model_(task), options_(options) {}

  fmp::v1::CSpace Run() {
    out_.mutable_task()->CopyFrom(task_.proto);
    out_.mutable_task()->clear_header();
    out_.set_rho_mm_per_rad(task_.rho_mm_per_rad);
    out_.set_full_circle(task_.full_circle);
    out_.set_phi_min(task_.phi_min);
    out_.set_phi_max(task_.phi_max);
    for (const ContactDef& c : model_.contacts()) *out_.add_contacts() = c.proto;

    CandidateStats cstats;
    Progress progress(options_.progress, task_.phi_min, task_.phi_max);
    progress.Stage("finding the critical orientations");
    std::vector<Candidate> cands =
        CriticalCandidates(model_, &cstats, {options_.max_triples, options_.max_slab_work, task_.path});
    out_.mutable_stats()->set_candidate_orientations(static_cast<int>(cands.size()));
    for (const Candidate& c : cands)
      if (c.at_parallel) parallel_.push_back({c.phi, c.cluster_rad, c.cluster_contacts});
    if (options_.verbose) {
      int clustered = 0;
      double widest = 0;
      for (const Candidate& c : cands)
        if (c.cluster_rad > 0) ++clustered, widest = std::max(widest, c.cluster_rad);
      std::cerr << "cspace-build: " << clustered << " orientations hold a certified cluster of multiple triple roots";
      if (clustered) std::cerr << " (widest disc " << widest << " rad)";
      std::cerr << "\n";
    }
    if (options_.verbose)
      std::cerr << "cspace-build: " << cands.size() << " candidate orientations (" << cstats.parallel
                << " parallel pairs, " << cstats.triples_tested << " triples tested, " << cstats.triple_roots
                << " roots, " << cstats.triple_events << " triple events)\n";
    std::vector<Interval> work;
    for (size_t k = 0; k + 1 < cands.size(); ++k)
      work.push_back(
          {cands[k].phi, cands[k + 1].phi, cands[k].kind, cands[k + 1].kind, cands[k].contacts, cands[k + 1].contacts});
    // Process left to right; a split pushes the right part back to be processed next.
    std::reverse(work.begin(), work.end());
    while (!work.empty()) {
      Interval iv = work.back();
      work.pop_back();
      progress.Show(iv.a, out_.slabs_size(), out_.prisms_size());
      if (options_.max_prisms > 0 && out_.prisms_size() > options_.max_prisms)
        throw Error(ExitCode::kDataError, task_.path,
                    "the decomposition has more than " + std::to_string(options_.max_prisms) + " C-prisms after " +
                        std::to_string(out_.slabs_size()) +
                        " slabs (the budget --max-prisms); raise --max-prisms to build it");
      Interval right;
      if (ProcessSlab(iv, &right)) continue;
      work.push_back(right);
      work.push_back(Interval{iv.a, right.a, iv.kind_a, right.kind_a, iv.contacts_a, right.contacts_a});
    }
    for (int s = 0; s < out_.slabs_size(); ++s) {
      const auto& slab = out_.slabs(s);
      auto* c = out_.add_critical();
      c->set_phi(slab.phi_begin());
      c->set_kind(begin_kind_[s]);
      for (int id : begin_contacts_[s]) c->add_contacts(id);
    }
    if (out_.slabs_size() > 0) {
      auto* c = out_.add_critical();
      c->set_phi(out_.slabs(out_.slabs_size() - 1).phi_end());
      c->set_kind(fmp::v1::CRITICAL_KIND_RANGE_END);
    }
    progress.Done();
    if (options_.verbose)
      std::cerr << "cspace-build: " << slices_ << " exact slices computed (" << structure_probes_ << " slab ends probed"
                << (options_.verify_slabs ? ", every end: --verify-slabs" : "") << ")\n";
    if (options_.verbose && options_.verify_slabs)
      std::cerr << "cspace-build: --verify-slabs: " << band_mismatches_
                << " exact slices inside kRoundingBand with another structure than their slab; " << cluster_mismatches_
                << " inside a certified root cluster, differing only in its contacts\n";
    ConnectSlabs();
    // A move: a copy would size every repeated field exactly (appending keeps up to twice their
    // size, 13 MB of 315k prisms), but costs 3 % of the build in allocating and copying and holds
    // both decompositions at once.
    return std::move(out_);
  }

 private:
  // Builds the slab [iv.a, iv.b], or finds that it must be split: then returns false and sets
  // right = the part from the split point on.
  bool ProcessSlab(const Interval& iv, Interval* right) {
    const double width = iv.b - iv.a;
    if (width <= kPhiTolerance) return true;  // nothing lives in it at our precision
    const double mid = 0.5 * (iv.a + iv.b);
    SliceAt sm = Slice(model_, mid, &slices_);
    if (StructureChanges(iv, mid, sm, right)) return false;
    std::vector<std::array<int, 3>> triangles = geometry::TriangulateFreeSlice(sm.slice);
    // Loop vertices in triangulation order, with their C-edges and the loop edges.
    std::vector<CEdgeDef> vertex_cedge;
    std::vector<LoopEdge> loop_edges;
    auto add_loop = [&](const geometry::Loop& loop) {
      const int n = static_cast<int>(loop.vertices.size());
      const int base = static_cast<int>(vertex_cedge.size());
      for (int k = 0; k < n; ++k) {
        int in = loop.labels[(k + n - 1) % n], outl = loop.labels[k];
        vertex_cedge.push_back(MakeCEdge(model_, in, outl, mid, loop.vertices[k]));
      }
      for (int k = 0; k < n; ++k) loop_edges.push_back({base + k, base + (k + 1) % n, loop.labels[k]});
    };
    for (const auto& comp : sm.slice.components) {
      add_loop(comp.outer);
      for (const auto& h : comp.holes) add_loop(h);
    }
    DropSlivers(mid, vertex_cedge, &triangles);
    // Every triangle keeps a positive area over the slab, else split at the first sign change.
    if (FindTriangleInversion(iv, mid, triangles, vertex_cedge, right)) return false;
    EmitSlab(iv, sm, triangles, vertex_cedge, loop_edges);
    return true;
  }

  // Whether phi lies within kRoundingBand of a parallel orientation, where cos and sin round to
  // the exactly parallel values and a change found by sampling is attributed to that rounding.
  bool NearParallel(double phi) const {
    for (const Parallel& par : parallel_)
      if (std::fabs(phi - par.phi) <= par.Band()) return true;
    return false;
  }
  void CountSplit(bool rounding) {
    if (rounding)
      out_.mutable_stats()->set_rounding_orientations(out_.stats().rounding_orientations() + 1);
    else
      out_.mutable_stats()->set_bisection_orientations(out_.stats().bisection_orientations() + 1);
  }

  // Whether the structure near a slab end is compared with the middle by an exact slice. The
  // label structure of a slice changes only where a loop vertex (two contacts) meets a third
  // contact, a triple-contact event, or where two edges turn parallel: both are candidate
  // orientations computed from their equations, so inside a slab the structure is that of its
  // middle, and a probe near a triple, parallel or triangulation end would see the middle's
  // structure. Range ends and ends found by bisection are probed. With --verify-slabs every end
  // is probed, an assertion that counts what the equations missed (bisection_orientations; ctest
  // compares both builds of every test task).
  bool ProbeEnd(fmp::v1::CriticalKind kind) const {
    if (options_.verify_slabs) return true;
    return kind != fmp::v1::CRITICAL_KIND_TRIPLE && kind != fmp::v1::CRITICAL_KIND_PARALLEL &&
           kind != fmp::v1::CRITICAL_KIND_TRIANGULATION;
  }

  // Where the structure near the end `end` of the slab iv is probed: kStructureProbe (at most a
  // quarter of the slab) inside it, or, within kRoundingBand of a parallel orientation, just
  // outside that band. Inside the band R(phi) evaluated in double is not a rotation (cos phi
  // rounds to 1 for |phi| < 1.05e-8 near phi = 0), the exact slice of the rounded vertices has
  // sub-ulp features decided by that rounding, not by the geometry, and a probe there saw
  // structure changes that split micro-slabs off (rounding_orientations, different for the
  // same task moved, turned or scaled). The structure there is the equations': no candidate
  // lies between the end and the probe. Returns false when the half-slab lies inside the band
  // (the middle slice is the only one).
  bool ProbePoint(const Interval& iv, int side, double* x) const {
    const double end = side == 0 ? iv.a : iv.b, dir = side == 0 ? 1 : -1;
    const double half = 0.5 * (iv.b - iv.a);
    double d = std::min(kStructureProbe, half / 2);
    for (const Parallel& par : parallel_) {
      const double from_par = dir * (end - par.phi);  // how far inside the slab the end lies from par
      if (std::fabs(end + dir * d - par.phi) <= par.Band()) d = std::max(d, par.Band() + kStructureProbe - from_par);
    }
    if (d >= half) return false;
    *x = end + dir * d;
    return !NearParallel(*x);
  }

  // --verify-slabs inside kRoundingBand of a parallel orientation, where the rounded slices do not
  // decide: the slices of the input under a true rotation (Model::LocalFreeSliceAt with
  // exact_rotation) at kBandProbes points between the end and the band's edge must have the
  // middle's label structure (their vertices may round to one double: "pinched" is not compared).
  // What differs is a change the equations did not put at the end: it counts in
  // bisection_orientations (the slab is not split: the artefact then differs from the default
  // build's, which check_cspace.py reports). Where a cluster of triple roots was merged into the
  // orientation (Candidate::cluster_rad), a probe inside its certified disc may differ from the
  // middle in the cluster's contacts only (what the merge decided: the structure of the exact
  // multiple root; counted apart), and one more probe, at 1.5 times the disc, must agree.
  void VerifyBand(const Interval& iv, double mid, const SliceAt& sm) {
    for (int side = 0; side < 2; ++side) {
      const double end = side == 0 ? iv.a : iv.b, dir = side == 0 ? 1 : -1;
      for (const Parallel& par : parallel_) {
        if (std::fabs(end - par.phi) > kRoundingBand) continue;
        std::vector<double> offsets;
        for (int k = 0; k < kBandProbes; ++k)
          offsets.push_back(kRoundingBand * std::pow(10.0, -0.5 - k));  // 3.2e-8, 3.2e-9 rad
        if (par.rad > 0) offsets.push_back(1.5 * par.rad);
        for (double off : offsets) {
          const double x = par.phi + dir * off;
          if (dir * (x - end) <= kPhiTolerance || dir * (mid - x) <= 0) continue;
          ++slices_;
          const geometry::FreeSlice exact = model_.LocalFreeSliceAt(x, /*exact_rotation=*/true);
          std::vector<std::string> got = Model::Structure(exact);
          if (got == sm.structure) continue;
          if (off < par.rad && Model::Structure(exact, &par.contacts) == Model::Structure(sm.slice, &par.contacts)) {
            ++cluster_mismatches_;
            continue;
          }
          ++band_mismatches_;
          CountSplit(false);
          if (options_.verbose) {
            std::cerr << "cspace-build: --verify-slabs: the exact slice at phi " << x << " (" << (x - par.phi)
                      << " rad from the parallel orientation " << par.phi << ") has another structure than slab ["
                      << iv.a << ", " << iv.b << "]:";
            for (const auto& l : got) std::cerr << " " << l;
            std::cerr << " / middle:";
            for (const auto& l : sm.structure) std::cerr << " " << l;
            std::cerr << "\n";
          }
        }
        break;
      }
    }
  }

  // Certifies the structure: the same near both ends as in the middle; else (or when the middle
  // slice is pinched) sets right to the part from the change on and returns true.
  bool StructureChanges(const Interval& iv, double mid, const SliceAt& sm, Interval* right) {
    if (options_.verify_slabs && !sm.slice.pinched) VerifyBand(iv, mid, sm);
    for (int side = 0; side < 2; ++side) {
      double x;
      if (!ProbeEnd(side == 0 ? iv.kind_a : iv.kind_b) || !ProbePoint(iv, side, &x)) continue;
      SliceAt se = Slice(model_, x, &slices_);
      ++structure_probes_;
      if (se.structure == sm.structure) continue;
      double split = BisectStructure(model_, mid, x, sm.structure, &slices_);
      if (split - iv.a <= kPhiTolerance || iv.b - split <= kPhiTolerance) {
        // The change lies within the tolerance of the end: the end is the event.
        continue;
      }
      const bool rounding = NearParallel(split);
      CountSplit(rounding);
      if (options_.verbose)
        std::cerr << "cspace-build: structure changes at phi " << split << " inside slab [" << iv.a << ", " << iv.b
                  << "], found by bisection" << (rounding ? " (rounding near a parallel orientation)" : "") << "\n";
      *right = Interval{split, iv.b, fmp::v1::CRITICAL_KIND_BISECTION, iv.kind_b, {}, iv.contacts_b};
      return true;
    }
    if (sm.slice.pinched) {
      *right = Interval{mid, iv.b, fmp::v1::CRITICAL_KIND_BISECTION, iv.kind_b, {}, iv.contacts_b};
      out_.mutable_stats()->set_bisection_orientations(out_.stats().bisection_orientations() + 1);
      return true;
    }
    return false;
  }

  // A triangle whose area, evaluated from its C-edges, is not positive in the middle of the slab
  // is a sliver below double precision (the exact slice had it positive): it has no interior
  // that a configuration could be told to be in, so it is left out (counted in the stats).
  // Anything larger is a bug.
  void DropSlivers(double mid, const std::vector<CEdgeDef>& vertex_cedge, std::vector<std::array<int, 3>>* triangles) {
    std::vector<std::array<int, 3>> kept;
    for (const auto& tri : *triangles) {
      double scale = 0, coord = 0;
      double a = TriangleArea(model_, vertex_cedge, tri, mid, &scale, &coord);
      // Relative to the triangle, and to what double coordinates of this size can resolve: a
      // positive area within it is no more certain than a negative one (e.g. a needle in a
      // zero-clearance gap next to a parallel orientation, whose interior penetrates the walls).
      const double bound = kSliverArea * scale + kSliverArea * coord * std::sqrt(scale);
      if (a > bound) {
        kept.push_back(tri);
        continue;
      }
      if (!(std::fabs(a) <= bound))
        throw std::logic_error("cspace: a triangle of the mid-slab slice at phi " + std::to_string(mid) + " has area " +
                               Num(a) + " (task-local), longest side^2 " + Num(scale));
      out_.mutable_stats()->set_sliver_triangles(out_.stats().sliver_triangles() + 1);
    }
    triangles->swap(kept);
  }

  // Emits the certified slab: its prisms (one per triangle), their C-items (sides on a contact),
  // and the adjacencies within the slab.
  void EmitSlab(const Interval& iv, const SliceAt& sm, const std::vector<std::array<int, 3>>& triangles,
                const std::vector<CEdgeDef>& vertex_cedge, const std::vector<LoopEdge>& loop_edges) {
    const int slab_id = out_.slabs_size();
    auto* slab = out_.add_slabs();
    slab->set_phi_begin(iv.a);
    slab->set_phi_end(iv.b);
    slab->set_free_components(static_cast<int>(sm.slice.components.size()));
    for (const auto& line : sm.structure) slab->add_structure(line);
    begin_kind_.push_back(iv.kind_a);
    begin_contacts_.push_back(iv.contacts_a);

    std::vector<int> cedge_id(vertex_cedge.size());
    for (size_t v = 0; v < vertex_cedge.size(); ++v) cedge_id[v] = CEdgeId(vertex_cedge[v]);
    std::map<std::pair<int, int>, int> directed_edge_contact;  // loop edge (from, to) -> contact
    for (const LoopEdge& e : loop_edges) directed_edge_contact[{e.from, e.to}] = e.contact;

    std::map<std::pair<int, int>, std::pair<int, int>> side_owner;  // directed side -> (prism, side)
    std::map<std::pair<int, int>, int> item_of_edge;
    for (const auto& tri : triangles) {
      const int pid = out_.prisms_size();
      auto* prism = out_.add_prisms();
      prism->set_slab(slab_id);
      slab->add_prisms(pid);
      for (int k = 0; k < 3; ++k) prism->add_cedges(cedge_id[tri[k]]);
      for (int k = 0; k < 3; ++k) {
        std::pair<int, int> side{tri[k], tri[(k + 1) % 3]};
        side_owner[side] = {pid, k};
        prism->add_side_items(-1);
        auto it = directed_edge_contact.find(side);
        bool bound = it != directed_edge_contact.end() &&
                     model_.contacts()[it->second].proto.type() == fmp::v1::Contact::TYPE_BOUND;
        prism->add_side_bounds(bound ? it->second : -1);
        if (it != directed_edge_contact.end() && !bound) {
          const int iid = out_.items_size();
          auto* item = out_.add_items();
          item->set_slab(slab_id);
          item->set_contact(it->second);
          item->add_cedges(cedge_id[side.first]);
          item->add_cedges(cedge_id[side.second]);
          item->set_prism(pid);
          slab->add_items(iid);
          prism->set_side_items(k, iid);
          item_of_edge[side] = iid;
        }
      }
    }
    // Prisms sharing an interior side.
    for (const auto& [side, owner] : side_owner) {
      auto twin = side_owner.find({side.second, side.first});
      if (twin == side_owner.end() || owner.first > twin->second.first) continue;
      auto* adj = out_.add_prism_adjacency();
      adj->set_a(owner.first);
      adj->set_b(twin->second.first);
      adj->set_kind(fmp::v1::Adjacency::KIND_WITHIN_SLAB);
    }
    // Items sharing a C-edge: consecutive loop edges (those from each vertex, in loop-edge order).
    std::vector<std::vector<const LoopEdge*>> edges_from(vertex_cedge.size());
    for (const LoopEdge& f : loop_edges) edges_from[f.from].push_back(&f);
    for (const LoopEdge& e : loop_edges) {
      auto a = item_of_edge.find({e.from, e.to});
      if (a == item_of_edge.end()) continue;
      for (const LoopEdge* next : edges_from[e.to]) {
        const LoopEdge& f = *next;
        auto b = item_of_edge.find({f.from, f.to});
        if (b == item_of_edge.end()) continue;
        auto* adj = out_.add_item_adjacency();
        adj->set_a(std::min(a->second, b->second));
        adj->set_b(std::max(a->second, b->second));
        adj->set_kind(fmp::v1::Adjacency::KIND_WITHIN_SLAB);
      }
    }
  }

  // Certification by algebra: the signed area of each triangle keeps its sign between
  // consecutive roots of its polynomial (TriangleAreaRoots), so it is checked once between each
  // two, from the middle outwards; a sign change is located by bisection and the slab split there
  // (triangulation_splits). The kAreaSamples fixed samples stay as an assertion: a sign change
  // only they see is one the equations missed, counted in bisection_orientations.
  bool FindTriangleInversion(const Interval& iv, double mid, const std::vector<std::array<int, 3>>& triangles,
                             const std::vector<CEdgeDef>& cedges, Interval* right) {
    const double width = iv.b - iv.a;
    // From the middle outwards, so that the split is the first sign change on each side.
    auto outwards = [&](std::vector<double>* xs) {
      std::sort(xs->begin(), xs->end(), [&](double x, double y) { return std::fabs(x - mid) < std::fabs(y - mid); });
    };
    std::vector<double> samples;
    for (int k = 1; k <= kAreaSamples / 2; ++k)
      for (int dir = -1; dir <= 1; dir += 2)
        samples.push_back(mid + dir * (0.5 * width) * (k - 0.5) / (kAreaSamples / 2));
    outwards(&samples);
    SampledVertices sampled(model_, cedges, samples);
    for (const auto& tri : triangles) {
      auto area = [&](double phi) { return TriangleArea(model_, cedges, tri, phi); };
      std::vector<double> roots =
          TriangleAreaRoots(model_, {&cedges[tri[0]], &cedges[tri[1]], &cedges[tri[2]]}, iv.a, iv.b);
      std::vector<double> probes;  // one between each two consecutive roots (and the ends)
      std::vector<double> cuts{iv.a};
      for (double r : roots) cuts.push_back(r);
      cuts.push_back(iv.b);
      for (size_t k = 0; k + 1 < cuts.size(); ++k) probes.push_back(0.5 * (cuts[k] + cuts[k + 1]));
      outwards(&probes);
      for (int pass = 0; pass < 2; ++pass) {
        const std::vector<double>& xs = pass == 0 ? probes : samples;
        for (size_t k = 0; k < xs.size(); ++k) {
          if ((pass == 0 ? area(xs[k]) : sampled.TriangleArea(tri, k)) > 0) continue;
          if (SplitAtInversion(iv, mid, xs[k], pass == 1, area, right)) return true;
        }
      }
    }
    return false;
  }

  // The split of a triangle's sign change between mid (positive area) and x (not), located by
  // bisection; false when it falls within kPhiTolerance of the slab's ends. found_by_samples:
  // missed by the area's roots (counted as a bisection or rounding orientation).
  template <typename Area>
  bool SplitAtInversion(const Interval& iv, double mid, double x, bool found_by_samples, const Area& area,
                        Interval* right) {
    double good = mid, bad = x;
    while (std::fabs(bad - good) > kBisectTrianglePhi) {
      double m2 = 0.5 * (good + bad);
      if (area(m2) > 0)
        good = m2;
      else
        bad = m2;
    }
    double split = 0.5 * (good + bad);
    if (split - iv.a <= kPhiTolerance || iv.b - split <= kPhiTolerance) return false;
    if (found_by_samples) {  // missed by the equations, or rounding near a parallel orientation
      const bool rounding = NearParallel(split);
      CountSplit(rounding);
      if (options_.verbose)
        std::cerr << "cspace-build: a triangle inverts at phi " << split << " inside slab [" << iv.a << ", " << iv.b
                  << "], found by the fixed samples, not by its area's roots"
                  << (rounding ? " (rounding near a parallel orientation)" : "") << "\n";
    }
    out_.mutable_stats()->set_triangulation_splits(out_.stats().triangulation_splits() + 1);
    *right = Interval{split, iv.b, fmp::v1::CRITICAL_KIND_TRIANGULATION, iv.kind_b, {}, iv.contacts_b};
    return true;
  }

  int CEdgeId(const CEdgeDef& e) {
    auto key = std::make_tuple(static_cast<int>(e.kind), std::min(e.contact_a, e.contact_b),
                               std::max(e.contact_a, e.contact_b), e.static_point.x, e.static_point.y,
                               e.manipulated_point.x, e.manipulated_point.y);
    auto it = cedge_ids_.find(key);
    if (it != cedge_ids_.end()) return it->second;
    int id = out_.cedges_size();
    *out_.add_cedges() = ToProto(e);
    cedge_ids_[key] = id;
    return id;
  }

  // Adjacency across slab boundaries (and the wrap of a full circle): sections that overlap.
  void ConnectSlabs() {
    Sections sections(model_, out_);
    const int n = out_.slabs_size();
    for (int s = 0; s + 1 < n; ++s) {
      if (out_.slabs(s).phi_end() != out_.slabs(s + 1).phi_begin()) continue;
      ConnectPair(sections, s, s + 1, out_.slabs(s).phi_end(), out_.slabs(s + 1).phi_begin(),
                  fmp::v1::Adjacency::KIND_ACROSS_SLAB);
    }
    if (out_.full_circle() && n > 1)
      ConnectPair(sections, n - 1, 0, out_.slabs(n - 1).phi_end(), out_.slabs(0).phi_begin(),
                  fmp::v1::Adjacency::KIND_WRAP);
  }

  void ConnectPair(const Sections& sections, int s, int t, double phi_s, double phi_t, fmp::v1::Adjacency::Kind kind) {
    // Sections of both slabs at the boundary, once each; candidate pairs by bounding boxes, the
    // boxes of t sorted by their left edge.
    struct Section {
      int id;
      Triangle2 tri;
      geometry::BBox box;
    };
    auto sections_of = [&](int slab, double phi) {
      std::vector<Section> out;
      for (int p : out_.slabs(slab).prisms()) {
        Section sec{p, sections.PrismAt(p, phi), {}};
        for (const Vec2& v : sec.tri.p) sec.box.Add(v);
        out.push_back(sec);
      }
      return out;
    };
    std::vector<Section> from = sections_of(s, phi_s), to = sections_of(t, phi_t);
    std::sort(to.begin(), to.end(), [](const Section& a, const Section& b) { return a.box.xmin < b.box.xmin; });
    // A prism of t on the same three C-edges as a prism of s has the same section at the boundary
    // (a twin); the other prisms of t, a triangulation of the same slice, have interiors disjoint
    // from it, so a's only overlap is its twin (unless the twin is flat there: then all are tried).
    auto cedges_of = [&](int prism) {
      const auto& c = out_.prisms(prism).cedges();
      std::array<int, 3> key{c[0], c[1], c[2]};
      std::sort(key.begin(), key.end());
      return key;
    };
    std::map<std::array<int, 3>, size_t> twin;
    for (size_t k = 0; k < to.size(); ++k) twin.emplace(cedges_of(to[k].id), k);
    for (const Section& a : from) {
      std::vector<int> hits;
      auto it = twin.find(cedges_of(a.id));
      const bool twinned = it != twin.end() && OverlapArea(a.tri, to[it->second].tri) > kMinOverlapArea;
      if (twinned) hits.push_back(to[it->second].id);
      for (const Section& b : to) {
        if (twinned) break;
        if (b.box.xmin > a.box.xmax) break;
        if (!a.box.Overlaps(b.box) || OverlapArea(a.tri, b.tri) <= kMinOverlapArea) continue;
        hits.push_back(b.id);
      }
      std::sort(hits.begin(), hits.end());
      for (int q : hits) {
        auto* adj = out_.add_prism_adjacency();
        adj->set_a(a.id);
        adj->set_b(q);
        adj->set_kind(kind);
        adj->set_phi(phi_s);
      }
    }
    std::map<int, std::vector<int>> items_by_contact;  // slab t's items, by contact, ascending
    for (int j : out_.slabs(t).items()) items_by_contact[out_.items(j).contact()].push_back(j);
    for (int i : out_.slabs(s).items()) {
      auto it = items_by_contact.find(out_.items(i).contact());
      if (it == items_by_contact.end()) continue;
      Segment2 si = sections.ItemAt(i, phi_s);
      for (int j : it->second) {
        if (OverlapLength(si, sections.ItemAt(j, phi_t)) <= kMinOverlapLength) continue;
        auto* adj = out_.add_item_adjacency();
        adj->set_a(i);
        adj->set_b(j);
        adj->set_kind(kind);
        adj->set_phi(phi_s);
      }
    }
  }

  const io::TaskModel& task_;
  Model model_;
  BuildOptions options_;
  fmp::v1::CSpace out_;
  std::map<std::tuple<int, int, int, double, double, double, double>, int> cedge_ids_;
  // The closed-form parallel orientations in the range (ends included), each with the certified
  // disc of the root clusters merged into it and their contacts.
  struct Parallel {
    double phi, rad;
    std::vector<int> contacts;
    double Band() const { return std::max(kRoundingBand, rad); }
  };
  std::vector<Parallel> parallel_;
  long slices_ = 0;              // exact slices computed
  long structure_probes_ = 0;    // of them, slab ends compared with the middle (ProbeEnd)
  long band_mismatches_ = 0;     // VerifyBand
  long cluster_mismatches_ = 0;  // VerifyBand, inside a certified root cluster
  std::vector<fmp::v1::CriticalKind> begin_kind_;
  std::vector<std::vector<int>> begin_contacts_;
};

}  // namespace

fmp::v1::CSpace BuildCSpace(const io::TaskModel& task, const BuildOptions& options) {
  fmp::v1::CSpace out = Builder(task, options).Run();
  io::RequireFinite(out, "cspace-build", task.path);
  return out;
}

}  // namespace fmp::cspace
