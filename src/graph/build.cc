#include "graph/build.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include "common/error.h"
#include "cspace/sections.h"
#include "cspace/tolerances.h"
#include "graph/arcs.h"
#include "graph/tolerances.h"

namespace fmp::graph {

using fmp::v1::CellPoint;
using fmp::v1::Node;

namespace {

bool Finite(const CellPoint& p) {
  return std::isfinite(p.alpha()) && std::isfinite(p.beta()) && std::isfinite(p.phi());
}

double MidPhi(const fmp::v1::Slab& s) { return 0.5 * (s.phi_begin() + s.phi_end()); }

// The common section of the C-items of two flush contacts at a parallel orientation phi: from p
// to q along item a (DESIGN.md section 4, "flat contacts").
struct FlatSection {
  int a = -1, b = -1;
  double phi = 0;
  Vec2 p, q;
};

double DistanceToSegment(Vec2 x, Vec2 p, Vec2 q) {
  Vec2 d = q - p;
  double len2 = geometry::Dot(d, d);
  double t = len2 > 0 ? std::clamp(geometry::Dot(x - p, d) / len2, 0.0, 1.0) : 0;
  return geometry::Norm(x - (p + t * d));
}

bool OnFlat(Vec2 x, double phi, const FlatSection& f) {
  return phi == f.phi && DistanceToSegment(x, f.p, f.q) <= kOnFlat * (1 + geometry::Norm(x));
}

class GraphBuilder {
 public:
  explicit GraphBuilder(const cspace::CSpaceIndex& index)
      : index_(index), cs_(index.cspace()), model_(index.model()), sections_(index.sections()) {}

  fmp::v1::Graph Run() {
    graph_.set_rho_mm_per_rad(cs_.rho_mm_per_rad());
    BuildCf();
    BuildCc();
    return std::move(graph_);
  }

 private:
  int AddNode(fmp::v1::SubGraph* g, Node::Kind kind, Config c, std::initializer_list<int> cells) {
    return AddNode(g, kind, c, std::vector<int>(cells));
  }
  int AddNode(fmp::v1::SubGraph* g, Node::Kind kind, Config c, const std::vector<int>& cells) {
    int id = g->nodes_size();
    Node* n = g->add_nodes();
    n->set_kind(kind);
    n->set_x(c.x);
    n->set_y(c.y);
    n->set_phi(c.phi);
    for (int cell : cells) n->add_cells(cell);
    return id;
  }

  // Both nodes on flat sections of item `cell` at one orientation: the arc of the item between them
  // runs along its section there, where every point keeps two flush contacts; the flat arcs join
  // them, not an in-item arc keeping one contact.
  bool OnItemsFlat(const Node& m, const Node& n, int cell) const {
    if (m.phi() != n.phi()) return false;
    auto flats = flats_of_item_.find(cell);
    if (flats == flats_of_item_.end()) return false;
    bool on_m = false, on_n = false;
    for (int k : flats->second) {
      on_m = on_m || OnFlat({m.x(), m.y()}, m.phi(), flats_[k]);
      on_n = on_n || OnFlat({n.x(), n.y()}, n.phi(), flats_[k]);
    }
    return on_m && on_n;
  }

  // The pairs of nodes of an item with a flat section that no in-item arc joins (SubGraph.unjoined),
  // in increasing (item, a, b).
  void AddUnjoined(fmp::v1::SubGraph* g) {
    std::map<int, std::vector<int>> nodes_of_item;
    for (int n = 0; n < g->nodes_size(); ++n)
      for (int c : g->nodes(n).cells())
        if (flats_of_item_.count(c)) nodes_of_item[c].push_back(n);
    for (const auto& [item, nodes] : nodes_of_item)
      for (size_t i = 0; i < nodes.size(); ++i)
        for (size_t j = i + 1; j < nodes.size(); ++j)
          if (OnItemsFlat(g->nodes(nodes[i]), g->nodes(nodes[j]), item)) {
            auto* u = g->add_unjoined();
            u->set_cell(item);
            u->set_a(nodes[i]);
            u->set_b(nodes[j]);
          }
  }

