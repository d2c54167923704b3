#include "graph/index.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fmp::graph {

using fmp::v1::CellPoint;
using fmp::v1::Node;

std::vector<cspace::CEdgeDef> PrismCEdges(const fmp::v1::CSpace& cs, int prism) {
  std::vector<cspace::CEdgeDef> out;
  for (int e : cs.prisms(prism).cedges()) out.push_back(cspace::FromProto(cs.cedges(e)));
  return out;
}

std::vector<cspace::CEdgeDef> ItemCEdges(const fmp::v1::CSpace& cs, int item) {
  std::vector<cspace::CEdgeDef> out;
  for (int e : cs.items(item).cedges()) out.push_back(cspace::FromProto(cs.cedges(e)));
  return out;
}

namespace {

const fmp::v1::Slab& SlabOf(const fmp::v1::CSpace& cs, Space space, int cell) {
  return cs.slabs(space == Space::kFree ? cs.prisms(cell).slab() : cs.items(cell).slab());
}

double MidPhi(const fmp::v1::Slab& s) { return 0.5 * (s.phi_begin() + s.phi_end()); }

// A slab-end node's phi in one of its cells: its own, or across the wrap of a full circle the
// cell's slab end on the other side (graph.proto).
double CellPhi(double phi, const fmp::v1::Slab& s) {
  if (phi > s.phi_end()) return s.phi_begin();
  if (phi < s.phi_begin()) return s.phi_end();
  return phi;
}

// The C-edges of a cell into out (3 for a prism, 2 for an item), without allocating.
void CellCEdges(const fmp::v1::CSpace& cs, Space space, int cell, cspace::CEdgeDef* out) {
  const auto& ids = space == Space::kFree ? cs.prisms(cell).cedges() : cs.items(cell).cedges();
  for (int k = 0; k < ids.size(); ++k) out[k] = cspace::FromProto(cs.cedges(ids[k]));
}

// The side (0: C-edges 0-1, 1: 1-2, 2: 2-0) of prism a shared with prism b, reversed in b.
int SharedSide(const fmp::v1::Prism& a, const fmp::v1::Prism& b) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (a.cedges(i) == b.cedges((j + 1) % 3) && a.cedges((i + 1) % 3) == b.cedges(j)) return i;
  return -1;
}

CellPoint NodeCellPointWith(const cspace::CSpaceIndex& index, Space space, const Node& node, int k,
                            const cspace::CEdgeDef* cedges) {
  const fmp::v1::CSpace& cs = index.cspace();
  const int cell = node.cells(k);
  const fmp::v1::Slab& slab = SlabOf(cs, space, cell);
  switch (node.kind()) {
    case Node::KIND_SIDE_MIDDLE: {
      static constexpr double kSideMiddle[3][2] = {{0.5, 0}, {0.5, 0.5}, {0, 0.5}};
      const int other = node.cells(1 - k);
      const int side = SharedSide(cs.prisms(cell), cs.prisms(other));
      if (side < 0)
        throw std::logic_error("graph: prisms " + std::to_string(cell) + " and " + std::to_string(other) +
                               " of a side-middle node share no side");
      return MakeCellPoint(kSideMiddle[side][0], kSideMiddle[side][1], MidPhi(slab));
    }
    case Node::KIND_ITEM_MIDDLE:
      return MakeCellPoint(0.5, 0, MidPhi(slab));
    case Node::KIND_CEDGE_SHARED:
      return MakeCellPoint(cs.items(cell).cedges(0) == node.cedge() ? 0 : 1, 0, MidPhi(slab));
    default: {
      const double phi = CellPhi(node.phi(), slab);
      return space == Space::kFree ? PrismPoint(index.model(), cedges, {node.x(), node.y()}, phi)
                                   : ItemPoint(index.model(), cedges, {node.x(), node.y()}, phi);
    }
  }
}

}  // namespace

