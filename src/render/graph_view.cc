#include "render/graph_view.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "common/error.h"
#include "graph/index.h"
#include "render/svg.h"

namespace fmp::render {

namespace {

const char* const kArc = "#6a3d9a";
const char* const kMidNode = "#6a3d9a";
const char* const kOverlapNode = "#b15928";

}  // namespace

std::string RenderGraph(const cspace::CSpaceIndex& index, const std::string& cspace_path,
                        const fmp::v1::Graph& graph, const std::string& graph_path, SliceOptions options,
                        GraphSummary* summary) {
  const fmp::v1::CSpace& cs = index.cspace();
  const SlabAt at = FindSlab(cs, options.phi_rad, cspace_path);
  const fmp::v1::Slab& slab = cs.slabs(at.slab);
  const std::set<int> prisms(slab.prisms().begin(), slab.prisms().end());
  const fmp::v1::SubGraph& cf = graph.cf();

  GraphSummary sum;
  sum.slab = at.slab;
  std::vector<bool> shown(cf.nodes_size(), false);
  for (int n = 0; n < cf.nodes_size(); ++n) {
    for (int c : cf.nodes(n).cells())
      if (prisms.count(c)) shown[n] = true;
    if (shown[n]) {
      ++sum.nodes;
      if (cf.nodes(n).kind() == fmp::v1::Node::KIND_SLAB_OVERLAP) ++sum.overlap_nodes;
    }
  }
  // The in-cell arcs of the slab's prisms (the Cf-graph has no other), in increasing index.
  const graph::SubGraphIndex view(index, cf, graph::Space::kFree, /*lengths=*/false);
  std::vector<int> arcs;
  for (int p : prisms) {
    const graph::NodeRange in = view.CellNodes(p);
    for (int i = 0; i < in.size(); ++i)
      view.ForEachArc(in[i], [&](int a, int other, double, bool forward) {
        if (forward && view.arc(a).cell == p) arcs.push_back(a);
      });
  }
  std::sort(arcs.begin(), arcs.end());
  arcs.erase(std::unique(arcs.begin(), arcs.end()), arcs.end());
  sum.arcs = static_cast<int>(arcs.size());

  const std::string name = cs.task().name().empty() ? "(unnamed task)" : cs.task().name();
  options.title = name + ": Cf-graph at phi = " + FormatDeg(at.phi_rad) + " deg, slab " + std::to_string(at.slab);
  options.extra_line = std::to_string(sum.nodes) + " Cf-nodes (" + std::to_string(sum.overlap_nodes) +
                       " slab-overlap), " + std::to_string(sum.arcs) + " Cf-arcs in this slab's prisms; the graph has " +
                       std::to_string(cf.nodes_size()) + " Cf-nodes, " + std::to_string(view.num_arcs()) +
                       " Cf-arcs, " + std::to_string(graph.cc().nodes_size()) + " Cc-nodes, " +
                       std::to_string(graph::SubGraphIndex(index, graph.cc(), graph::Space::kContact, false).num_arcs()) +
                       " Cc-arcs";
  auto add = [&](LegendEntry::Swatch sw, const Style& st, const std::string& text) {
    LegendEntry l;
    l.swatch = sw;
    l.style = st;
    l.text = text;
    options.extra_legend.push_back(l);
  };
  LegendEntry blank;
  options.extra_legend.push_back(blank);
  add(LegendEntry::Swatch::kNote, Style{}, "Cf-graph of the slab shown:");
  Style arc_style;
  arc_style.stroke = kArc;
  arc_style.stroke_width = 1.4;
  add(LegendEntry::Swatch::kLine, arc_style, "Cf-arc, drawn straight between");
  add(LegendEntry::Swatch::kBlank, Style{}, "its nodes' (x, y): a projection");
  Style mid;
  mid.fill = kMidNode;
  add(LegendEntry::Swatch::kMarker, mid, "Cf-node at the slab's middle phi");
  Style ring;
  ring.fill = "#fff";
  ring.stroke = kOverlapNode;
  ring.stroke_width = 1.6;
  add(LegendEntry::Swatch::kMarker, ring, "slab-overlap Cf-node (on a slab");
  add(LegendEntry::Swatch::kBlank, Style{}, "boundary, shared with the next slab)");

  options.overlay = [&](SvgDocument* doc, const Transform& t, const Rect&, const SlabAt&) {
    doc->BeginGroup("cf-arcs");
    for (int a : arcs) {
      const graph::ArcInfo arc = view.arc(a);
      const auto& f = cf.nodes(arc.from);
      const auto& g = cf.nodes(arc.to);
      Style s;
      s.stroke = kArc;
      s.stroke_width = 1.4;
      s.opacity = 0.85;
      s.css_class = "cf-arc";
      s.tooltip = "Cf-arc " + std::to_string(a) + ": node " + std::to_string(arc.from) + " - " +
                  std::to_string(arc.to) + " in prism " + std::to_string(arc.cell);
      doc->Line(t.PageFromWorld(Vec2{f.x(), f.y()}), t.PageFromWorld(Vec2{g.x(), g.y()}), s);
    }
    doc->EndGroup();
    doc->BeginGroup("cf-nodes");
    for (int n = 0; n < cf.nodes_size(); ++n) {
      if (!shown[n]) continue;
      const auto& node = cf.nodes(n);
      const bool overlap = node.kind() == fmp::v1::Node::KIND_SLAB_OVERLAP;
      Style s;
      if (overlap) {
        s.fill = "#fff";
        s.stroke = kOverlapNode;
        s.stroke_width = 1.6;
        s.css_class = "cf-node overlap";
      } else {
        s.fill = kMidNode;
        s.stroke = "#fff";
        s.stroke_width = 0.8;
        s.css_class = "cf-node mid";
      }
      s.tooltip = "Cf-node " + std::to_string(n) + " at (" + Fmt(node.x()) + ", " + Fmt(node.y()) + ", " +
                  FormatDeg(node.phi()) + " deg)";
      doc->Circle(t.PageFromWorld(Vec2{node.x(), node.y()}), overlap ? 3.2 : 3, s);
    }
    doc->EndGroup();
  };
  std::string svg = RenderSlice(index, cspace_path, options);
  if (summary) *summary = sum;
  return svg;
}

}  // namespace fmp::render