  void BuildCf() {
    fmp::v1::SubGraph* g = graph_.mutable_cf();
    const double side_mid[3][2] = {{0.5, 0}, {0.5, 0.5}, {0, 0.5}};
    for (const auto& adj : cs_.prism_adjacency()) {
      const auto& pa = cs_.prisms(adj.a());
      const auto& pb = cs_.prisms(adj.b());
      if (adj.kind() == fmp::v1::Adjacency::KIND_WITHIN_SLAB) {
        // The side of a whose C-edges are those of a side of b, reversed.
        int ka = -1;
        for (int i = 0; i < 3 && ka < 0; ++i)
          for (int j = 0; j < 3; ++j)
            if (pa.cedges(i) == pb.cedges((j + 1) % 3) && pa.cedges((i + 1) % 3) == pb.cedges(j)) {
              ka = i;
              break;
            }
        if (ka < 0) throw std::logic_error("graph: adjacent prisms share no side");
        double phi = MidPhi(cs_.slabs(pa.slab()));
        Config c = AtCellPoint(model_, CellKind::kPrism, PrismCEdges(cs_, adj.a()),
                               MakeCellPoint(side_mid[ka][0], side_mid[ka][1], phi));
        AddNode(g, Node::KIND_SIDE_MIDDLE, c, {adj.a(), adj.b()});
      } else {
        const double phi_a = adj.phi();
        const double phi_b = adj.kind() == fmp::v1::Adjacency::KIND_WRAP ? cs_.slabs(pb.slab()).phi_begin() : phi_a;
        cspace::Triangle2 ta = sections_.PrismAt(adj.a(), phi_a), tb = sections_.PrismAt(adj.b(), phi_b);
        // A point in the overlap of the two sections (seed 4.1); an overlap that is empty or
        // degenerate at this orientation is no passage and gives no node.
        Vec2 p;
        if (!cspace::OverlapCentroid(ta, tb, &p)) continue;
        // Its coordinates in both prisms (what readers derive, graph/index.h) must be finite.
        CellPoint at_a = PrismPoint(model_, PrismCEdges(cs_, adj.a()), p, phi_a);
        CellPoint at_b = PrismPoint(model_, PrismCEdges(cs_, adj.b()), p, phi_b);
        if (!Finite(at_a) || !Finite(at_b))
          throw Error(ExitCode::kInternal, index_.task().path,
                      "graph-build: the overlap of prisms " + std::to_string(adj.a()) + " and " +
                          std::to_string(adj.b()) + " at phi " + Num(phi_a) + " rad has no finite cell coordinates");
        AddNode(g, Node::KIND_SLAB_OVERLAP, {p.x, p.y, phi_a}, {adj.a(), adj.b()});
      }
    }
  }

  void BuildCc() {
    fmp::v1::SubGraph* g = graph_.mutable_cc();
    for (int i = 0; i < cs_.items_size(); ++i) {
      double phi = MidPhi(cs_.slabs(cs_.items(i).slab()));
      AddNode(g, Node::KIND_ITEM_MIDDLE,
              AtCellPoint(model_, CellKind::kItem, ItemCEdges(cs_, i), MakeCellPoint(0.5, 0, phi)), {i});
    }
    // C-edge nodes, keyed by (C-edge, slab), for the arcs along C-edges.
    std::map<std::pair<int, int>, int> cedge_node;
    for (const auto& adj : cs_.item_adjacency()) {
      const auto& ia = cs_.items(adj.a());
      const auto& ib = cs_.items(adj.b());
      if (adj.kind() == fmp::v1::Adjacency::KIND_WITHIN_SLAB) {
        int shared = -1;
        for (int e : ia.cedges())
          if (e == ib.cedges(0) || e == ib.cedges(1)) shared = e;
        if (shared < 0) throw std::logic_error("graph: adjacent items share no C-edge");
        double phi = MidPhi(cs_.slabs(ia.slab()));
        Vec2 p = sections_.CEdgeAt(shared, phi);
        int id = AddNode(g, Node::KIND_CEDGE_SHARED, {p.x, p.y, phi}, {adj.a(), adj.b()});
        g->mutable_nodes(id)->set_cedge(shared);
        cedge_node[{shared, ia.slab()}] = id;
      } else {
        const double phi_a = adj.phi();
        const double phi_b = adj.kind() == fmp::v1::Adjacency::KIND_WRAP ? cs_.slabs(ib.slab()).phi_begin() : phi_a;
        cspace::Segment2 sa = sections_.ItemAt(adj.a(), phi_a), sb = sections_.ItemAt(adj.b(), phi_b);
        // Middle of the common part, along a.
        Vec2 d = sa.b - sa.a;
        double len2 = geometry::Dot(d, d);
        if (len2 == 0) continue;
        double t0 = geometry::Dot(sb.a - sa.a, d) / len2, t1 = geometry::Dot(sb.b - sa.a, d) / len2;
        double lo = std::max(0.0, std::min(t0, t1)), hi = std::min(1.0, std::max(t0, t1));
        Vec2 p = sa.a + (0.5 * (lo + hi)) * d;
        AddNode(g, Node::KIND_SLAB_OVERLAP, {p.x, p.y, phi_a}, {adj.a(), adj.b()});
      }
    }
    BuildFlat(g);
    AddUnjoined(g);
    // Along a C-edge between its nodes in consecutive, contiguous slabs.
    for (const auto& [key, id] : cedge_node) {
      auto [cedge, slab] = key;
      auto next = cedge_node.find({cedge, slab + 1});
      if (next == cedge_node.end()) continue;
      if (cs_.slabs(slab).phi_end() != cs_.slabs(slab + 1).phi_begin()) continue;
      auto* a = g->add_arcs();
      a->set_kind(fmp::v1::Arc::KIND_ALONG_CEDGE);
      a->set_from(id);
      a->set_to(next->second);
      a->set_cell(cedge);
    }
  }