CellPoint NodeCellPoint(const cspace::CSpaceIndex& index, Space space, const Node& node, int k) {
  cspace::CEdgeDef cedges[3];
  CellCEdges(index.cspace(), space, node.cells(k), cedges);
  return NodeCellPointWith(index, space, node, k, cedges);
}

SubGraphIndex::SubGraphIndex(const cspace::CSpaceIndex& index, const fmp::v1::SubGraph& g, Space space, bool lengths)
    : index_(index), g_(g), space_(space) {
  const fmp::v1::CSpace& cs = index.cspace();
  const int cells = space == Space::kFree ? cs.prisms_size() : cs.items_size();
  IndexIncidences(cells);
  IndexUnjoined(cells);
  IndexWrittenArcs();
  num_arcs_ = static_cast<int>(g.arcs_size() + cell_arc_begin_[cells]);
  if (lengths) ComputeLengths();
}

// Incidences: each node's cells, and each cell's nodes in increasing node index.
void SubGraphIndex::IndexIncidences(int cells) {
  const int nodes = g_.nodes_size();
  node_begin_.assign(nodes + 1, 0);
  cell_begin_.assign(cells + 1, 0);
  for (int n = 0; n < nodes; ++n) {
    node_begin_[n + 1] = node_begin_[n] + g_.nodes(n).cells_size();
    for (int c : g_.nodes(n).cells()) ++cell_begin_[c + 1];
  }
  for (int c = 0; c < cells; ++c) cell_begin_[c + 1] += cell_begin_[c];
  node_cell_.resize(node_begin_[nodes]);
  node_pos_.resize(node_begin_[nodes]);
  cell_node_.resize(cell_begin_[cells]);
  std::vector<int> fill(cell_begin_.begin(), cell_begin_.end() - 1);
  for (int n = 0; n < nodes; ++n)
    for (int k = 0; k < g_.nodes(n).cells_size(); ++k) {
      const int c = g_.nodes(n).cells(k);
      node_cell_[node_begin_[n] + k] = c;
      node_pos_[node_begin_[n] + k] = fill[c] - cell_begin_[c];
      cell_node_[fill[c]++] = n;
    }
}

// Unjoined pairs as pair indices within their cells (graph.proto lists them in increasing order),
// and from them the first in-cell arc of each cell.
void SubGraphIndex::IndexUnjoined(int cells) {
  unjoined_begin_.assign(cells + 1, 0);
  for (const auto& u : g_.unjoined()) ++unjoined_begin_[u.cell() + 1];
  for (int c = 0; c < cells; ++c) unjoined_begin_[c + 1] += unjoined_begin_[c];
  unjoined_.resize(g_.unjoined_size());
  std::vector<int> next(unjoined_begin_.begin(), unjoined_begin_.end() - 1);
  for (const auto& u : g_.unjoined()) {
    const NodeRange in = CellNodes(u.cell());
    const int i = static_cast<int>(std::lower_bound(in.begin(), in.end(), u.a()) - in.begin());
    const int j = static_cast<int>(std::lower_bound(in.begin(), in.end(), u.b()) - in.begin());
    unjoined_[next[u.cell()]++] = PairIndex(i, j, in.size());
  }
  cell_arc_begin_.assign(cells + 1, 0);
  for (int c = 0; c < cells; ++c) {
    const int64_t k = cell_begin_[c + 1] - cell_begin_[c];
    cell_arc_begin_[c + 1] = cell_arc_begin_[c] + k * (k - 1) / 2 - (unjoined_begin_[c + 1] - unjoined_begin_[c]);
  }
}

// The written arcs at each node.
void SubGraphIndex::IndexWrittenArcs() {
  const int nodes = g_.nodes_size();
  written_begin_.assign(nodes + 1, 0);
  for (const auto& a : g_.arcs()) ++written_begin_[a.from() + 1], ++written_begin_[a.to() + 1];
  for (int n = 0; n < nodes; ++n) written_begin_[n + 1] += written_begin_[n];
  written_at_.resize(written_begin_[nodes]);
  std::vector<int> next(written_begin_.begin(), written_begin_.end() - 1);
  for (int a = 0; a < g_.arcs_size(); ++a) {
    written_at_[next[g_.arcs(a).from()]++] = a;
    written_at_[next[g_.arcs(a).to()]++] = a;
  }
}

