#include "render/plan.h"

#include "planning/plan_path.h"
#include "planning/references.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "cspace/cedge.h"
#include "cspace/model.h"
#include "graph/arcs.h"
#include "io/task.h"
#include "io/validate.h"
#include "render/slice.h"
#include "render/svg.h"

namespace fmp::render {

namespace {

const char* const kStaticFill = "#b9ad9f";
const char* const kStatic = "#5a4632";
const char* const kFreeTrace = "#1f5fbf";
const char* const kContactTrace = "#e06000";
// Arc labels (Arc-Evaluation): the trace's colour; UNEVALUATED arcs keep the space's colour.
const char* const kCompliant = "#1a9641";
const char* const kGuarded = "#e6a100";
const char* const kAmbiguous = "#d7191c";
const char* const kPatchHalo = "#7b3fb5";

const char* LabelColor(fmp::v1::ArcLabel label, bool free) {
  switch (label) {
    case fmp::v1::ARC_LABEL_COMPLIANT: return kCompliant;
    case fmp::v1::ARC_LABEL_GUARDED: return kGuarded;
    case fmp::v1::ARC_LABEL_AMBIGUOUS: return kAmbiguous;
    default: return free ? kFreeTrace : kContactTrace;
  }
}

// The contacts a contact-space arc keeps (indices into the cspace's contacts, planning::ArcContacts):
// the item's contact, the C-edge's two, or a flat arc's two.
std::string KeptContacts(const fmp::v1::PlanArc& pa) {
  const std::vector<int> kept = planning::ArcContacts(pa);
  if (kept.empty()) return "its contact";
  std::string out = kept.size() == 1 ? "contact " : "contacts ";
  for (size_t k = 0; k < kept.size(); ++k) out += (k ? " and " : "") + std::to_string(kept[k]);
  return pa.kind() == fmp::v1::Arc::KIND_FLAT ? out + " (flat)" : out;
}
const char* const kNodePose = "#6a6a6a";
const char* const kInitial = "#1a9850";
const char* const kGoal = "#c51b7d";

double SansWidth(const std::string& text, double size_px, bool bold = false) {
  return TextWidth(text, size_px) * (bold ? 1.05 : 0.95);
}

std::string Num(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  std::string s = buf;
  if (s == "-0") s = "0";
  return s;
}

// Splits text into lines of at most about width characters, at spaces.
std::vector<std::string> Wrap(const std::string& text, size_t width) {
  std::vector<std::string> lines;
  std::string line, word;
  auto flush_word = [&] {
    if (word.empty()) return;
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      lines.push_back(line);
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
    word.clear();
  };
  for (char c : text) {
    if (c == ' ' || c == '\n' || c == '\t') {
      flush_word();
      if (c == '\n' && !line.empty()) {
        lines.push_back(line);
        line.clear();
      }
    } else {
      word += c;
    }
  }
  flush_word();
  if (!line.empty()) lines.push_back(line);
  return lines;
}

geometry::Pose PoseOf(const fmp::v1::Configuration& c) { return geometry::Pose{c.x(), c.y(), io::PhiRad(c)}; }

}  // namespace

std::string PlanFlagName(fmp::v1::PlanFlag flag) {
  switch (flag) {
    case fmp::v1::PLAN_FLAG_FREE: return "FREE";
    case fmp::v1::PLAN_FLAG_GUARANTEED: return "GUARANTEED";
    case fmp::v1::PLAN_FLAG_NON_GUARANTEED: return "NON_GUARANTEED";
    case fmp::v1::PLAN_FLAG_NON_FEASIBLE: return "NON_FEASIBLE";
    default: return "UNSPECIFIED";
  }
}

std::string RenderPlan(const fmp::v1::Plan& plan, const std::string& path, const PlanOptions& options,
                       PlanSummary* summary) {
  const io::TaskModel task = io::ValidateTask(plan.task(), path, /*warn=*/false);
  const bool feasible = plan.flag() != fmp::v1::PLAN_FLAG_NON_FEASIBLE;

  // The traces in world mm, one per arc (not for a NON_FEASIBLE plan).
  struct Trace {
    bool free = true;
    std::vector<Vec2> points;
    geometry::Pose end;
  };
  std::vector<Trace> traces;
  PlanSummary sum;
  geometry::BBox view = TaskViewBox(task);
  if (feasible && plan.arcs_size() > 0) {
    const cspace::Model model(task);
    planning::CheckPlanReferences(plan, path, model);
    const int n = std::max(1, options.samples_per_arc);
    for (const auto& pa : plan.arcs()) {
      graph::CellArc arc = planning::CellArcOf(pa);
      Trace tr;
      tr.free = pa.space() == fmp::v1::PlanArc::SPACE_FREE;
      for (int k = 0; k <= n; ++k) {
        graph::Config c = graph::AtArc(model, arc, double(k) / n);
        tr.points.push_back({c.x, c.y});
        view.Add({c.x, c.y});
      }
      tr.end = PoseOf(pa.to());
      (tr.free ? sum.free_arcs : sum.contact_arcs)++;
      traces.push_back(std::move(tr));
    }
  }
  sum.arcs = plan.arcs_size();

  // Layout: title lines, the drawing, the legend beside it.
  const std::string name = task.proto.name().empty() ? "(unnamed task)" : task.proto.name();
  const std::string head = feasible ? name + ": plan " + PlanFlagName(plan.flag()) + ", " +
                                          std::to_string(plan.arcs_size()) + " arcs, cost " +
                                          Num("%.6g", plan.cost()) + " mm"
                                    : name + ": plan NON_FEASIBLE (no path)";
  std::vector<std::string> lines;
  if (feasible) {
    lines.push_back(std::to_string(sum.free_arcs) + " arcs in free space, " + std::to_string(sum.contact_arcs) +
                    " in contact; " + std::to_string(plan.iterations_size()) + " Find-Path iterations, " +
                    std::to_string(plan.patches_size()) + " patches; cost in q = (x, y, rho phi), rho = " +
                    Num("%.6g", plan.rho_mm_per_rad()) + " mm/rad");
    lines.push_back("initial (" + Num("%.6g", task.initial.x) + ", " + Num("%.6g", task.initial.y) + ", " +
                    FormatDeg(task.initial.phi_rad) + " deg), goal (" + Num("%.6g", task.goal.x) + ", " +
                    Num("%.6g", task.goal.y) + ", " + FormatDeg(task.goal.phi_rad) + " deg)");
  } else {
    const std::string why = plan.explanation().empty() ? "(no explanation recorded)" : plan.explanation();
    for (const std::string& l : Wrap("Why: " + why, 110)) lines.push_back(l);
  }
  const double margin = 16, legend_px = 12;
  const double title_h = 34 + 20 * lines.size() + 4;
  const double vw = view.xmax - view.xmin, vh = view.ymax - view.ymin;
  double w = std::max(200.0, options.width_px), h = w * vh / vw;
  if (h > 1.1 * w) {
    h = 1.1 * w;
    w = h * vw / vh;
  }
  const Rect area{margin, margin + title_h, margin + w, margin + title_h + h};
  const Transform t = Transform::Fit(view, area);

  std::vector<LegendEntry> legend;
  auto fill = [&](const std::string& color, const std::string& stroke, double opacity, double sw,
                  const std::string& text) { legend.push_back(LegendFill(color, stroke, opacity, sw, text)); };
  auto line = [&](const std::string& color, double width, const std::string& dash, const std::string& text) {
    legend.push_back(LegendLine(color, width, dash, text));
  };
  auto note = [&](const std::string& text) { legend.push_back(LegendNote(text)); };
  const std::string m = task.manipulated.short_name;
  line("#000", 1, "6 3", "workspace box (reference point)");
  fill(kStaticFill, kStatic, -1, 1, "static objects S");
  if (feasible) {
    line(kFreeTrace, 2.4, "", "reference point, free arc");
    line(kContactTrace, 2.4, "6 2", "reference point, contact arc (dashed)");
    line(kCompliant, 2.4, "", "arc COMPLIANT");
    line(kGuarded, 2.4, "", "arc GUARDED");
    line(kAmbiguous, 2.4, "", "arc AMBIGUOUS");
    line(kPatchHalo, 7, "", "patch through contact space");
    fill(kNodePose, kNodePose, 0.06, 0.8, "M '" + m + "' at a path node");
  }
  fill(kInitial, kInitial, 0.2, 2, "M at the initial config.");
  fill(kGoal, kGoal, 0.2, 2, "M at the goal config.");
  if (feasible) {
    LegendEntry ref;
    ref.swatch = LegendEntry::Swatch::kMarker;
    ref.style.fill = "#333";
    ref.text = "path node k: the end of arc k";
    legend.push_back(ref);
    note("Arcs are numbered from 1, in order");
    note("from the initial configuration.");
  }
  const double legend_w = LegendWidth(legend, "Legend", legend_px), legend_h = LegendHeight(legend, legend_px);
  double title_w = SansWidth(head, 18, true);
  for (const auto& l : lines) title_w = std::max(title_w, SansWidth(l, 13));
  const double page_w = std::max(area.x1 + 20 + legend_w, margin + title_w) + margin;
  const double page_h = std::max(area.y1 + 44, area.y0 + legend_h) + margin;
  SvgDocument doc(page_w, page_h);
  doc.SetTitle(head);

  doc.ClipRect("plan-view", area);
  doc.BeginGroup("plan", "clip-path=\"url(#plan-view)\"");
  const geometry::BBox box_world{task.x_min, task.y_min, task.x_max, task.y_max};
  const Rect box_page = t.PageFromWorld(box_world);
  Style box_style;
  box_style.stroke = "#000";
  box_style.stroke_width = 1;
  box_style.dash = "6 3";
  box_style.css_class = "workspace";
  doc.Rectangle(box_page, box_style);
  doc.BeginGroup("statics");
  for (const auto& s : task.statics) {
    Style st;
    st.fill = kStaticFill;
    st.stroke = kStatic;
    st.stroke_width = 1.2;
    st.css_class = "static";
    st.tooltip = s.name;
    doc.Polygon(t.PageFromWorld(s.ring), st);
  }
  doc.EndGroup();

  // M at the path's nodes (light), then the traces over them.
  std::vector<Vec2> node_points;  // page px, node k = end of arc k (1-based), without the goal
  doc.BeginGroup("nodes");
  for (size_t k = 0; k + 1 < traces.size(); ++k) {
    Style s;
    s.fill = kNodePose;
    s.fill_opacity = 0.06;
    s.stroke = kNodePose;
    s.stroke_width = 0.7;
    s.opacity = 0.8;
    s.css_class = "node-pose";
    s.tooltip = "node " + std::to_string(k + 1) + ": end of arc " + std::to_string(k + 1);
    doc.Polygon(t.PageFromWorld(geometry::Place(traces[k].end, task.manipulated.ring)), s);
    node_points.push_back(t.PageFromWorld(Vec2{traces[k].end.x, traces[k].end.y}));
  }
  doc.EndGroup();
  for (int which = 0; which < 2; ++which) {
    const geometry::Pose& pose = which == 0 ? task.initial : task.goal;
    const std::string color = which == 0 ? kInitial : kGoal;
    Style s;
    s.fill = color;
    s.fill_opacity = 0.2;
    s.stroke = color;
    s.stroke_width = 2;
    s.css_class = "manipulated";
    s.tooltip = m + std::string(" at the ") + (which == 0 ? "initial" : "goal") + " configuration";
    doc.Polygon(t.PageFromWorld(geometry::Place(pose, task.manipulated.ring)), s);
  }
  // Find-Patches' patches: a halo under their arcs.
  doc.BeginGroup("patches");
  for (size_t k = 0; k < traces.size(); ++k) {
    if (!plan.arcs(k).has_patch()) continue;
    Style s;
    s.stroke = kPatchHalo;
    s.stroke_width = 7;
    s.opacity = 0.3;
    s.line_cap = "round";
    s.css_class = "patch-halo";
    s.tooltip = "patch " + std::to_string(plan.arcs(k).patch()) + ", arc " + std::to_string(k + 1);
    doc.Polyline(t.PageFromWorld(traces[k].points), s);
  }
  doc.EndGroup();
  doc.BeginGroup("traces");
  std::vector<std::vector<Vec2>> trace_pages;
  for (size_t k = 0; k < traces.size(); ++k) {
    const fmp::v1::PlanArc& pa = plan.arcs(k);
    Style s;
    s.stroke = LabelColor(pa.label(), traces[k].free);
    s.stroke_width = 2.4;
    if (!traces[k].free) s.dash = "6 2";
    s.line_cap = "round";
    s.css_class = traces[k].free ? "trace free" : "trace contact";
    std::string label = fmp::v1::ArcLabel_Name(pa.label());
    label = label.substr(label.find("LABEL_") + 6);
    s.tooltip = "arc " + std::to_string(k + 1) + " (" + (traces[k].free ? "free" : "contact, keeps " + KeptContacts(pa)) +
                ", " + label + (pa.has_patch() ? ", patch " + std::to_string(pa.patch()) : "") + ", cost " +
                Num("%.4g", pa.cost()) + " mm)";
    trace_pages.push_back(t.PageFromWorld(traces[k].points));
    doc.Polyline(trace_pages.back(), s);
  }
  doc.EndGroup();
  doc.BeginGroup("node-markers");
  for (Vec2 p : node_points) {
    Style s;
    s.fill = "#333";
    s.stroke = "#fff";
    s.stroke_width = 0.8;
    s.css_class = "node";
    doc.Circle(p, 2.6, s);
  }
  struct Marker {
    Vec2 p;
    std::string text, color;
  };
  std::vector<Marker> markers;
  for (int which = 0; which < 2; ++which) {
    const geometry::Pose& pose = which == 0 ? task.initial : task.goal;
    Marker mk{t.PageFromWorld(Vec2{pose.x, pose.y}), which == 0 ? "initial" : "goal",
              which == 0 ? kInitial : kGoal};
    Style s;
    s.fill = mk.color;
    s.stroke = "#fff";
    s.stroke_width = 1.2;
    s.css_class = "reference-point";
    doc.Circle(mk.p, 4.5, s);
    markers.push_back(mk);
  }
  doc.EndGroup();
  doc.EndGroup();  // plan

  // Labels: initial and goal first, then the node numbers.
  LabelPlacer placer(area.Inflated(-2));
  for (const Marker& mk : markers) placer.Reserve(Rect{mk.p.x, mk.p.y, mk.p.x, mk.p.y}.Inflated(5.5));
  for (Vec2 p : node_points) placer.Reserve(Rect{p.x, p.y, p.x, p.y}.Inflated(3));
  for (const auto& tp : trace_pages)
    for (size_t k = 0; k + 1 < tp.size(); ++k) placer.ReserveSegment(tp[k], tp[k + 1], 1.7);
  struct Pending {
    PlacedLabel label;
    std::string color, css;
  };
  std::vector<Pending> drawn;
  for (const Marker& mk : markers)
    if (auto l = placer.Place(mk.p, mk.text, 13, 10, {-1, -1})) drawn.push_back({*l, mk.color, "label config"});
  for (size_t k = 0; k < node_points.size(); ++k) {
    if (auto l = placer.Place(node_points[k], std::to_string(k + 1), 12, 9, {1, -1})) {
      drawn.push_back({*l, "#222", "label node"});
      ++sum.labels;
    } else {
      ++sum.labels_skipped;
    }
  }
  doc.BeginGroup("labels");
  for (const Pending& p : drawn) DrawLabel(&doc, p.label, p.color, p.css);
  doc.EndGroup();

  Style frame;
  frame.stroke = "#888";
  frame.stroke_width = 0.8;
  doc.Rectangle(area, frame);

  doc.BeginGroup("title");
  TextStyle t1;
  t1.size_px = 18;
  t1.bold = true;
  doc.Text({margin, margin + 18}, head, t1);
  TextStyle t2;
  t2.size_px = 13;
  if (!feasible) t2.fill = "#a00";
  for (size_t k = 0; k < lines.size(); ++k) doc.Text({margin, margin + 42 + 20 * k}, lines[k], t2);
  doc.EndGroup();

  DrawScaleBar(&doc, t, {area.x0, area.y1 + 32}, 120);
  if (sum.labels_skipped > 0) {
    TextStyle n;
    n.size_px = 11;
    n.fill = "#a00";
    const std::string text = std::to_string(sum.labels_skipped) + " of " + std::to_string(node_points.size()) +
                             " node labels left out for lack of room: hover a node's outline for its number";
    doc.Text({area.x0 + 160, area.y1 + 32}, text, n);
    doc.SetSize(std::max(doc.width(), area.x0 + 160 + SansWidth(text, 11) + margin), doc.height());
  }
  DrawLegend(&doc, {area.x1 + 20, area.y0}, legend_w, "Legend", legend, legend_px);
  if (summary) *summary = sum;
  return doc.str();
}

}  // namespace fmp::render
