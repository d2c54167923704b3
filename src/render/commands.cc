#include "render/commands.h"

#include <algorithm>
#include <cmath>

#include "graph/arcs.h"
#include "motion/motion.h"
#include "render/palette.h"
#include "render/slice.h"
#include "render/svg.h"

namespace fmp::render {

namespace {

// v_f (thesis 4.4.2, eq. 4.7 / 4.8) at c: Compute-motion with the accommodation minus without it.
motion::Vec3 Accommodation(const motion::Follower& with, const motion::Follower& without, int i,
                           const graph::Config& c) {
  const motion::Vec3 a = motion::ComputeMotion(with, i, c, {0, 0, 0});
  const motion::Vec3 b = motion::ComputeMotion(without, i, c, {0, 0, 0});
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

// The reference point's nominal arc of every motion, sampled in n pieces; every point is added to
// view.
std::vector<std::vector<Vec2>> MotionTraces(const fmp::v1::Commands& commands, const motion::Follower& f, int n,
                                            geometry::BBox* view) {
  std::vector<std::vector<Vec2>> traces;
  for (const auto& m : commands.motions()) {
    traces.emplace_back();
    const graph::CellArc arc = motion::ArcOf(m);
    for (int k = 0; k <= n; ++k) {
      graph::Config c = graph::AtArc(f.model(), arc, double(k) / n);
      traces.back().push_back({c.x, c.y});
      view->Add({c.x, c.y});
    }
  }
  return traces;
}

std::vector<LegendEntry> CommandsLegend() {
  return {
      LegendLine("#000", 1, "6 3", "workspace box (reference point)"),
      LegendFill(palette::kStaticFill, palette::kStatic, -1, 1, "static objects S"),
      LegendLine(palette::kCompliant, 2.4, "", "COMPLIANT motion: nominal arc"),
      LegendLine(palette::kGuarded, 2.4, "", "GUARDED motion: nominal arc"),
      LegendLine(palette::kGuarded, 2.4, "2 3", "not guaranteed (dotted)"),
      LegendLine(palette::kTcc, 1.2, "", "TCC domain at the arc's end: the"),
      LegendNote("eps_pr circle: the x-y projection of the"),
      LegendNote("eps_pr x eps_phir cylinder"),
      LegendLine(palette::kAccommodation, 1.6, "", "accommodation direction v_f (x-y)"),
      LegendFill(palette::kInitial, palette::kInitial, 0.2, 2, "M at the initial config."),
      LegendFill(palette::kGoal, palette::kGoal, 0.2, 2, "M at the goal config."),
  };
}

// Motion i's nominal arc by type (dotted when not guaranteed) and its TCC circle.
void DrawMotion(SvgDocument* doc, const Transform& t, const fmp::v1::Motion& m, int i, const std::vector<Vec2>& trace) {
  const bool compliant = m.type() == fmp::v1::Motion::TYPE_COMPLIANT;
  Style s;
  s.stroke = compliant ? palette::kCompliant : palette::kGuarded, s.stroke_width = 2.4, s.line_cap = "round";
  s.css_class =
      std::string("motion ") + (compliant ? "compliant" : "guarded") + (m.guaranteed() ? "" : " not-guaranteed");
  if (!m.guaranteed()) s.dash = "2 3";
  s.tooltip = "motion " + std::to_string(i + 1) + ": " + (compliant ? "compliant" : "guarded") +
              (m.guaranteed() ? "" : ", NOT GUARANTEED") + ", ends by " +
              (m.tcf().expected_contacts_size() > 0 ? "TCF" : "TCC");
  doc->Polyline(t.PageFromWorld(trace), s);
  Style c;
  c.stroke = palette::kTcc, c.stroke_width = 1.2, c.css_class = "tcc";
  c.tooltip = "TCC of motion " + std::to_string(i + 1) + ": radius " + Fmt(m.tcc().radius_mm()) + " mm";
  doc->Circle(t.PageFromWorld(Vec2{m.tcc().goal().x(), m.tcc().goal().y()}), m.tcc().radius_mm() * t.scale(), c);
}

// Motion i's accommodation direction v_f at the middle of its arc, an arrow of arrow_px (none when
// it keeps no contact or v_f has no x-y part).
void DrawAccommodation(SvgDocument* doc, const Transform& t, const motion::Follower& with,
                       const motion::Follower& without, const fmp::v1::Motion& m, int i, double arrow_px) {
  if (!m.accommodation() || m.kept_contacts_size() == 0) return;
  const graph::Config mid = graph::AtArc(with.model(), motion::ArcOf(m), 0.5);
  const motion::Vec3 vf = Accommodation(with, without, i, mid);
  const double len = std::hypot(vf[0], vf[1]);
  if (!(len > 0)) return;
  const Vec2 a = t.PageFromWorld(Vec2{mid.x, mid.y});
  const Vec2 b{a.x + arrow_px * vf[0] / len, a.y - arrow_px * vf[1] / len};
  Style v;
  v.stroke = palette::kAccommodation, v.stroke_width = 1.6, v.line_cap = "round", v.css_class = "accommodation";
  v.tooltip = "v_f of motion " + std::to_string(i + 1);
  doc->Line(a, b, v);
  const double ux = (b.x - a.x) / arrow_px, uy = (b.y - a.y) / arrow_px;
  Style head_style = v;
  head_style.css_class = "accommodation-head";
  doc->Polyline({{b.x - 5 * ux - 3 * uy, b.y - 5 * uy + 3 * ux}, b, {b.x - 5 * ux + 3 * uy, b.y - 5 * uy - 3 * ux}},
                head_style);
}

}  // namespace

std::string RenderCommands(const fmp::v1::Commands& commands, const std::string& path, const CommandsOptions& options) {
  const motion::Follower with(commands, path);
  fmp::v1::Commands plain = commands;
  for (auto& m : *plain.mutable_motions()) m.set_accommodation(false);
  const motion::Follower without(plain, path);
  const io::TaskModel& task = with.task();
  geometry::BBox view = TaskViewBox(task);
  const std::vector<std::vector<Vec2>> traces =
      MotionTraces(commands, with, std::max(1, options.samples_per_arc), &view);
  const std::string name = task.proto.name().empty() ? "(unnamed task)" : task.proto.name();
  const std::string head = name + ": " + std::to_string(commands.motions_size()) + " motions";
  const double margin = 16, title_h = 34;
  const double vw = view.xmax - view.xmin, vh = view.ymax - view.ymin;
  const double w = std::max(200.0, options.width_px), h = std::min(1.1 * w, w * vh / vw);
  const Rect area{margin, margin + title_h, margin + w, margin + title_h + h};
  const Transform t = Transform::Fit(view, area);
  const std::vector<LegendEntry> legend = CommandsLegend();
  const double legend_w = LegendWidth(legend, "Legend"), legend_h = LegendHeight(legend);
  SvgDocument doc(area.x1 + 20 + legend_w + margin, std::max(area.y1 + 44, area.y0 + legend_h) + margin);
  doc.SetTitle(head);
  doc.ClipRect("commands-view", area);
  doc.BeginGroup("commands", "clip-path=\"url(#commands-view)\"");
  DrawTaskGround(&doc, t, task);
  for (int which = 0; which < 2; ++which) {
    const std::string color = which == 0 ? palette::kInitial : palette::kGoal;
    Style s;
    s.fill = color, s.fill_opacity = 0.2, s.stroke = color, s.stroke_width = 2, s.css_class = "manipulated";
    doc.Polygon(t.PageFromWorld(geometry::Place(which == 0 ? task.initial : task.goal, task.manipulated.ring)), s);
  }
  for (int i = 0; i < commands.motions_size(); ++i) {
    DrawMotion(&doc, t, commands.motions(i), i, traces[i]);
    DrawAccommodation(&doc, t, with, without, commands.motions(i), i, options.arrow_px);
  }
  doc.EndGroup();
  DrawPageFrame(&doc, t, area, margin, head, legend_w, "Legend", legend);
  return doc.str();
}

}  // namespace fmp::render