  // The C-items with a slab end at phi (the key), for the flat contacts there.
  std::map<double, std::vector<int>> ItemsAtSlabEnds() const {
    std::map<double, std::vector<int>> out;
    for (int i = 0; i < cs_.items_size(); ++i) {
      const fmp::v1::Slab& s = cs_.slabs(cs_.items(i).slab());
      out[s.phi_begin()].push_back(i);
      out[s.phi_end()].push_back(i);
    }
    return out;
  }

  // Items a and b at phi (a slab end of both) are the C-items of two flush contacts: different
  // contacts whose sections there lie on one line, the free side on the same side, and overlap.
  bool FlatPair(int a, int b, double phi, const cspace::Segment2& sa, const cspace::Segment2& sb,
                FlatSection* out) const {
    if (cs_.items(a).contact() == cs_.items(b).contact()) return false;
    if (!(cspace::OverlapLength(sa, sb) > cspace::kMinOverlapLength)) return false;
    Vec2 d = sa.b - sa.a;
    if (!(geometry::Dot(d, sb.b - sb.a) > 0)) return false;
    double len2 = geometry::Dot(d, d);
    double t0 = geometry::Dot(sb.a - sa.a, d) / len2, t1 = geometry::Dot(sb.b - sa.a, d) / len2;
    *out = {a, b, phi, sa.a + std::max(0.0, std::min(t0, t1)) * d, sa.a + std::min(1.0, std::max(t0, t1)) * d};
    return true;
  }

  // The flat node at x (phi), made or found (one node per point), in every C-item with a slab end
  // at phi whose section there holds it.
  int FlatNode(fmp::v1::SubGraph* g, Vec2 x, double phi, Node::Kind kind, const std::vector<int>& items,
               const std::vector<cspace::Segment2>& sections) {
    std::vector<int>& at_phi = flat_nodes_at_[phi];
    for (int n : at_phi) {
      const Node& node = g->nodes(n);
      if (geometry::Norm(Vec2{node.x(), node.y()} - x) <= kOnFlat * (1 + geometry::Norm(x))) {
        if (kind == Node::KIND_FLAT_MIDDLE) g->mutable_nodes(n)->set_kind(kind);
        return n;
      }
    }
    at_phi.push_back(g->nodes_size());
    std::vector<int> cells;
    for (size_t k = 0; k < items.size(); ++k) {
      const int i = items[k];
      if (DistanceToSegment(x, sections[k].a, sections[k].b) > kOnFlat * (1 + geometry::Norm(x))) continue;
      // Its coordinates in the item (what readers derive, graph/index.h) must be finite.
      if (Finite(ItemPoint(model_, ItemCEdges(cs_, i), x, phi))) cells.push_back(i);
    }
    return AddNode(g, kind, {x.x, x.y, phi}, cells);
  }

  void AddFlatArc(fmp::v1::SubGraph* g, const FlatSection& f, int from, int to) {
    auto* a = g->add_arcs();
    a->set_kind(fmp::v1::Arc::KIND_FLAT);
    a->set_from(from);
    a->set_to(to);
    a->set_cell(f.a);
    a->set_flat_item(f.b);
    a->add_flat_contacts(cs_.items(f.a).contact());
    a->add_flat_contacts(cs_.items(f.b).contact());
  }