// The lengths: the written arcs one by one, the in-cell arcs cell by cell (InCellLengths).
void SubGraphIndex::ComputeLengths() {
  cost_.resize(num_arcs_);
  const double rho = index_.cspace().rho_mm_per_rad();
  for (int a = 0; a < g_.arcs_size(); ++a) cost_[a] = ArcLength(index_.model(), ArcOf(a), rho);
  std::vector<CellPoint> at;
  std::vector<LengthSamples> samples;
  for (int c = 0; c < num_cells(); ++c) InCellLengths(c, &at, &samples);
}

// The lengths of cell c's in-cell arcs, with the cell's C-edges sampled once per pair of end
// orientations; at and samples are scratch space kept from cell to cell.
void SubGraphIndex::InCellLengths(int c, std::vector<CellPoint>* at, std::vector<LengthSamples>* samples) {
  const NodeRange in = CellNodes(c);
  if (in.size() < 2) return;
  const cspace::Model& model = index_.model();
  const double rho = index_.cspace().rho_mm_per_rad();
  const CellKind kind = space_ == Space::kFree ? CellKind::kPrism : CellKind::kItem;
  cspace::CEdgeDef cedges[3];
  CellCEdges(index_.cspace(), space_, c, cedges);
  at->clear();
  for (int n : in) {
    const Node& node = g_.nodes(n);
    int k = 0;
    while (node.cells(k) != c) ++k;
    at->push_back(NodeCellPointWith(index_, space_, node, k, cedges));
  }
  samples->clear();
  for (int i = 0; i < in.size(); ++i)
    for (int j = i + 1; j < in.size(); ++j) {
      const int a = InCellArc(c, i, j, in.size());
      if (a < 0) continue;
      const CellPoint& from = (*at)[i];
      const CellPoint& to = (*at)[j];
      const double lo = std::min(from.phi(), to.phi()), hi = std::max(from.phi(), to.phi());
      auto s = std::find_if(samples->begin(), samples->end(),
                            [&](const LengthSamples& x) { return x.phi_lo == lo && x.phi_hi == hi; });
      if (s == samples->end()) {
        samples->emplace_back();
        SampleCEdges(model, kind, cedges, lo, hi, &samples->back());
        s = samples->end() - 1;
      }
      cost_[a] = ArcLengthFrom(*s, kind, from, to, rho);
    }
}

SubGraphIndex::Bound SubGraphIndex::TargetBound(const std::vector<int>& targets) const {
  Bound b;
  b.g_ = this;
  for (int t : targets) {
    const Node& n = g_.nodes(t);
    const double q[3] = {n.x(), n.y(), n.phi()};
    for (int k = 0; k < 3; ++k) {
      b.lo_[k] = b.empty_ ? q[k] : std::fmin(b.lo_[k], q[k]);
      b.hi_[k] = b.empty_ ? q[k] : std::fmax(b.hi_[k], q[k]);
    }
    b.empty_ = false;
  }
  return b;
}

double SubGraphIndex::Bound::operator()(int n) const {
  if (empty_) return 0;
  const Node& node = g_->g_.nodes(n);
  const fmp::v1::CSpace& cs = g_->index_.cspace();
  auto outside = [](double v, double lo, double hi) { return std::fmax(0.0, std::fmax(lo - v, v - hi)); };
  const double dx = outside(node.x(), lo_[0], hi_[0]), dy = outside(node.y(), lo_[1], hi_[1]);
  double dphi = outside(node.phi(), lo_[2], hi_[2]);
  if (cs.full_circle())
    dphi = std::fmin(dphi, std::fmin(outside(node.phi() + 2 * M_PI, lo_[2], hi_[2]),
                                     outside(node.phi() - 2 * M_PI, lo_[2], hi_[2])));
  const double rho = cs.rho_mm_per_rad();
  return std::fmax(0.0, std::sqrt(dx * dx + dy * dy + rho * rho * dphi * dphi) - kLowerBoundSlackMm);
}

