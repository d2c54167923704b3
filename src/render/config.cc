#include "render/config.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/palette.h"
#include "render/slice.h"
#include "render/svg.h"

namespace fmp::render {

namespace {

std::string N6(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", std::fabs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

// The world point where basic contact k acts at c_A: the manipulated vertex (type B) or the
// static vertex (type A).
Vec2 ContactPoint(const planning::Evaluator& ev, int k, const planning::Configuration& c_A) {
  const cspace::ContactDef& d = ev.index().Def(k);
  if (ev.index().contacts()[k].type_a) return d.b0;
  return geometry::Rotate(c_A.phi, d.a0) + Vec2{c_A.x, c_A.y};
}

// The angular range (rad) of the planar parts of a force domain's generators about `mid`, or
// false when they surround the origin (no wedge to draw).
bool Wedge(const uncertainty::ForceDomain& g, double mid, double* lo, double* hi) {
  *lo = INFINITY;
  *hi = -INFINITY;
  for (const uncertainty::Vec3& v : g.generators) {
    if (std::hypot(v[0], v[1]) < 1e-12) return false;
    double a = std::remainder(std::atan2(v[1], v[0]) - mid, 2 * M_PI);
    *lo = std::min(*lo, a);
    *hi = std::max(*hi, a);
  }
  if (*hi - *lo >= M_PI) return false;
  *lo += mid;
  *hi += mid;
  return true;
}

// The world region drawn: the object at c_o and its ghosts, with a margin of half the object's size.
geometry::BBox ConfigView(const io::TaskModel& task, const planning::ConfigurationVerdict& v) {
  const geometry::Pose at{v.c.x, v.c.y, v.c.phi};
  geometry::BBox view = geometry::BoundingBox(geometry::Place(at, task.manipulated.ring));
  for (const planning::SituationVerdict& s : v.situations)
    for (Vec2 p : geometry::Place({s.c_A.x, s.c_A.y, s.c_A.phi}, task.manipulated.ring)) view.Add(p);
  const double size = std::max(view.xmax - view.xmin, view.ymax - view.ymin);
  return {view.xmin - 0.5 * size, view.ymin - 0.5 * size, view.xmax + 0.5 * size, view.ymax + 0.5 * size};
}

std::vector<LegendEntry> ConfigLegend() {
  return {
      LegendFill(palette::kStaticFill, palette::kStatic, -1, 1, "static objects S"),
      LegendFill(palette::kManipulated, palette::kManipulated, 0.25, 2, "M at the observed configuration c_o"),
      LegendLine(palette::kCommand, 2, "", "commanded velocity v_t (x, y part)"),
      LegendLine(palette::kCompliant, 1.5, "5 3", "M at c_A: a compliant situation"),
      LegendLine(palette::kNotCompliant, 1.5, "5 3", "M at c_A: a non-compliant one"),
      LegendFill(palette::kCompliant, "none", 0.25, -1, "force domain of a contact (planar"),
      LegendNote("directions of its reactions, every deviation)"),
  };
}

// The title (the task and the verdict) and the line under it (c_o, v_t, the situations).
void DrawConfigTitle(SvgDocument* doc, double margin, const std::string& head,
                     const planning::ConfigurationVerdict& v) {
  doc->SetTitle(head);
  TextStyle title;
  title.size_px = 18;
  title.bold = true;
  title.css_class = "title";
  doc->Text({margin, margin + 20}, head, title);
  TextStyle sub;
  sub.size_px = 13;
  std::string line = "c_o (" + N6(v.c.x) + ", " + N6(v.c.y) + ", " + FormatDeg(v.c.phi) + " deg), v_t (" +
                     N6(v.v_t[0]) + ", " + N6(v.v_t[1]) + ", " + N6(v.v_t[2]) + ") in q; " +
                     std::to_string(v.situations.size()) + " compatible situations";
  if (v.distinguishability_known)
    line += v.distinguishable ? ", distinguishable"
                              : ", force domains of [" + std::to_string(v.overlap_a) + "] and [" +
                                    std::to_string(v.overlap_b) + "] overlap";
  doc->Text({margin, margin + 44}, line, sub);
}

// M at the nominal contact configuration c_A of every compatible situation, dashed.
void DrawGhosts(SvgDocument* doc, const Transform& t, const io::TaskModel& task, const planning::Evaluator& ev,
                const planning::ConfigurationVerdict& v) {
  for (size_t k = 0; k < v.situations.size(); ++k) {
    const planning::SituationVerdict& s = v.situations[k];
    const std::string color = s.compliant() ? palette::kCompliant : palette::kNotCompliant;
    Style ghost;
    ghost.stroke = color;
    ghost.stroke_width = 1.2;
    ghost.dash = "5 3";
    ghost.css_class = s.compliant() ? "ghost compliant" : "ghost not-compliant";
    ghost.tooltip = "[" + std::to_string(k) + "] " + planning::SituationLabel(ev, s.situation) + ": " +
                    planning::ReasonText(s.reason);
    doc->Polygon(t.PageFromWorld(geometry::Place({s.c_A.x, s.c_A.y, s.c_A.phi}, task.manipulated.ring)), ghost);
  }
}

// The force domain of each basic contact once (its single situation, or the first holding it), as
// a wedge of arm_px at its contact point, or a disc where it holds every planar direction.
void DrawForceDomains(SvgDocument* doc, const Transform& t, const planning::Evaluator& ev,
                      const planning::ConfigurationVerdict& v, double arm_px) {
  std::vector<bool> drawn(ev.index().contacts().size(), false);
  for (const planning::SituationVerdict& s : v.situations)
    for (const planning::ContactVerdict& c : s.contacts) {
      if (drawn[c.contact]) continue;
      drawn[c.contact] = true;
      uncertainty::ForceDomain g = uncertainty::GeneralizedForceDomain({c.range}, ev.bounds());
      double lo, hi;
      Vec2 o = t.PageFromWorld(ContactPoint(ev, c.contact, c.c_A));
      Style wedge;
      wedge.fill = c.compliant() ? palette::kCompliant : palette::kNotCompliant;
      wedge.fill_opacity = 0.25;
      wedge.stroke = wedge.fill;
      wedge.stroke_width = 0.8;
      wedge.css_class = "force-domain";
      wedge.tooltip = ev.index().contacts()[c.contact].label + ": " + c.region.Describe();
      if (Wedge(g, c.range.theta0, &lo, &hi)) {
        std::vector<Vec2> pts = {o};
        for (int i = 0; i <= 16; ++i) {
          double a = lo + (hi - lo) * i / 16;
          pts.push_back({o.x + arm_px * std::cos(a), o.y - arm_px * std::sin(a)});  // page y is down
        }
        doc->Polygon(pts, wedge);
      } else {
        doc->Circle(o, arm_px, wedge);  // every planar direction
      }
    }
}

// M at c_o, the commanded velocity's (x, y) part as an arrow of arm_px, and the reference point.
void DrawObjectAndCommand(SvgDocument* doc, const Transform& t, const io::TaskModel& task,
                          const planning::ConfigurationVerdict& v, double arm_px) {
  Style obj;
  obj.fill = palette::kManipulated;
  obj.fill_opacity = 0.25;
  obj.stroke = palette::kManipulated;
  obj.stroke_width = 2;
  obj.css_class = "manipulated";
  doc->Polygon(t.PageFromWorld(geometry::Place({v.c.x, v.c.y, v.c.phi}, task.manipulated.ring)), obj);
  const double vn = std::hypot(v.v_t[0], v.v_t[1]);
  Vec2 ref = t.PageFromWorld(Vec2{v.c.x, v.c.y});
  if (vn > 0) {
    Vec2 tip = {ref.x + arm_px * v.v_t[0] / vn, ref.y - arm_px * v.v_t[1] / vn};
    Style arrow;
    arrow.stroke = palette::kCommand;
    arrow.stroke_width = 2;
    arrow.css_class = "command";
    doc->Line(ref, tip, arrow);
    Vec2 d = {(tip.x - ref.x) / arm_px, (tip.y - ref.y) / arm_px}, n = {-d.y, d.x};
    Style head;
    head.fill = palette::kCommand;
    head.stroke = palette::kCommand;
    doc->Polygon({tip,
                  {tip.x - 10 * d.x + 5 * n.x, tip.y - 10 * d.y + 5 * n.y},
                  {tip.x - 10 * d.x - 5 * n.x, tip.y - 10 * d.y - 5 * n.y}},
                 head);
  }
  Style dot;
  dot.fill = palette::kCommand;
  doc->Circle(ref, 3, dot);
}

}  // namespace

std::string RenderConfig(const io::TaskModel& task, const planning::Evaluator& ev,
                         const planning::ConfigurationVerdict& v, const ConfigOptions& options) {
  const geometry::BBox view = ConfigView(task, v);
  const double margin = 16, title_h = 60;
  const double w = std::max(300.0, options.width_px);
  const double h = w * (view.ymax - view.ymin) / (view.xmax - view.xmin);
  const Rect area{margin, margin + title_h, margin + w, margin + title_h + h};
  const Transform t = Transform::Fit(view, area);
  const std::vector<LegendEntry> legend = ConfigLegend();
  const double legend_w = LegendWidth(legend, "Legend"), legend_h = LegendHeight(legend);
  SvgDocument doc(area.x1 + 20 + legend_w + margin, std::max(area.y1 + 40, area.y0 + legend_h) + margin);
  const std::string head =
      (task.proto.name().empty() ? std::string("task") : task.proto.name()) + ": " + planning::LabelName(v.label);
  DrawConfigTitle(&doc, margin, head, v);

  doc.ClipRect("config-view", area);
  doc.BeginGroup("config", "clip-path=\"url(#config-view)\"");
  DrawStatics(&doc, t, task);
  DrawGhosts(&doc, t, task, ev, v);
  const double arm_px = 0.12 * w;
  DrawForceDomains(&doc, t, ev, v, arm_px);
  DrawObjectAndCommand(&doc, t, task, v, arm_px);
  doc.EndGroup();
  DrawLegend(&doc, {area.x1 + 20, area.y0}, legend_w, "Legend", legend);
  DrawScaleBar(&doc, t, {area.x0, area.y1 + 28}, 120);
  return doc.str();
}

}  // namespace fmp::render