  // Flat contacts (an edge of M flush on an edge of S) at the parallel orientations that are slab
  // ends: no C-item lies there (the orientation is a slab boundary), but the sections there of the
  // C-items of the two basic contacts at the ends of the edges' overlap coincide on one segment.
  // Nodes at its ends and middle (joining the items of both contacts) and flat arcs along it.
  void BuildFlat(fmp::v1::SubGraph* g) {
    for (const auto& [phi, items] : ItemsAtSlabEnds()) {
      std::vector<cspace::Segment2> sections;
      for (int i : items) sections.push_back(sections_.ItemAt(i, phi));
      for (auto [i, j] : CollinearCandidates(sections)) {
        FlatSection f;
        if (!FlatPair(items[i], items[j], phi, sections[i], sections[j], &f)) continue;
        flats_of_item_[f.a].push_back(static_cast<int>(flats_.size()));
        flats_of_item_[f.b].push_back(static_cast<int>(flats_.size()));
        flats_.push_back(f);
        const int p = FlatNode(g, f.p, phi, Node::KIND_FLAT_END, items, sections);
        const int m = FlatNode(g, 0.5 * (f.p + f.q), phi, Node::KIND_FLAT_MIDDLE, items, sections);
        const int q = FlatNode(g, f.q, phi, Node::KIND_FLAT_END, items, sections);
        AddFlatArc(g, f, p, m);
        AddFlatArc(g, f, m, q);
      }
    }
  }

  // The pairs (i < j, in order) of sections that may lie on one line: directions within
  // kFlatPrefilterRad and offsets of their lines from the task's centre within kFlatPrefilterOffset
  // (1 + size) mm, found through a grid of cells of those widths (a slab end with many parallel
  // items, e.g. axis-aligned edges, is not a quadratic number of tests).
  std::vector<std::pair<int, int>> CollinearCandidates(const std::vector<cspace::Segment2>& sections) const {
    const cspace::Frame& frame = model_.frame();
    const double offset_cell = kFlatPrefilterOffset * (1 + frame.size);
    std::map<std::pair<long, long>, std::vector<int>> grid;
    std::vector<std::pair<long, long>> key(sections.size());
    for (int i = 0; i < static_cast<int>(sections.size()); ++i) {
      Vec2 d = sections[i].b - sections[i].a;
      const double len = geometry::Norm(d);
      if (!(len > 0)) continue;
      const Vec2 u = (1 / len) * d;
      const double angle = std::atan2(u.y, u.x), offset = geometry::Cross(u, sections[i].a - frame.centre);
      key[i] = {std::lround(std::floor(angle / kFlatPrefilterRad)), std::lround(std::floor(offset / offset_cell))};
      grid[key[i]].push_back(i);
    }
    const long wrap =
        std::lround(std::floor(M_PI / kFlatPrefilterRad)) - std::lround(std::floor(-M_PI / kFlatPrefilterRad));
    std::set<std::pair<int, int>> pairs;
    for (const auto& [cell, members] : grid)
      for (long da : {-1L, 0L, 1L})
        for (long dc : {-1L, 0L, 1L})
          for (long w : {0L, wrap, -wrap}) {
            auto other = grid.find({cell.first + da + w, cell.second + dc});
            if (other == grid.end()) continue;
            for (int i : members)
              for (int j : other->second)
                if (i < j) pairs.insert({i, j});
          }
    return {pairs.begin(), pairs.end()};
  }

  const cspace::CSpaceIndex& index_;
  const fmp::v1::CSpace& cs_;
  const cspace::Model& model_;
  const cspace::Sections& sections_;
  fmp::v1::Graph graph_;
  std::vector<FlatSection> flats_;
  std::map<int, std::vector<int>> flats_of_item_;     // item -> indices into flats_
  std::map<double, std::vector<int>> flat_nodes_at_;  // phi -> the flat Cc-nodes there
};

}  // namespace

fmp::v1::Graph BuildGraph(const cspace::CSpaceIndex& index) {
  fmp::v1::Graph graph = GraphBuilder(index).Run();
  io::RequireFinite(graph, "graph-build", index.task().path);
  return graph;
}

}  // namespace fmp::graph
