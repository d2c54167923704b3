#include "render/graph_view.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "common/error.h"
#include "graph/index.h"
#include "render/palette.h"
#include "render/svg.h"

namespace fmp::render {

namespace {

// The Cf-graph of the slab shown: which nodes have a cell among its prisms, and its arcs (the
// in-cell arcs of those prisms, graph.proto: the Cf-graph has no other), in increasing index.
struct SlabGraph {
  std::vector<bool> shown;  // per Cf-node
  std::vector<int> arcs;
};
SlabGraph GraphOfSlab(const graph::SubGraphIndex& view, const std::set<int>& prisms, GraphSummary* sum) {
  const fmp::v1::SubGraph& cf = view.proto();
  SlabGraph g;
  g.shown.assign(cf.nodes_size(), false);
  for (int n = 0; n < cf.nodes_size(); ++n) {
    for (int c : cf.nodes(n).cells())
      if (prisms.count(c)) g.shown[n] = true;
    if (g.shown[n]) {
      ++sum->nodes;
      if (cf.nodes(n).kind() == fmp::v1::Node::KIND_SLAB_OVERLAP) ++sum->overlap_nodes;
    }
  }
  for (int p : prisms)
    for (int n : view.CellNodes(p))
      view.ForEachArc(n, [&](int a, int, double, bool forward) {
        if (forward && view.arc(a).cell == p) g.arcs.push_back(a);
      });
  std::sort(g.arcs.begin(), g.arcs.end());
  sum->arcs = static_cast<int>(g.arcs.size());
  return g;
}

// The legend entries the graph adds to the slice's.
std::vector<LegendEntry> GraphLegend() {
  std::vector<LegendEntry> legend;
  auto add = [&](LegendEntry::Swatch sw, const Style& st, const std::string& text) {
    LegendEntry l;
    l.swatch = sw;
    l.style = st;
    l.text = text;
    legend.push_back(l);
  };
  legend.push_back(LegendEntry{});
  add(LegendEntry::Swatch::kNote, Style{}, "Cf-graph of the slab shown:");
  Style arc_style;
  arc_style.stroke = palette::kGraphArc;
  arc_style.stroke_width = 1.4;
  add(LegendEntry::Swatch::kLine, arc_style, "Cf-arc, drawn straight between");
  add(LegendEntry::Swatch::kBlank, Style{}, "its nodes' (x, y): a projection");
  Style mid;
  mid.fill = palette::kGraphMidNode;
  add(LegendEntry::Swatch::kMarker, mid, "Cf-node at the slab's middle phi");
  Style ring;
  ring.fill = "#fff";
  ring.stroke = palette::kGraphOverlapNode;
  ring.stroke_width = 1.6;
  add(LegendEntry::Swatch::kMarker, ring, "slab-overlap Cf-node (on a slab");
  add(LegendEntry::Swatch::kBlank, Style{}, "boundary, shared with the next slab)");
  return legend;
}

// The Cf-arcs (straight between their nodes' (x, y)) and the Cf-nodes shown, over the slice.
void DrawSlabGraph(SvgDocument* doc, const Transform& t, const graph::SubGraphIndex& view, const SlabGraph& g) {
  const fmp::v1::SubGraph& cf = view.proto();
  doc->BeginGroup("cf-arcs");
  for (int a : g.arcs) {
    const graph::ArcInfo arc = view.arc(a);
    const auto& f = cf.nodes(arc.from);
    const auto& to = cf.nodes(arc.to);
    Style s;
    s.stroke = palette::kGraphArc;
    s.stroke_width = 1.4;
    s.opacity = 0.85;
    s.css_class = "cf-arc";
    s.tooltip = "Cf-arc " + std::to_string(a) + ": node " + std::to_string(arc.from) + " - " + std::to_string(arc.to) +
                " in prism " + std::to_string(arc.cell);
    doc->Line(t.PageFromWorld(Vec2{f.x(), f.y()}), t.PageFromWorld(Vec2{to.x(), to.y()}), s);
  }
  doc->EndGroup();
  doc->BeginGroup("cf-nodes");
  for (int n = 0; n < cf.nodes_size(); ++n) {
    if (!g.shown[n]) continue;
    const auto& node = cf.nodes(n);
    const bool overlap = node.kind() == fmp::v1::Node::KIND_SLAB_OVERLAP;
    Style s;
    if (overlap) {
      s.fill = "#fff";
      s.stroke = palette::kGraphOverlapNode;
      s.stroke_width = 1.6;
      s.css_class = "cf-node overlap";
    } else {
      s.fill = palette::kGraphMidNode;
      s.stroke = "#fff";
      s.stroke_width = 0.8;
      s.css_class = "cf-node mid";
    }
    s.tooltip = "Cf-node " + std::to_string(n) + " at (" + Fmt(node.x()) + ", " + Fmt(node.y()) + ", " +
                FormatDeg(node.phi()) + " deg)";
    doc->Circle(t.PageFromWorld(Vec2{node.x(), node.y()}), overlap ? 3.2 : 3, s);
  }
  doc->EndGroup();
}

}  // namespace

std::string RenderGraph(const cspace::CSpaceIndex& index, const std::string& cspace_path, const fmp::v1::Graph& graph,
                        const std::string& graph_path, SliceOptions options, GraphSummary* summary) {
  const fmp::v1::CSpace& cs = index.cspace();
  const SlabAt at = FindSlab(cs, options.phi_rad, cspace_path);
  const fmp::v1::Slab& slab = cs.slabs(at.slab);
  const std::set<int> prisms(slab.prisms().begin(), slab.prisms().end());
  const fmp::v1::SubGraph& cf = graph.cf();
  GraphSummary sum;
  sum.slab = at.slab;
  const graph::SubGraphIndex view(index, cf, graph::Space::kFree, /*lengths=*/false);
  const SlabGraph g = GraphOfSlab(view, prisms, &sum);

  const std::string name = cs.task().name().empty() ? "(unnamed task)" : cs.task().name();
  options.title = name + ": Cf-graph at phi = " + FormatDeg(at.phi_rad) + " deg, slab " + std::to_string(at.slab);
  options.extra_line =
      std::to_string(sum.nodes) + " Cf-nodes (" + std::to_string(sum.overlap_nodes) + " slab-overlap), " +
      std::to_string(sum.arcs) + " Cf-arcs in this slab's prisms; the graph has " + std::to_string(cf.nodes_size()) +
      " Cf-nodes, " + std::to_string(view.num_arcs()) + " Cf-arcs, " + std::to_string(graph.cc().nodes_size()) +
      " Cc-nodes, " +
      std::to_string(graph::SubGraphIndex(index, graph.cc(), graph::Space::kContact, false).num_arcs()) + " Cc-arcs";
  const std::vector<LegendEntry> legend = GraphLegend();
  options.extra_legend.insert(options.extra_legend.end(), legend.begin(), legend.end());
  options.overlay = [&](SvgDocument* doc, const Transform& t, const Rect&, const SlabAt&) {
    DrawSlabGraph(doc, t, view, g);
  };
  std::string svg = RenderSlice(index, cspace_path, options);
  if (summary) *summary = sum;
  return svg;
}

}  // namespace fmp::render
