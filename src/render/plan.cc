#include "render/plan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "cspace/cedge.h"
#include "cspace/model.h"
#include "graph/arcs.h"
#include "io/task.h"
#include "io/validate.h"
#include "planning/plan_path.h"
#include "planning/references.h"
#include "render/palette.h"
#include "render/slice.h"
#include "render/svg.h"

namespace fmp::render {

namespace {

// Arc labels (Arc-Evaluation): the trace's colour; UNEVALUATED arcs keep the space's colour.
const char* LabelColor(fmp::v1::ArcLabel label, bool free) {
  switch (label) {
    case fmp::v1::ARC_LABEL_COMPLIANT:
      return palette::kCompliant;
    case fmp::v1::ARC_LABEL_GUARDED:
      return palette::kGuarded;
    case fmp::v1::ARC_LABEL_AMBIGUOUS:
      return palette::kAmbiguous;
    default:
      return free ? palette::kFreeArc : palette::kContactArc;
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

// The reference point's trace along one plan arc, in world mm.
struct Trace {
  bool free = true;
  std::vector<Vec2> points;
  geometry::Pose end;
};

// The traces of a feasible plan's arcs (none for a NON_FEASIBLE plan), each sampled in n pieces;
// every point is added to view, and the arcs are counted in sum.
std::vector<Trace> PlanTraces(const fmp::v1::Plan& plan, const io::TaskModel& task, const std::string& path, int n,
                              geometry::BBox* view, PlanSummary* sum) {
  std::vector<Trace> traces;
  if (plan.flag() == fmp::v1::PLAN_FLAG_NON_FEASIBLE || plan.arcs_size() == 0) return traces;
  const cspace::Model model(task);
  planning::CheckPlanReferences(plan, path, model);
  for (const auto& pa : plan.arcs()) {
    graph::CellArc arc = planning::CellArcOf(pa);
    Trace tr;
    tr.free = pa.space() == fmp::v1::PlanArc::SPACE_FREE;
    for (int k = 0; k <= n; ++k) {
      graph::Config c = graph::AtArc(model, arc, double(k) / n);
      tr.points.push_back({c.x, c.y});
      view->Add({c.x, c.y});
    }
    tr.end = PoseOf(pa.to());
    (tr.free ? sum->free_arcs : sum->contact_arcs)++;
    traces.push_back(std::move(tr));
  }
  return traces;
}

// The title: "task: plan FLAG, N arcs, cost C mm" and the lines under it (for a NON_FEASIBLE plan,
// the plan's explanation).
std::string PlanHeading(const fmp::v1::Plan& plan, const std::string& name) {
  if (plan.flag() == fmp::v1::PLAN_FLAG_NON_FEASIBLE) return name + ": plan NON_FEASIBLE (no path)";
  return name + ": plan " + PlanFlagName(plan.flag()) + ", " + std::to_string(plan.arcs_size()) + " arcs, cost " +
         Printf("%.6g", plan.cost()) + " mm";
}

std::vector<std::string> PlanTitleLines(const fmp::v1::Plan& plan, const io::TaskModel& task, const PlanSummary& sum) {
  std::vector<std::string> lines;
  if (plan.flag() == fmp::v1::PLAN_FLAG_NON_FEASIBLE) {
    const std::string why = plan.explanation().empty() ? "(no explanation recorded)" : plan.explanation();
    for (const std::string& l : Wrap("Why: " + why, 110)) lines.push_back(l);
    return lines;
  }
  lines.push_back(std::to_string(sum.free_arcs) + " arcs in free space, " + std::to_string(sum.contact_arcs) +
                  " in contact; " + std::to_string(plan.iterations_size()) + " Find-Path iterations, " +
                  std::to_string(plan.patches_size()) +
                  " patches; cost in q = (x, y, rho phi), rho = " + Printf("%.6g", plan.rho_mm_per_rad()) + " mm/rad");
  lines.push_back("initial (" + Printf("%.6g", task.initial.x) + ", " + Printf("%.6g", task.initial.y) + ", " +
                  FormatDeg(task.initial.phi_rad) + " deg), goal (" + Printf("%.6g", task.goal.x) + ", " +
                  Printf("%.6g", task.goal.y) + ", " + FormatDeg(task.goal.phi_rad) + " deg)");
  return lines;
}

std::vector<LegendEntry> PlanLegend(const io::TaskModel& task, bool feasible) {
  std::vector<LegendEntry> legend;
  legend.push_back(LegendLine("#000", 1, "6 3", "workspace box (reference point)"));
  legend.push_back(LegendFill(palette::kStaticFill, palette::kStatic, -1, 1, "static objects S"));
  if (feasible) {
    legend.push_back(LegendLine(palette::kFreeArc, 2.4, "", "reference point, free arc"));
    legend.push_back(LegendLine(palette::kContactArc, 2.4, "6 2", "reference point, contact arc (dashed)"));
    legend.push_back(LegendLine(palette::kCompliant, 2.4, "", "arc COMPLIANT"));
    legend.push_back(LegendLine(palette::kGuarded, 2.4, "", "arc GUARDED"));
    legend.push_back(LegendLine(palette::kAmbiguous, 2.4, "", "arc AMBIGUOUS"));
    legend.push_back(LegendLine(palette::kPatch, 7, "", "patch through contact space"));
    legend.push_back(LegendFill(palette::kNodePose, palette::kNodePose, 0.06, 0.8,
                                "M '" + task.manipulated.short_name + "' at a path node"));
  }
  legend.push_back(LegendFill(palette::kInitial, palette::kInitial, 0.2, 2, "M at the initial config."));
  legend.push_back(LegendFill(palette::kGoal, palette::kGoal, 0.2, 2, "M at the goal config."));
  if (feasible) {
    LegendEntry ref;
    ref.swatch = LegendEntry::Swatch::kMarker;
    ref.style.fill = "#333";
    ref.text = "path node k: the end of arc k";
    legend.push_back(ref);
    legend.push_back(LegendNote("Arcs are numbered from 1, in order"));
    legend.push_back(LegendNote("from the initial configuration."));
  }
  return legend;
}

// What the labels are placed around: the path's nodes, the initial and goal reference points and
// the traces (page px).
struct PlanMarker {
  Vec2 p;
  std::string text, color;
};
struct PlanDrawing {
  std::vector<Vec2> node_points;  // node k = end of arc k (1-based), without the goal
  std::vector<PlanMarker> markers;
  std::vector<std::vector<Vec2>> trace_pages;
};

// M at the path's nodes (light), every node but the goal.
void DrawNodePoses(SvgDocument* doc, const Transform& t, const io::TaskModel& task, const std::vector<Trace>& traces,
                   PlanDrawing* drawing) {
  doc->BeginGroup("nodes");
  for (size_t k = 0; k + 1 < traces.size(); ++k) {
    Style s;
    s.fill = palette::kNodePose;
    s.fill_opacity = 0.06;
    s.stroke = palette::kNodePose;
    s.stroke_width = 0.7;
    s.opacity = 0.8;
    s.css_class = "node-pose";
    s.tooltip = "node " + std::to_string(k + 1) + ": end of arc " + std::to_string(k + 1);
    doc->Polygon(t.PageFromWorld(geometry::Place(traces[k].end, task.manipulated.ring)), s);
    drawing->node_points.push_back(t.PageFromWorld(Vec2{traces[k].end.x, traces[k].end.y}));
  }
  doc->EndGroup();
}

// M at the initial and goal configurations.
void DrawEndPoses(SvgDocument* doc, const Transform& t, const io::TaskModel& task) {
  for (int which = 0; which < 2; ++which) {
    const geometry::Pose& pose = which == 0 ? task.initial : task.goal;
    const std::string color = which == 0 ? palette::kInitial : palette::kGoal;
    Style s;
    s.fill = color;
    s.fill_opacity = 0.2;
    s.stroke = color;
    s.stroke_width = 2;
    s.css_class = "manipulated";
    s.tooltip =
        task.manipulated.short_name + std::string(" at the ") + (which == 0 ? "initial" : "goal") + " configuration";
    doc->Polygon(t.PageFromWorld(geometry::Place(pose, task.manipulated.ring)), s);
  }
}

// Find-Patches' patches: a halo under their arcs.
void DrawPatchHalos(SvgDocument* doc, const Transform& t, const fmp::v1::Plan& plan, const std::vector<Trace>& traces) {
  doc->BeginGroup("patches");
  for (size_t k = 0; k < traces.size(); ++k) {
    if (!plan.arcs(k).has_patch()) continue;
    Style s;
    s.stroke = palette::kPatch;
    s.stroke_width = 7;
    s.opacity = 0.3;
    s.line_cap = "round";
    s.css_class = "patch-halo";
    s.tooltip = "patch " + std::to_string(plan.arcs(k).patch()) + ", arc " + std::to_string(k + 1);
    doc->Polyline(t.PageFromWorld(traces[k].points), s);
  }
  doc->EndGroup();
}

// The reference point's trace along every arc, coloured by its label.
void DrawTraces(SvgDocument* doc, const Transform& t, const fmp::v1::Plan& plan, const std::vector<Trace>& traces,
                PlanDrawing* drawing) {
  doc->BeginGroup("traces");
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
    s.tooltip = "arc " + std::to_string(k + 1) + " (" +
                (traces[k].free ? "free" : "contact, keeps " + KeptContacts(pa)) + ", " + label +
                (pa.has_patch() ? ", patch " + std::to_string(pa.patch()) : "") + ", cost " +
                Printf("%.4g", pa.cost()) + " mm)";
    drawing->trace_pages.push_back(t.PageFromWorld(traces[k].points));
    doc->Polyline(drawing->trace_pages.back(), s);
  }
  doc->EndGroup();
}

// The node markers and the initial and goal reference points.
void DrawMarkers(SvgDocument* doc, const Transform& t, const io::TaskModel& task, PlanDrawing* drawing) {
  doc->BeginGroup("node-markers");
  for (Vec2 p : drawing->node_points) {
    Style s;
    s.fill = "#333";
    s.stroke = "#fff";
    s.stroke_width = 0.8;
    s.css_class = "node";
    doc->Circle(p, 2.6, s);
  }
  for (int which = 0; which < 2; ++which) {
    const geometry::Pose& pose = which == 0 ? task.initial : task.goal;
    PlanMarker mk{t.PageFromWorld(Vec2{pose.x, pose.y}), which == 0 ? "initial" : "goal",
                  which == 0 ? palette::kInitial : palette::kGoal};
    Style s;
    s.fill = mk.color;
    s.stroke = "#fff";
    s.stroke_width = 1.2;
    s.css_class = "reference-point";
    doc->Circle(mk.p, 4.5, s);
    drawing->markers.push_back(mk);
  }
  doc->EndGroup();
}

// The plan's view, clipped to area: the task, the node poses, the initial and goal poses, the
// patches' halos, the traces and the markers.
PlanDrawing DrawPlanView(SvgDocument* doc, const Transform& t, const Rect& area, const io::TaskModel& task,
                         const fmp::v1::Plan& plan, const std::vector<Trace>& traces) {
  PlanDrawing drawing;
  doc->ClipRect("plan-view", area);
  doc->BeginGroup("plan", "clip-path=\"url(#plan-view)\"");
  DrawTaskGround(doc, t, task, "statics");
  DrawNodePoses(doc, t, task, traces, &drawing);
  DrawEndPoses(doc, t, task);
  DrawPatchHalos(doc, t, plan, traces);
  DrawTraces(doc, t, plan, traces, &drawing);
  DrawMarkers(doc, t, task, &drawing);
  doc->EndGroup();  // plan
  return drawing;
}

// Labels: initial and goal first, then the node numbers; counted in sum.
void DrawPlanLabels(SvgDocument* doc, const Rect& area, const PlanDrawing& drawing, PlanSummary* sum) {
  LabelPlacer placer(area.Inflated(-2));
  for (const PlanMarker& mk : drawing.markers) placer.Reserve(Rect{mk.p.x, mk.p.y, mk.p.x, mk.p.y}.Inflated(5.5));
  for (Vec2 p : drawing.node_points) placer.Reserve(Rect{p.x, p.y, p.x, p.y}.Inflated(3));
  for (const auto& tp : drawing.trace_pages)
    for (size_t k = 0; k + 1 < tp.size(); ++k) placer.ReserveSegment(tp[k], tp[k + 1], 1.7);
  struct Pending {
    PlacedLabel label;
    std::string color, css;
  };
  std::vector<Pending> drawn;
  for (const PlanMarker& mk : drawing.markers)
    if (auto l = placer.Place(mk.p, mk.text, 13, 10, {-1, -1})) drawn.push_back({*l, mk.color, "label config"});
  for (size_t k = 0; k < drawing.node_points.size(); ++k) {
    if (auto l = placer.Place(drawing.node_points[k], std::to_string(k + 1), 12, 9, {1, -1})) {
      drawn.push_back({*l, "#222", "label node"});
      ++sum->labels;
    } else {
      ++sum->labels_skipped;
    }
  }
  doc->BeginGroup("labels");
  for (const Pending& p : drawn) DrawLabel(doc, p.label, p.color, p.css);
  doc->EndGroup();
}

}  // namespace

std::string PlanFlagName(fmp::v1::PlanFlag flag) {
  switch (flag) {
    case fmp::v1::PLAN_FLAG_FREE:
      return "FREE";
    case fmp::v1::PLAN_FLAG_GUARANTEED:
      return "GUARANTEED";
    case fmp::v1::PLAN_FLAG_NON_GUARANTEED:
      return "NON_GUARANTEED";
    case fmp::v1::PLAN_FLAG_NON_FEASIBLE:
      return "NON_FEASIBLE";
    default:
      return "UNSPECIFIED";
  }
}

std::string RenderPlan(const fmp::v1::Plan& plan, const std::string& path, const PlanOptions& options,
                       PlanSummary* summary) {
  const io::TaskModel task = io::ValidateTask(plan.task(), path, /*warn=*/false);
  const bool feasible = plan.flag() != fmp::v1::PLAN_FLAG_NON_FEASIBLE;
  PlanSummary sum;
  geometry::BBox view = TaskViewBox(task);
  const std::vector<Trace> traces = PlanTraces(plan, task, path, std::max(1, options.samples_per_arc), &view, &sum);
  sum.arcs = plan.arcs_size();

  const std::string name = task.proto.name().empty() ? "(unnamed task)" : task.proto.name();
  const std::string head = PlanHeading(plan, name);
  const std::vector<std::string> lines = PlanTitleLines(plan, task, sum);
  const double legend_px = 12;
  const std::vector<LegendEntry> legend = PlanLegend(task, feasible);
  const ViewPage page = LayoutViewPage(view, options.width_px, head, lines, legend, legend_px);
  const Rect& area = page.area;
  const Transform t = Transform::Fit(view, area);
  SvgDocument doc(page.width, page.height);
  doc.SetTitle(head);

  const PlanDrawing drawing = DrawPlanView(&doc, t, area, task, plan, traces);
  DrawPlanLabels(&doc, area, drawing, &sum);
  DrawViewPageFrame(&doc, t, page, head, lines, feasible ? "#000" : palette::kWarning);
  if (sum.labels_skipped > 0) {
    TextStyle n;
    n.size_px = 11;
    n.fill = palette::kWarning;
    const std::string text = std::to_string(sum.labels_skipped) + " of " + std::to_string(drawing.node_points.size()) +
                             " node labels left out for lack of room: hover a node's outline for its number";
    doc.Text({area.x0 + 160, area.y1 + 32}, text, n);
    doc.SetSize(std::max(doc.width(), area.x0 + 160 + SansWidth(text, 11) + page.margin), doc.height());
  }
  DrawLegend(&doc, {area.x1 + 20, area.y0}, page.legend_width, "Legend", legend, legend_px);
  if (summary) *summary = sum;
  return doc.str();
}

}  // namespace fmp::render