ArcInfo SubGraphIndex::arc(int a) const {
  ArcInfo out;
  if (a < g_.arcs_size()) {
    const fmp::v1::Arc& w = g_.arcs(a);
    out.kind = w.kind();
    out.from = w.from();
    out.to = w.to();
    out.cell = w.cell();
    out.written = a;
    return out;
  }
  const int64_t r = a - g_.arcs_size();
  const int c =
      static_cast<int>(std::upper_bound(cell_arc_begin_.begin(), cell_arc_begin_.end(), r) - cell_arc_begin_.begin()) -
      1;
  // The r-th joined pair of the cell: its pair index, past the unjoined ones before it.
  int64_t pair = r - cell_arc_begin_[c];
  for (int u = unjoined_begin_[c]; u < unjoined_begin_[c + 1] && unjoined_[u] <= pair; ++u) ++pair;
  const int size = cell_begin_[c + 1] - cell_begin_[c];
  int i = 0;
  while (PairIndex(i, size - 1, size) < pair) ++i;
  const int j = static_cast<int>(pair - PairIndex(i, i + 1, size)) + i + 1;
  out.kind = fmp::v1::Arc::KIND_IN_CELL;
  out.cell = c;
  out.from = cell_node_[cell_begin_[c] + i];
  out.to = cell_node_[cell_begin_[c] + j];
  return out;
}

CellPoint SubGraphIndex::AtPosition(int node, int k) const { return NodeCellPoint(index_, space_, g_.nodes(node), k); }

CellPoint SubGraphIndex::At(int node, int cell) const {
  const Node& n = g_.nodes(node);
  for (int k = 0; k < n.cells_size(); ++k)
    if (n.cells(k) == cell) return AtPosition(node, k);
  throw std::logic_error("graph: node " + std::to_string(node) + " is not in cell " + std::to_string(cell));
}

namespace {
CellPoint OnCEdge(double phi) { return MakeCellPoint(0, 0, phi); }
}  // namespace

CellPoint SubGraphIndex::FromAt(int a) const {
  const ArcInfo info = arc(a);
  if (info.kind == fmp::v1::Arc::KIND_ALONG_CEDGE) return OnCEdge(g_.nodes(info.from).phi());
  return At(info.from, info.cell);
}

CellPoint SubGraphIndex::ToAt(int a) const {
  const ArcInfo info = arc(a);
  if (info.kind == fmp::v1::Arc::KIND_ALONG_CEDGE) return OnCEdge(g_.nodes(info.to).phi());
  return At(info.to, info.cell);
}

CellArc SubGraphIndex::ArcOf(int a, bool reversed) const {
  const ArcInfo info = arc(a);
  const fmp::v1::CSpace& cs = index_.cspace();
  CellArc out;
  if (info.kind == fmp::v1::Arc::KIND_ALONG_CEDGE) {
    out.cell_kind = CellKind::kCEdge;
    out.cedges = {cspace::FromProto(cs.cedges(info.cell))};
  } else if (space_ == Space::kFree) {
    out.cell_kind = CellKind::kPrism;
    out.cedges = PrismCEdges(cs, info.cell);
  } else {
    out.cell_kind = CellKind::kItem;
    out.cedges = ItemCEdges(cs, info.cell);
  }
  out.from = FromAt(a);
  out.to = ToAt(a);
  if (reversed) std::swap(out.from, out.to);
  return out;
}

const SubGraphIndex& GraphIndex::cf() const {
  if (!cf_) cf_ = std::make_unique<SubGraphIndex>(index_, graph_.cf(), Space::kFree);
  return *cf_;
}

const SubGraphIndex& GraphIndex::cc() const {
  if (!cc_) cc_ = std::make_unique<SubGraphIndex>(index_, graph_.cc(), Space::kContact);
  return *cc_;
}

}  // namespace fmp::graph
