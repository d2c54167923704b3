#include "render/execution.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "common/error.h"
#include "io/task.h"
#include "render/palette.h"
#include "render/slice.h"
#include "render/svg.h"

namespace fmp::render {

namespace {

struct OutcomeLook {
  fmp::v1::TrialOutcome outcome;
  const char* css;
  const char* color;
};
const OutcomeLook kOutcomes[] = {
    {fmp::v1::TRIAL_OUTCOME_SUCCESS, "success", palette::kSuccess},
    {fmp::v1::TRIAL_OUTCOME_OFF_GOAL, "off-goal", palette::kOffGoal},
    {fmp::v1::TRIAL_OUTCOME_JAMMED, "jammed", palette::kJammed},
    {fmp::v1::TRIAL_OUTCOME_UNEXPECTED_CONTACT, "unexpected-contact", palette::kUnexpectedContact},
    {fmp::v1::TRIAL_OUTCOME_EXCESSIVE_FORCE, "excessive-force", palette::kExcessiveForce},
    {fmp::v1::TRIAL_OUTCOME_TIMEOUT, "timeout", palette::kTimeout},
    {fmp::v1::TRIAL_OUTCOME_LEFT_WORKSPACE, "left-workspace", palette::kLeftWorkspace},
    {fmp::v1::TRIAL_OUTCOME_ROBOT_FAILURE, "robot-failure", palette::kRobotFailure},
    {fmp::v1::TRIAL_OUTCOME_INFEASIBLE, "infeasible", palette::kInfeasible},
};

const OutcomeLook& Look(fmp::v1::TrialOutcome outcome) {
  static const OutcomeLook unspecified{fmp::v1::TRIAL_OUTCOME_UNSPECIFIED, "unspecified", "#000"};
  for (const OutcomeLook& l : kOutcomes)
    if (l.outcome == outcome) return l;
  return unspecified;
}

// A number for key times and values: 6 significant digits (Fmt keeps only 2 decimals).
std::string G6(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", std::fabs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

std::string Pos(Vec2 p) { return Fmt(p.x) + " " + Fmt(p.y); }

std::string JoinValues(const std::vector<std::string>& values) {
  std::string out;
  for (const std::string& v : values) out += (out.empty() ? "" : ";") + v;
  return out;
}

// The SMIL timing shared by every animation of a trial: one key time per sample.
struct Timing {
  std::string key_times;
  std::string dur;
};

Timing TimingOf(const fmp::v1::TrialSeries& series, double seconds_per_s) {
  const double t0 = series.samples(0).t_s(), t1 = series.samples(series.samples_size() - 1).t_s();
  std::vector<std::string> keys;
  for (const auto& s : series.samples()) keys.push_back(t1 > t0 ? G6((s.t_s() - t0) / (t1 - t0)) : "0");
  if (keys.size() > 1) keys.back() = "1";
  return {JoinValues(keys), G6(std::max(2.0, (t1 - t0) * seconds_per_s)) + "s"};
}

std::string Animate(const std::string& attribute, const std::vector<std::string>& values, const Timing& timing) {
  return "<animate attributeName=\"" + attribute + "\" values=\"" + JoinValues(values) + "\" keyTimes=\"" +
         timing.key_times + "\" dur=\"" + timing.dur + "\" repeatCount=\"indefinite\" fill=\"freeze\"/>";
}

std::string AnimateTransform(const std::string& type, const std::vector<std::string>& values, bool sum,
                             const Timing& timing) {
  return "<animateTransform attributeName=\"transform\" type=\"" + type + "\" values=\"" + JoinValues(values) +
         "\" keyTimes=\"" + timing.key_times + "\" dur=\"" + timing.dur + "\"" + (sum ? " additive=\"sum\"" : "") +
         " repeatCount=\"indefinite\" fill=\"freeze\"/>";
}

void Cross(SvgDocument* doc, Vec2 c, double r, const std::string& color, const std::string& css,
           const std::string& tip) {
  Style s;
  s.stroke = color, s.stroke_width = 1.4, s.css_class = css, s.tooltip = tip;
  doc->BeginGroup(css);
  Style part = s;
  part.css_class = "";
  doc->Line({c.x - r, c.y - r}, {c.x + r, c.y + r}, part);
  doc->Line({c.x - r, c.y + r}, {c.x + r, c.y - r}, part);
  doc->EndGroup();
}

Vec2 RealPoint(const fmp::v1::TraceSample& s) { return {s.real_x_mm(), s.real_y_mm()}; }
geometry::Pose PoseOf(const fmp::v1::Configuration& c) { return {c.x(), c.y(), c.phi_rad()}; }

const fmp::v1::TrialSeries& KeptSeries(const fmp::v1::Trace& trace, int trial, const std::string& path) {
  if (trace.series_size() == 0)
    throw Error(ExitCode::kDataError, path, "the trace keeps no trial's time series (execute --keep K)");
  if (trial < 0) return trace.series(0);
  std::string kept;
  for (const auto& s : trace.series()) {
    if (s.trial() == trial) return s;
    kept += (kept.empty() ? "" : ", ") + std::to_string(s.trial());
  }
  throw Error(ExitCode::kDataError, path,
              "trial " + std::to_string(trial) + " was not kept: the trace keeps the time series of trial(s) " + kept +
                  " (execute --keep K keeps the first K)");
}

std::string OutcomeText(const fmp::v1::TrialSummary& sum) {
  std::string text = OutcomeClass(sum.outcome());
  if (sum.motion() >= 0)
    text += " on motion " + std::to_string(sum.motion()) + " (plan arc " + std::to_string(sum.plan_arc()) +
            (sum.guaranteed() ? ", guaranteed)" : ", not guaranteed)");
  if (!sum.detail().empty()) text += ": " + sum.detail();
  return text;
}

// M moving at its real configuration: the object-frame ring scaled to page px (y down), rotated
// by -phi (the page's y axis points down) and translated to the reference point's page position.
void DrawMovingObject(SvgDocument* doc, const io::TaskModel& task, const Transform& t,
                      const fmp::v1::TrialSeries& series, const Timing& timing) {
  std::vector<Vec2> ring;
  for (Vec2 p : task.manipulated.ring) ring.push_back({t.scale() * p.x, -t.scale() * p.y});
  std::vector<std::string> moves, turns;
  for (const auto& s : series.samples()) {
    moves.push_back(Pos(t.PageFromWorld(RealPoint(s))));
    turns.push_back(G6(-s.real_phi_rad() * 180 / M_PI));
  }
  const Vec2 start = t.PageFromWorld(RealPoint(series.samples(0)));
  doc->BeginGroup("object", "transform=\"translate(" + Pos(start) + ") rotate(" + turns[0] + ")\"");
  doc->Raw(AnimateTransform("translate", moves, false, timing));
  doc->Raw(AnimateTransform("rotate", turns, true, timing));
  Style m;
  m.fill = palette::kManipulated, m.fill_opacity = 0.3, m.stroke = palette::kManipulated, m.stroke_width = 2,
  m.css_class = "manipulated";
  m.tooltip = task.manipulated.short_name + " at its real configuration";
  doc->Polygon(ring, m);
  doc->EndGroup();
}

// The measured force (x, y part) as an arrow from the real reference point, arrow_px for the
// largest force of the trial.
void DrawForceArrow(SvgDocument* doc, const Transform& t, const fmp::v1::TrialSeries& series, double max_force,
                    const Timing& timing, double arrow_px) {
  std::vector<std::string> x1, y1, x2, y2;
  const double k = max_force > 0 ? arrow_px / max_force : 0;
  for (const auto& s : series.samples()) {
    const Vec2 a = t.PageFromWorld(RealPoint(s));
    x1.push_back(Fmt(a.x)), y1.push_back(Fmt(a.y));
    x2.push_back(Fmt(a.x + k * s.fx_n())), y2.push_back(Fmt(a.y - k * s.fy_n()));
  }
  doc->BeginGroup("force");
  doc->Raw("<line class=\"force-arrow\" x1=\"" + x1[0] + "\" y1=\"" + y1[0] + "\" x2=\"" + x2[0] + "\" y2=\"" + y2[0] +
           "\" stroke=\"" + palette::kForce + "\" stroke-width=\"2.4\" stroke-linecap=\"round\">" +
           Animate("x1", x1, timing) + Animate("y1", y1, timing) + Animate("x2", x2, timing) +
           Animate("y2", y2, timing) + "</line>");
  doc->EndGroup();
}

struct Series2 {
  std::vector<double> t, force, distance;
  double max_force = 0, max_distance = 0;
};

Series2 PlotValues(const fmp::v1::TrialSeries& series, const fmp::v1::Configuration& goal) {
  Series2 v;
  for (const auto& s : series.samples()) {
    v.t.push_back(s.t_s());
    v.force.push_back(std::hypot(s.fx_n(), s.fy_n()));
    v.distance.push_back(std::hypot(s.real_x_mm() - goal.x(), s.real_y_mm() - goal.y()));
    v.max_force = std::max(v.max_force, v.force.back());
    v.max_distance = std::max(v.max_distance, v.distance.back());
  }
  return v;
}

// The plot below the scene: force (left scale, N) and distance to goal (right scale, mm) over
// time, the motion boundaries, the end with the outcome, and a time cursor.
void DrawPlot(SvgDocument* doc, const Rect& r, const fmp::v1::TrialSeries& series, const Series2& v,
              const fmp::v1::TrialSummary& sum, const Timing& timing) {
  const double t0 = v.t.front(), t1 = std::max(v.t.back(), t0 + 1e-9);
  auto X = [&](double t) { return r.x0 + r.width() * (t - t0) / (t1 - t0); };
  auto Y = [&](double value, double max) { return r.y1 - r.height() * (max > 0 ? value / max : 0); };
  Style frame;
  frame.stroke = "#000", frame.stroke_width = 1, frame.css_class = "plot-frame";
  doc->Rectangle(r, frame);
  for (int which = 0; which < 2; ++which) {
    const std::vector<double>& values = which == 0 ? v.force : v.distance;
    const double max = which == 0 ? v.max_force : v.max_distance;
    std::vector<Vec2> points;
    for (size_t i = 0; i < values.size(); ++i) points.push_back({X(v.t[i]), Y(values[i], max)});
    Style s;
    s.stroke = which == 0 ? palette::kForce : palette::kDistance, s.stroke_width = 1.4;
    s.css_class = which == 0 ? "plot force" : "plot distance";
    doc->Polyline(points, s);
  }
  TextStyle label;
  label.size_px = 11;
  TextStyle right = label;
  right.anchor = "end";
  label.fill = palette::kForce, right.fill = palette::kDistance;
  doc->Text({r.x0 + 4, r.y0 + 13}, "|F| max " + G6(v.max_force) + " N", label);
  doc->Text({r.x1 - 4, r.y0 + 13}, "distance max " + G6(v.max_distance) + " mm", right);
  TextStyle axis;
  axis.size_px = 11;
  doc->Text({r.x0, r.y1 + 14}, G6(t0) + " s", axis);
  axis.anchor = "end";
  doc->Text({r.x1, r.y1 + 14}, G6(t1) + " s", axis);
  Style b;
  b.stroke = palette::kMotionBoundary, b.stroke_width = 1, b.dash = "3 3", b.css_class = "motion-boundary";
  TextStyle m;
  m.size_px = 10, m.fill = palette::kMotionBoundary;
  for (int i = 0; i < series.samples_size(); ++i) {
    if (i > 0 && series.samples(i).motion() == series.samples(i - 1).motion()) continue;
    const double x = X(v.t[i]);
    b.tooltip = "motion " + std::to_string(series.samples(i).motion()) + " starts at " + G6(v.t[i]) + " s";
    if (i > 0) doc->Line({x, r.y0}, {x, r.y1}, b);
    doc->Text({x + 2, r.y1 - 4}, std::to_string(series.samples(i).motion()), m);
  }
  Style end;
  end.stroke = Look(sum.outcome()).color, end.stroke_width = 2.5;
  end.css_class = "outcome " + OutcomeClass(sum.outcome()), end.tooltip = OutcomeText(sum);
  doc->Line({r.x1, r.y0}, {r.x1, r.y1}, end);
  doc->Raw("<line class=\"cursor\" x1=\"" + Fmt(r.x0) + "\" y1=\"" + Fmt(r.y0) + "\" x2=\"" + Fmt(r.x0) + "\" y2=\"" +
           Fmt(r.y1) + "\" stroke=\"#000\" stroke-width=\"1\">" +
           Animate("x1", {Fmt(r.x0), Fmt(r.x1)}, {"0;1", timing.dur}) +
           Animate("x2", {Fmt(r.x0), Fmt(r.x1)}, {"0;1", timing.dur}) + "</line>");
}

std::string TraceHead(const fmp::v1::Trace& trace, const io::TaskModel& task) {
  const std::string name = task.proto.name().empty() ? "(unnamed task)" : task.proto.name();
  return name + ": " + std::to_string(trace.trials_size()) + " trials (" + trace.mode() + ", seed " +
         std::to_string(trace.seed()) + ", worlds at uncertainty x" + G6(trace.uncertainty_scale()) + ")";
}

}  // namespace

std::string OutcomeClass(fmp::v1::TrialOutcome outcome) { return Look(outcome).css; }

std::string RenderExecution(const fmp::v1::Trace& trace, const std::string& path, const ExecutionOptions& options) {
  const fmp::v1::TrialSeries& series = KeptSeries(trace, options.trial, path);
  if (series.samples_size() == 0)
    throw Error(ExitCode::kDataError, path, "trial " + std::to_string(series.trial()) + " was kept with no sample");
  const fmp::v1::TrialSummary& sum = trace.trials(series.trial() - trace.first_trial());  // validated: in range
  const io::TaskModel task = io::ValidateTask(trace.task(), path, false);
  geometry::BBox view = TaskViewBox(task);
  for (const auto& s : series.samples()) view.Add(RealPoint(s));
  const double margin = 16, title_h = 74, vw = view.xmax - view.xmin, vh = view.ymax - view.ymin;
  const double w = std::max(300.0, options.width_px), h = std::min(1.1 * w, w * vh / vw);
  const Rect area{margin, margin + title_h, margin + w, margin + title_h + h};
  const Rect plot{margin + 8, area.y1 + 40, margin + w - 8, area.y1 + 40 + options.plot_height_px};
  const Transform t = Transform::Fit(view, area);
  const Series2 values = PlotValues(series, sum.world_goal());
  const Timing timing = TimingOf(series, options.seconds_per_s);

  std::vector<LegendEntry> legend{
      LegendLine("#000", 1, "6 3", "workspace box (reference point)"),
      LegendFill(palette::kStaticFill, palette::kStatic, -1, 1, "static objects S (nominal)"),
      LegendFill(palette::kManipulated, palette::kManipulated, 0.3, 2, "M at its real configuration"),
      LegendLine(palette::kManipulated, 1, "", "real path of the reference point"),
      LegendLine(palette::kForce, 2.4, "", "measured force (x, y), animated"),
      LegendFill(palette::kGoal, palette::kGoal, -1, 1.2, "M at the world's goal (dashed)"),
      LegendLine(palette::kForce, 1.4, "", "plot: measured |F| (N)"),
      LegendLine(palette::kDistance, 1.4, "", "plot: distance to the world's goal"),
      LegendLine(palette::kMotionBoundary, 1, "3 3", "plot: a motion starts (its index)"),
      LegendLine(Look(sum.outcome()).color, 2.5, "", "plot: the end, " + OutcomeClass(sum.outcome())),
  };
  const double legend_w = LegendWidth(legend, "Legend"), legend_h = LegendHeight(legend);
  SvgDocument doc(area.x1 + 20 + legend_w + margin, std::max(plot.y1 + 24, area.y0 + legend_h) + margin);
  const std::string head = TraceHead(trace, task);
  const std::string line2 = "trial " + std::to_string(series.trial()) + ": " + OutcomeText(sum);
  const std::string line3 = std::to_string(series.samples_size()) + " samples, " + G6(sum.time_s()) + " s, peak " +
                            G6(sum.peak_force_n()) + " N, goal error " + G6(sum.goal_error_mm()) + " mm";
  doc.SetTitle(head);
  doc.ClipRect("execution-view", area);
  doc.BeginGroup("execution", "clip-path=\"url(#execution-view)\"");
  DrawTaskGround(&doc, t, task);
  Style goal;
  goal.stroke = palette::kGoal, goal.stroke_width = 1.2, goal.dash = "4 2", goal.css_class = "world-goal";
  goal.tooltip = "M at the world's goal";
  doc.Polygon(t.PageFromWorld(geometry::Place(PoseOf(sum.world_goal()), task.manipulated.ring)), goal);
  std::vector<Vec2> real_path;
  for (const auto& s : series.samples()) real_path.push_back(t.PageFromWorld(RealPoint(s)));
  Style p;
  p.stroke = palette::kManipulated, p.stroke_width = 1, p.css_class = "path";
  doc.Polyline(real_path, p);
  DrawMovingObject(&doc, task, t, series, timing);
  DrawForceArrow(&doc, t, series, values.max_force, timing, 60);
  doc.EndGroup();
  TextStyle t1;
  t1.size_px = 18, t1.bold = true;
  doc.Text({margin, margin + 18}, head, t1);
  TextStyle t2;
  t2.size_px = 13;
  doc.Text({margin, margin + 40}, line2, t2);
  doc.Text({margin, margin + 58}, line3, t2);
  DrawScaleBar(&doc, t, {area.x0, area.y1 + 28}, 120);
  DrawPlot(&doc, plot, series, values, sum, timing);
  DrawLegend(&doc, {area.x1 + 20, area.y0}, legend_w, "Legend", legend);
  return doc.str();
}

namespace {

// The goal region: M at the task's goal and the world goals, with half M's size around them.
geometry::BBox GoalViewBox(const fmp::v1::Trace& trace, const io::TaskModel& task) {
  geometry::BBox view = geometry::BoundingBox(geometry::Place(task.goal, task.manipulated.ring));
  for (const auto& s : trace.trials()) view.Add({s.world_goal().x(), s.world_goal().y()});
  const double m = 0.5 * std::max(view.xmax - view.xmin, view.ymax - view.ymin);
  return {view.xmin - m, view.ymin - m, view.xmax + m, view.ymax + m};
}

std::vector<LegendEntry> TrialsLegend(const fmp::v1::Trace& trace, int outside) {
  std::map<int, int> counts;
  for (const auto& s : trace.trials()) ++counts[s.outcome()];
  std::vector<LegendEntry> legend{
      LegendFill(palette::kStaticFill, palette::kStatic, -1, 1, "static objects S (nominal)"),
      LegendFill(palette::kGoal, palette::kGoal, -1, 1.2, "M at the task's goal (dashed)"),
      LegendLine(palette::kGoal, 1.4, "", "x: a world's goal")};
  for (const auto& [outcome, n] : counts) {
    LegendEntry e;
    e.swatch = LegendEntry::Swatch::kMarker;
    e.style.fill = Look(static_cast<fmp::v1::TrialOutcome>(outcome)).color;
    e.text = OutcomeClass(static_cast<fmp::v1::TrialOutcome>(outcome)) + ": " + std::to_string(n);
    legend.push_back(e);
  }
  legend.push_back(LegendNote("dot: the final real reference point"));
  legend.push_back(LegendNote("(ring: not run, at its world goal)"));
  if (outside > 0) legend.push_back(LegendNote(std::to_string(outside) + " final point(s) outside the view"));
  return legend;
}

// Where a trial's dot goes: its final real reference point; a trial that was not run (an
// infeasible world, a robot that failed at the reset) has none: at its world goal, or the task's.
Vec2 FinalPoint(const fmp::v1::TrialSummary& s, const io::TaskModel& task) {
  if (s.has_final_real()) return {s.final_real().x(), s.final_real().y()};
  if (s.has_world_goal()) return {s.world_goal().x(), s.world_goal().y()};
  return {task.goal.x, task.goal.y};
}

void DrawTrial(SvgDocument* doc, const Transform& t, const io::TaskModel& task, const fmp::v1::TrialSummary& s,
               bool outline) {
  const OutcomeLook& look = Look(s.outcome());
  const std::string tip =
      "trial " + std::to_string(s.trial()) + ": " + OutcomeText(s) + "; goal error " + G6(s.goal_error_mm()) + " mm";
  if (outline && s.has_final_real()) {
    Style o;
    o.stroke = look.color, o.stroke_width = 0.8, o.opacity = 0.5, o.css_class = std::string("final-pose ") + look.css;
    doc->Polygon(t.PageFromWorld(geometry::Place(PoseOf(s.final_real()), task.manipulated.ring)), o);
  }
  Style c;
  c.fill = look.color, c.stroke = "#fff", c.stroke_width = 0.6, c.css_class = std::string("trial ") + look.css;
  if (!s.has_final_real()) c.fill = "#fff", c.stroke = look.color, c.stroke_width = 1.5, c.css_class += " not-run";
  c.tooltip = s.has_final_real() ? tip : tip + " (not run: drawn at its goal)";
  doc->Circle(t.PageFromWorld(FinalPoint(s, task)), 3.5, c);
}

}  // namespace

std::string RenderTrials(const fmp::v1::Trace& trace, const std::string& path, const TrialsOptions& options) {
  const io::TaskModel task = io::ValidateTask(trace.task(), path, false);
  geometry::BBox view = options.around_task ? TaskViewBox(task) : GoalViewBox(trace, task);
  if (options.around_task)
    for (const auto& s : trace.trials()) view.Add(FinalPoint(s, task));
  int outside = 0;
  for (const auto& s : trace.trials()) {
    const double x = FinalPoint(s, task).x, y = FinalPoint(s, task).y;
    if (x < view.xmin || x > view.xmax || y < view.ymin || y > view.ymax) ++outside;
  }
  const double margin = 16, title_h = 34, vw = view.xmax - view.xmin, vh = view.ymax - view.ymin;
  const double w = std::max(300.0, options.width_px), h = std::min(1.1 * w, w * vh / vw);
  const Rect area{margin, margin + title_h, margin + w, margin + title_h + h};
  const Transform t = Transform::Fit(view, area);
  const std::vector<LegendEntry> legend = TrialsLegend(trace, outside);
  const double legend_w = LegendWidth(legend, "Outcomes"), legend_h = LegendHeight(legend);
  SvgDocument doc(area.x1 + 20 + legend_w + margin, std::max(area.y1 + 44, area.y0 + legend_h) + margin);
  const std::string head = TraceHead(trace, task);
  doc.SetTitle(head);
  doc.ClipRect("trials-view", area);
  doc.BeginGroup("trials", "clip-path=\"url(#trials-view)\"");
  DrawTaskGround(&doc, t, task);
  Style goal;
  goal.stroke = palette::kGoal, goal.stroke_width = 1.2, goal.dash = "4 2", goal.css_class = "task-goal";
  doc.Polygon(t.PageFromWorld(geometry::Place(task.goal, task.manipulated.ring)), goal);
  for (const auto& s : trace.trials())
    Cross(&doc, t.PageFromWorld(Vec2{s.world_goal().x(), s.world_goal().y()}), 3, palette::kGoal, "world-goal",
          "world goal of trial " + std::to_string(s.trial()));
  for (const auto& s : trace.trials())
    DrawTrial(&doc, t, task, s, s.trial() - trace.first_trial() < options.max_outlines);
  doc.EndGroup();
  DrawPageFrame(&doc, t, area, margin, head, legend_w, "Outcomes", legend);
  return doc.str();
}

}  // namespace fmp::render
