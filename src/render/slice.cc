#include "render/slice.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "common/error.h"
#include "cspace/tolerances.h"
#include "render/palette.h"
#include "render/svg.h"

namespace fmp::render {

namespace {

using fmp::v1::Contact;

constexpr double kSamePhi = 1e-9;  // rad: M is drawn at a configuration whose phi is this close

// A free component whose page size is below this (px) is circled.
constexpr double kSmallComponentPx = 8;

double Wrap(double phi) {
  double w = std::remainder(phi, 2 * M_PI);
  if (w >= M_PI) w -= 2 * M_PI;
  return w;
}

bool SamePhi(const fmp::v1::CSpace& cs, double a, double b) {
  double d = a - b;
  if (cs.full_circle()) d = std::remainder(d, 2 * M_PI);
  return std::fabs(d) <= kSamePhi;
}

std::string ItemColor(const Contact& c) {
  switch (c.type()) {
    case Contact::TYPE_A:
      return palette::kTypeA;
    case Contact::TYPE_B:
      return palette::kTypeB;
    default:
      return palette::kBoundItem;
  }
}

}  // namespace

// The world region a panel shows: the workspace box and M at the initial and goal configurations,
// and the static objects as far as they lie within half the size of that region around it; then
// a 4 % margin.
geometry::BBox TaskViewBox(const io::TaskModel& task) {
  geometry::BBox core;
  core.Add({task.x_min, task.y_min});
  core.Add({task.x_max, task.y_max});
  for (const geometry::Pose& pose : {task.initial, task.goal})
    for (Vec2 p : geometry::Place(pose, task.manipulated.ring)) core.Add(p);
  const double w = core.xmax - core.xmin, h = core.ymax - core.ymin;
  geometry::BBox limit{core.xmin - 0.5 * w, core.ymin - 0.5 * h, core.xmax + 0.5 * w, core.ymax + 0.5 * h};
  geometry::BBox view = core;
  for (const auto& s : task.statics)
    for (Vec2 p : s.ring) view.Add({std::clamp(p.x, limit.xmin, limit.xmax), std::clamp(p.y, limit.ymin, limit.ymax)});
  const double m = 0.04 * std::max(view.xmax - view.xmin, view.ymax - view.ymin);
  view.xmin -= m;
  view.ymin -= m;
  view.xmax += m;
  view.ymax += m;
  return view;
}

void DrawTaskGround(SvgDocument* doc, const Transform& t, const io::TaskModel& task, const std::string& statics_group) {
  Style box;
  box.stroke = "#000", box.stroke_width = 1, box.dash = "6 3", box.css_class = "workspace";
  doc->Rectangle(t.PageFromWorld(geometry::BBox{task.x_min, task.y_min, task.x_max, task.y_max}), box);
  if (!statics_group.empty()) doc->BeginGroup(statics_group);
  DrawStatics(doc, t, task);
  if (!statics_group.empty()) doc->EndGroup();
}

void DrawStatics(SvgDocument* doc, const Transform& t, const io::TaskModel& task) {
  for (const auto& s : task.statics) {
    Style st;
    st.fill = palette::kStaticFill, st.stroke = palette::kStatic, st.stroke_width = 1.2, st.css_class = "static";
    st.tooltip = s.name;
    doc->Polygon(t.PageFromWorld(s.ring), st);
  }
}

namespace {

geometry::BBox ViewBox(const io::TaskModel& task) { return TaskViewBox(task); }

struct PanelStyle {
  double label_px = 12, label_min_px = 9;
  double item_width = 3.2;
  double marker_r = 4.5;
  bool ids = false;
};

std::vector<std::vector<Vec2>> PageRings(const Transform& t, const geometry::FreeComponent& c) {
  std::vector<std::vector<Vec2>> rings;
  rings.push_back(t.PageFromWorld(c.outer.vertices));
  for (const auto& h : c.holes) rings.push_back(t.PageFromWorld(h.vertices));
  return rings;
}

// What the labels of a panel are placed around (page px).
struct ItemPage {
  int id;
  Vec2 a, b;
  std::string label, color;
};
struct Marker {
  Vec2 p;
  std::string text, color;
};
struct Pending {
  PlacedLabel label;
  std::string color, css;
};

// The C-obstacle slice: the box filled, the free slice cut out of it. Returns the centres of the
// free components too small to see (page px).
std::vector<Vec2> DrawCObstacle(SvgDocument* doc, const cspace::Model& model, double phi, const Transform& t,
                                const Rect& box_page, const std::string& id) {
  std::vector<Vec2> small;
  doc->BeginGroup("c-obstacle");
  Style obstacle;
  obstacle.fill = palette::kObstacleFill;
  obstacle.css_class = "obstacle";
  Style free;
  free.fill = "#fff";
  free.fill_rule = "evenodd";
  free.css_class = "free";
  try {
    geometry::FreeSlice slice = model.FreeSliceAt(phi);
    doc->Rectangle(box_page, obstacle);
    for (const auto& c : slice.components) {
      doc->Path(PageRings(t, c), free);
      geometry::BBox bb = geometry::BoundingBox(t.PageFromWorld(c.outer.vertices));
      if (std::max(bb.xmax - bb.xmin, bb.ymax - bb.ymin) < kSmallComponentPx)
        small.push_back({0.5 * (bb.xmin + bb.xmax), 0.5 * (bb.ymin + bb.ymax)});
    }
  } catch (const std::exception& e) {
    // The exact union failed (a degenerate orientation): draw the convex pieces of the C-obstacle
    // instead; their union is the same region.
    doc->Comment(std::string("free slice not computed (") + e.what() + "): C-obstacle drawn as its pieces");
    doc->Rectangle(box_page, free);
    doc->BeginGroup("", "clip-path=\"url(#" + id + "-box)\"");
    for (const auto& piece : model.ObstaclePieces(phi)) doc->Polygon(t.PageFromWorld(piece.ring), obstacle);
    doc->EndGroup();
  }
  doc->EndGroup();
  return small;
}

// The C-prisms of the slab at phi.
void DrawPrisms(SvgDocument* doc, const fmp::v1::Slab& slab, const cspace::Sections& sections, double phi,
                const Transform& t) {
  doc->BeginGroup("prisms");
  for (int p : slab.prisms()) {
    cspace::Triangle2 tri = sections.PrismAt(p, phi);
    Style s;
    s.fill = palette::kPrismFill;
    s.stroke = palette::kPrismStroke;
    s.stroke_width = 0.6;
    s.css_class = "prism";
    s.tooltip = "prism " + std::to_string(p);
    doc->Polygon(t.PageFromWorld(std::vector<Vec2>{tri.p[0], tri.p[1], tri.p[2]}), s);
  }
  doc->EndGroup();
}

// The workspace box and the static objects' outlines.
void DrawBoxAndStatics(SvgDocument* doc, const io::TaskModel& task, const Transform& t, const Rect& box_page) {
  Style box_style;
  box_style.stroke = "#000";
  box_style.stroke_width = 1;
  box_style.dash = "6 3";
  box_style.css_class = "workspace";
  doc->Rectangle(box_page, box_style);
  doc->BeginGroup("statics");
  for (const auto& s : task.statics) {
    Style st;
    st.stroke = palette::kStatic;
    st.stroke_width = 1.3;
    st.css_class = "static";
    st.tooltip = s.name;
    doc->Polygon(t.PageFromWorld(s.ring), st);
  }
  doc->EndGroup();
}

// The C-items of the slab at phi, coloured by contact type.
std::vector<ItemPage> DrawItems(SvgDocument* doc, const fmp::v1::CSpace& cs, const fmp::v1::Slab& slab,
                                const cspace::Sections& sections, double phi, const Transform& t, double item_width) {
  std::vector<ItemPage> items;
  doc->BeginGroup("items");
  for (int it : slab.items()) {
    cspace::Segment2 seg = sections.ItemAt(it, phi);
    const Contact& c = cs.contacts(cs.items(it).contact());
    ItemPage ip{it, t.PageFromWorld(seg.a), t.PageFromWorld(seg.b), ContactLabel(c), ItemColor(c)};
    Style s;
    s.stroke = ip.color;
    s.stroke_width = item_width;
    s.line_cap = "round";
    s.css_class = "item";
    s.tooltip =
        "item " + std::to_string(it) + ": " + ip.label + " (contact " + std::to_string(cs.items(it).contact()) + ")";
    doc->Line(ip.a, ip.b, s);
    items.push_back(ip);
  }
  doc->EndGroup();
  return items;
}

// The manipulated object at the initial and goal configurations when their phi is the panel's,
// and their reference points.
std::vector<Marker> DrawConfigurations(SvgDocument* doc, const fmp::v1::CSpace& cs, const io::TaskModel& task,
                                       double phi, const Transform& t, double marker_r) {
  std::vector<Marker> markers;
  doc->BeginGroup("configurations");
  for (int which = 0; which < 2; ++which) {
    const geometry::Pose& pose = which == 0 ? task.initial : task.goal;
    const std::string color = which == 0 ? palette::kInitial : palette::kGoal;
    std::string text = which == 0 ? "initial" : "goal";
    if (SamePhi(cs, pose.phi_rad, phi)) {
      Style m;
      m.fill = color;
      m.fill_opacity = 0.13;
      m.stroke = color;
      m.stroke_width = 1.5;
      m.css_class = "manipulated";
      m.tooltip = task.manipulated.short_name + " at the " + text + " configuration";
      doc->Polygon(t.PageFromWorld(geometry::Place(pose, task.manipulated.ring)), m);
    } else {
      text += " (" + FormatDeg(pose.phi_rad) + " deg)";
    }
    markers.push_back({t.PageFromWorld(Vec2{pose.x, pose.y}), text, color});
  }
  for (const Marker& m : markers) {
    Style s;
    s.fill = m.color;
    s.stroke = "#fff";
    s.stroke_width = 1.2;
    s.css_class = "reference-point";
    doc->Circle(m.p, marker_r, s);
  }
  doc->EndGroup();
  return markers;
}

// A dashed circle around each free component too small to see.
void DrawSmallFree(SvgDocument* doc, const std::vector<Vec2>& small) {
  for (Vec2 c : small) {
    Style s;
    s.stroke = palette::kSmallFree;
    s.stroke_width = 1.2;
    s.dash = "2 2";
    s.css_class = "small-free";
    s.tooltip = "a free component smaller than " + Fmt(kSmallComponentPx) + " px";
    doc->Circle(c, 9, s);
  }
}

// The C-items' labels, longest item first, each preferring the obstacle side (the free side is on
// the item's left, in the world frame); counts the placed and skipped ones.
void PlaceItemLabels(LabelPlacer* placer, const Rect& area, const std::vector<ItemPage>& items, const PanelStyle& ps,
                     std::vector<Pending>* drawn, int* placed, int* skipped) {
  std::vector<const ItemPage*> order;
  for (const ItemPage& ip : items) order.push_back(&ip);
  std::stable_sort(order.begin(), order.end(), [](const ItemPage* x, const ItemPage* y) {
    return geometry::Norm(x->b - x->a) > geometry::Norm(y->b - y->a);
  });
  for (const ItemPage* ip : order) {
    if (!area.Contains(0.5 * (ip->a + ip->b))) continue;  // outside the view (--view)
    const Vec2 d = ip->b - ip->a;
    const Vec2 obstacle_side{-d.y, d.x};  // right of d in the world = this in the page (y down)
    auto l = placer->Place(0.5 * (ip->a + ip->b), ip->label, ps.label_px, ps.label_min_px, obstacle_side);
    if (l) {
      drawn->push_back({*l, ip->color, "label item"});
      ++*placed;
    } else {
      ++*skipped;
    }
  }
}

// --ids: the static vertices' indices and the prisms' ids.
void PlaceIdLabels(LabelPlacer* placer, const Rect& area, const io::TaskModel& task, const fmp::v1::Slab& slab,
                   const cspace::Sections& sections, double phi, const Transform& t, const PanelStyle& ps,
                   std::vector<Pending>* drawn) {
  for (size_t o = 0; o < task.statics.size(); ++o)
    for (size_t v = 0; v < task.statics[o].ring.size(); ++v) {
      Vec2 p = t.PageFromWorld(task.statics[o].ring[v]);
      if (!area.Contains(p)) continue;
      std::string text = "s" + std::to_string(o) + "v" + std::to_string(v);
      if (auto l = placer->Place(p, text, 0.85 * ps.label_px, ps.label_min_px * 0.85, {-1, 1}))
        drawn->push_back({*l, palette::kStatic, "label vertex"});
    }
  for (int p : slab.prisms()) {
    cspace::Triangle2 tri = sections.PrismAt(p, phi);
    Vec2 c = t.PageFromWorld((1.0 / 3) * (tri.p[0] + tri.p[1] + tri.p[2]));
    if (auto l = placer->Place(c, "p" + std::to_string(p), 0.8 * ps.label_px, ps.label_min_px * 0.8))
      drawn->push_back({*l, palette::kPrismLabel, "label prism"});
  }
}

// Labels, placed greedily: configurations first, then the C-items (longest first), then ids.
void DrawPanelLabels(SvgDocument* doc, const cspace::CSpaceIndex& index, const fmp::v1::Slab& slab, double phi,
                     const Rect& area, const Transform& t, const Rect& box_page, const PanelStyle& ps,
                     const std::vector<Marker>& markers, const std::vector<ItemPage>& items, int* placed_items,
                     int* skipped_items) {
  LabelPlacer placer(area.Inflated(-2));
  for (const Marker& m : markers) placer.Reserve(Rect{m.p.x, m.p.y, m.p.x, m.p.y}.Inflated(ps.marker_r + 1));
  for (const ItemPage& ip : items) placer.ReserveSegment(ip.a, ip.b, 0.5 * ps.item_width + 0.5);
  // Keep labels off the workspace box's dashed outline too.
  const Vec2 corners[4] = {
      {box_page.x0, box_page.y0}, {box_page.x1, box_page.y0}, {box_page.x1, box_page.y1}, {box_page.x0, box_page.y1}};
  for (int k = 0; k < 4; ++k) placer.ReserveSegment(corners[k], corners[(k + 1) % 4], 1);
  std::vector<Pending> drawn;
  for (const Marker& m : markers)
    if (auto l = placer.Place(m.p, m.text, ps.label_px, ps.label_min_px, {1, -1}))
      drawn.push_back({*l, m.color, "label config"});
  PlaceItemLabels(&placer, area, items, ps, &drawn, placed_items, skipped_items);
  if (ps.ids) PlaceIdLabels(&placer, area, index.model().task(), slab, index.sections(), phi, t, ps, &drawn);
  doc->BeginGroup("labels");
  for (const Pending& p : drawn) DrawLabel(doc, p.label, p.color, p.css);
  doc->EndGroup();
}

// Draws one slice panel into area (page px) with the world mapped by t.
void DrawPanel(SvgDocument* doc, const cspace::CSpaceIndex& index, const SlabAt& at, const Rect& area,
               const Transform& t, const PanelStyle& ps, const std::string& id, SliceSummary* summary) {
  const fmp::v1::CSpace& cs = index.cspace();
  const cspace::Model& model = index.model();
  const fmp::v1::Slab& slab = cs.slabs(at.slab);
  const double phi = at.phi_rad;
  const geometry::Box& box = model.box();
  const Rect box_page = t.PageFromWorld(geometry::BBox{box.xmin, box.ymin, box.xmax, box.ymax});

  doc->ClipRect(id + "-view", area);
  doc->ClipRect(id + "-box", box_page);
  // data-slab and data-phi-rad let tests match the panel against the artefact.
  doc->BeginGroup("panel", "clip-path=\"url(#" + id + "-view)\" data-slab=\"" + std::to_string(at.slab) +
                               "\" data-phi-rad=\"" + Printf("%.17g", phi) + "\"");
  const std::vector<Vec2> small = DrawCObstacle(doc, model, phi, t, box_page, id);
  DrawPrisms(doc, slab, index.sections(), phi, t);
  DrawBoxAndStatics(doc, model.task(), t, box_page);
  const std::vector<ItemPage> items = DrawItems(doc, cs, slab, index.sections(), phi, t, ps.item_width);
  const std::vector<Marker> markers = DrawConfigurations(doc, cs, model.task(), phi, t, ps.marker_r);
  DrawSmallFree(doc, small);
  doc->EndGroup();  // panel

  int placed_items = 0, skipped_items = 0;
  DrawPanelLabels(doc, index, slab, phi, area, t, box_page, ps, markers, items, &placed_items, &skipped_items);
  if (summary) {
    summary->slab = at.slab;
    summary->prisms = slab.prisms_size();
    summary->items = slab.items_size();
    summary->labels = placed_items;
    summary->labels_skipped = skipped_items;
  }
}

// "[a, b] deg", with as many digits as it takes to tell a from b; a slab narrower than 0.001 deg
// also gets its width.

std::string SlabRange(const fmp::v1::Slab& slab) {
  const double a = slab.phi_begin() * 180 / M_PI, b = slab.phi_end() * 180 / M_PI;
  std::string sa, sb;
  for (int digits = 6; digits <= 17; ++digits) {
    char fa[32], fb[32];
    std::snprintf(fa, sizeof fa, "%.*g", digits, a);
    std::snprintf(fb, sizeof fb, "%.*g", digits, b);
    sa = fa;
    sb = fb;
    if (sa != sb) break;
  }
  if (sa == "-0") sa = "0";
  if (sb == "-0") sb = "0";
  std::string out = "[" + sa + ", " + sb + "] deg";
  if (b - a < 1e-3) out += " (" + Printf("%.2g", b - a) + " deg wide)";
  return out;
}

std::string PhiText(double phi) { return "phi = " + FormatDeg(phi) + " deg = " + Printf("%.6g", phi) + " rad"; }

std::vector<LegendEntry> Legend(const io::TaskModel& task, bool ids) {
  std::vector<LegendEntry> e;
  auto fill = [&](const std::string& color, const std::string& stroke, double opacity, const std::string& text) {
    e.push_back(LegendFill(color, stroke, opacity, stroke.empty() ? -1 : 1, text));
  };
  auto line = [&](const std::string& color, double width, const std::string& dash, const std::string& text) {
    e.push_back(LegendLine(color, width, dash, text));
  };
  auto note = [&](const std::string& text) { e.push_back(LegendNote(text)); };
  auto code = [&](const std::string& example, const std::string& text) {
    LegendEntry l;
    l.swatch = LegendEntry::Swatch::kCode;
    l.code = example;
    l.text = text;
    e.push_back(l);
  };
  // The static objects' names, wrapped on lines of about 30 characters after the first.
  std::vector<std::string> names(1, "static objects S:");
  for (size_t k = 0; k < task.statics.size(); ++k) {
    std::string piece = task.statics[k].short_name + (k + 1 < task.statics.size() ? "," : "");
    size_t limit = names.size() == 1 ? 36 : 38;
    if (names.back().size() + 1 + piece.size() > limit && names.back() != "static objects S:")
      names.push_back(piece);
    else
      names.back() += " " + piece;
  }
  const std::string m = task.manipulated.short_name;
  fill(palette::kObstacleFill, "", -1, "C-obstacle: box minus free slice");
  fill(palette::kPrismFill, palette::kPrismStroke, -1, "C-prism at phi: a free triangle");
  line(palette::kTypeB, 3.2, "", "C-item, type B: M vertex on S edge");
  line(palette::kTypeA, 3.2, "", "C-item, type A: S vertex on M edge");
  line("#000", 1, "6 3", "workspace box (reference point)");
  line(palette::kStatic, 1.3, "", names[0]);
  for (size_t k = 1; k < names.size(); ++k) {
    LegendEntry l;
    l.swatch = LegendEntry::Swatch::kBlank;
    l.text = names[k];
    e.push_back(l);
  }
  fill(palette::kInitial, palette::kInitial, 0.13, "M '" + m + "' at the initial config.");
  fill(palette::kGoal, palette::kGoal, 0.13, "M '" + m + "' at the goal config.");
  LegendEntry ref;
  ref.swatch = LegendEntry::Swatch::kMarker;
  ref.style.fill = "#444";
  ref.text = "reference point of M there";
  e.push_back(ref);
  line(palette::kSmallFree, 1.2, "2 2", "circled: a free part too small to see");
  note("M is drawn where the configuration's phi");
  note("is the slice's, else only its reference");
  note("point (with its phi).");
  note("");
  note("Contact labels (the task's indices; edge");
  note("k runs from vertex k to the next vertex):");
  code("B m2/s0e5", "M vertex 2 on edge 5 of");
  code("", "static object 0");
  code("A s0v3/m1", "vertex 3 of static object 0");
  code("", "on M edge 1");
  if (ids) {
    code("p12", "C-prism 12");
    code("s0v3", "vertex 3 of static object 0");
  }
  return e;
}

}  // namespace

std::string ContactLabel(const Contact& c) {
  const std::string so = std::to_string(c.static_object());
  switch (c.type()) {
    case Contact::TYPE_A:
      return "A s" + so + "v" + std::to_string(c.static_vertex()) + "/m" + std::to_string(c.manipulated_edge());
    case Contact::TYPE_B:
      return "B m" + std::to_string(c.manipulated_vertex()) + "/s" + so + "e" + std::to_string(c.static_edge());
    case Contact::TYPE_BOUND:
      switch (c.bound()) {
        case Contact::BOUND_X_MIN:
          return "x=min";
        case Contact::BOUND_X_MAX:
          return "x=max";
        case Contact::BOUND_Y_MIN:
          return "y=min";
        case Contact::BOUND_Y_MAX:
          return "y=max";
        default:
          return "bound?";
      }
    default:
      return "?";
  }
}

std::string FormatDeg(double phi_rad) { return Printf("%.6g", phi_rad * 180 / M_PI); }

SlabAt FindSlab(const fmp::v1::CSpace& cs, double phi_rad, const std::string& path) {
  SlabAt at;
  double phi = cs.full_circle() ? Wrap(phi_rad) : phi_rad;
  if (!std::isfinite(phi) || phi < cs.phi_min() - cspace::kPhiTolerance || phi > cs.phi_max() + cspace::kPhiTolerance)
    throw Error(ExitCode::kDataError, path,
                "phi " + Printf("%.10g", phi_rad * 180 / M_PI) + " deg is outside the decomposition's range [" +
                    FormatDeg(cs.phi_min()) + ", " + FormatDeg(cs.phi_max()) + "] deg");
  if (cs.slabs_size() == 0) throw Error(ExitCode::kDataError, path, "the decomposition has no slab");
  at.phi_rad = phi;
  // The first slab that ends after phi (beyond the tolerance); the last one at the range end.
  at.slab = cs.slabs_size() - 1;
  for (int s = 0; s < cs.slabs_size(); ++s)
    if (phi < cs.slabs(s).phi_end() - cspace::kPhiTolerance) {
      at.slab = s;
      break;
    }
  at.on_boundary = at.slab > 0 && phi <= cs.slabs(at.slab).phi_begin() + cspace::kPhiTolerance;
  return at;
}

namespace {

// The title lines of `render slice` under its heading: the slab shown and why, the cells and the
// decomposition's range, and the caller's extra line.
std::vector<std::string> SliceTitleLines(const fmp::v1::CSpace& cs, const SlabAt& at, const SliceOptions& options) {
  const fmp::v1::Slab& slab = cs.slabs(at.slab);
  std::string line2 =
      "slab " + std::to_string(at.slab) + " of " + std::to_string(cs.slabs_size()) + ", phi in " + SlabRange(slab);
  if (at.on_boundary)
    line2 += " (phi is on the boundary of slabs " + std::to_string(at.slab - 1) + " and " + std::to_string(at.slab) +
             ": the slab after it is shown)";
  else if (at.slab == cs.slabs_size() - 1 && at.phi_rad >= slab.phi_end() - cspace::kPhiTolerance)
    line2 += " (phi is the end of the range: the last slab is shown)";
  if (std::fabs(at.phi_rad - options.phi_rad) > 1e-12) line2 += "; phi given as " + FormatDeg(options.phi_rad) + " deg";
  std::string line3 = std::to_string(slab.prisms_size()) + " C-prisms, " + std::to_string(slab.items_size()) +
                      " C-items; decomposition range " +
                      (cs.full_circle() ? std::string("full circle")
                                        : "[" + FormatDeg(cs.phi_min()) + ", " + FormatDeg(cs.phi_max()) + "] deg") +
                      ", " + std::to_string(cs.slabs_size()) + " slabs";
  std::vector<std::string> lines = {line2, line3};
  if (!options.extra_line.empty()) lines.push_back(options.extra_line);
  return lines;
}

}  // namespace

std::string RenderSlice(const cspace::CSpaceIndex& index, const std::string& path, const SliceOptions& options,
                        SliceSummary* summary) {
  const fmp::v1::CSpace& cs = index.cspace();
  const io::TaskModel& task = index.model().task();
  const SlabAt at = FindSlab(cs, options.phi_rad, path);
  const double legend_px = 12;
  const geometry::BBox view = options.has_view ? options.view : ViewBox(task);
  std::vector<LegendEntry> legend = Legend(task, options.ids);
  legend.insert(legend.end(), options.extra_legend.begin(), options.extra_legend.end());
  const std::string name = cs.task().name().empty() ? "(unnamed task)" : cs.task().name();
  const std::string head = options.title.empty() ? name + ": C-space slice at " + PhiText(at.phi_rad) : options.title;
  const std::vector<std::string> lines = SliceTitleLines(cs, at, options);
  const ViewPage page = LayoutViewPage(view, options.width_px, head, lines, legend, legend_px);
  const Rect& area = page.area;
  SvgDocument doc(page.width, page.height);
  const Transform t = Transform::Fit(view, area);

  SliceSummary sum;
  DrawPanel(&doc, index, at, area, t, PanelStyle{legend_px, 9, 3.2, 4.5, options.ids}, "slice", &sum);
  if (options.overlay) {
    doc.BeginGroup("overlay", "clip-path=\"url(#slice-view)\"");
    options.overlay(&doc, t, area, at);
    doc.EndGroup();
  }
  doc.SetTitle(head);
  DrawViewPageFrame(&doc, t, page, head, lines);
  if (sum.labels_skipped > 0) {
    TextStyle n;
    n.size_px = 11;
    n.fill = palette::kWarning;
    const std::string note = std::to_string(sum.labels_skipped) + " of " + std::to_string(sum.items) +
                             " C-item labels left out for lack of room: hover an item for its label, or use"
                             " --width or --view";
    doc.Text({area.x0, area.y1 + 50}, note, n);
    doc.SetSize(std::max(doc.width(), area.x0 + SansWidth(note, 11) + page.margin),
                std::max(doc.height(), area.y1 + 50 + page.margin));
  }
  DrawLegend(&doc, {area.x1 + 20, area.y0}, page.legend_width, "Legend", legend, legend_px);
  if (summary) *summary = sum;
  return doc.str();
}

std::vector<double> SliceOrientations(const fmp::v1::CSpace& cs, double goal_phi_rad, int count,
                                      const std::string& path) {
  std::vector<double> phis;
  if (count <= 0 || cs.slabs_size() == 0) return phis;
  std::set<int> used;
  const SlabAt goal = FindSlab(cs, goal_phi_rad, path);
  used.insert(goal.slab);
  phis.push_back(goal.phi_rad);
  const int others = std::min(count - 1, cs.slabs_size() - 1);
  for (int k = 0; k < others; ++k) {
    const double target = cs.phi_min() + (k + 0.5) * (cs.phi_max() - cs.phi_min()) / others;
    const int s0 = FindSlab(cs, target, path).slab;
    int chosen = -1;
    for (int d = 0; d < cs.slabs_size() && chosen < 0; ++d)
      for (int s : {s0 + d, s0 - d})
        if (s >= 0 && s < cs.slabs_size() && !used.count(s)) {
          chosen = s;
          break;
        }
    if (chosen < 0) break;
    used.insert(chosen);
    phis.push_back(0.5 * (cs.slabs(chosen).phi_begin() + cs.slabs(chosen).phi_end()));
  }
  std::sort(phis.begin(), phis.end());
  return phis;
}

namespace {

// One panel of `render slices` in the grid cell whose top-left corner is (x0, y0): the slice,
// its frame, its two title lines, a scale bar and the count of labels left out.
void DrawSlicesPanel(SvgDocument* doc, const cspace::CSpaceIndex& index, const SlabAt& at, const geometry::BBox& view,
                     Vec2 top_left, Vec2 panel_size, double panel_title_h, bool ids, int k, SliceSummary* sum) {
  const fmp::v1::CSpace& cs = index.cspace();
  const io::TaskModel& task = index.model().task();
  const double x0 = top_left.x, y0 = top_left.y;
  const Rect area{x0, y0 + panel_title_h, x0 + panel_size.x, y0 + panel_title_h + panel_size.y};
  const Transform t = Transform::Fit(view, area);
  DrawPanel(doc, index, at, area, t, PanelStyle{10, 7.5, 2.6, 3.5, ids}, "panel" + std::to_string(k), sum);
  Style frame;
  frame.stroke = palette::kViewFrame;
  frame.stroke_width = 0.8;
  doc->Rectangle(area, frame);
  doc->BeginGroup("panel-title");
  TextStyle pt;
  pt.size_px = 12;
  pt.bold = true;
  std::string l1 = PhiText(at.phi_rad);
  if (SamePhi(cs, task.goal.phi_rad, at.phi_rad)) l1 += " (goal)";
  doc->Text({x0, y0 + 13}, l1, pt);
  TextStyle ps;
  ps.size_px = 11;
  std::string l2 = "slab " + std::to_string(at.slab) + " " + SlabRange(cs.slabs(at.slab));
  if (at.on_boundary) l2 += " (after the boundary)";
  l2 += ": " + std::to_string(sum->prisms) + " prisms, " + std::to_string(sum->items) + " items";
  doc->Text({x0, y0 + 29}, l2, ps);
  doc->EndGroup();
  DrawScaleBar(doc, t, {area.x0, area.y1 + 26}, 80, 10);
  if (sum->labels_skipped > 0) {
    TextStyle note;
    note.size_px = 10;
    note.fill = palette::kWarning;
    note.anchor = "end";
    doc->Text({area.x1, area.y1 + 26},
              std::to_string(sum->labels_skipped) + (sum->labels_skipped == 1 ? " label" : " labels") + " left out",
              note);
  }
}

}  // namespace

std::string RenderSlices(const cspace::CSpaceIndex& index, const std::string& path, const SlicesOptions& options,
                         std::vector<SliceSummary>* summaries) {
  const fmp::v1::CSpace& cs = index.cspace();
  const io::TaskModel& task = index.model().task();
  const std::vector<double> phis = SliceOrientations(cs, task.goal.phi_rad, options.count, path);
  const int n = static_cast<int>(phis.size());
  const int cols = n <= 3 ? std::max(n, 1) : static_cast<int>(std::ceil(std::sqrt(double(n))));
  const int rows = (n + cols - 1) / cols;

  const double margin = 16, title_h = 50, panel_title_h = 36, gap = 18, legend_px = 12;
  const geometry::BBox view = options.has_view ? options.view : ViewBox(task);
  const Vec2 panel = ViewSize(view, options.panel_width_px, 160);
  const double cell_w = panel.x, cell_h = panel_title_h + panel.y + 30;
  const std::vector<LegendEntry> legend = Legend(task, options.ids);
  const double legend_w = LegendWidth(legend, "Legend", legend_px), legend_h = LegendHeight(legend, legend_px);
  const double grid_x0 = margin, grid_y0 = margin + title_h;
  const double grid_w = cols * cell_w + (cols - 1) * gap, grid_h = rows * cell_h + (rows - 1) * gap;
  const std::string name = cs.task().name().empty() ? "(unnamed task)" : cs.task().name();
  std::string range = cs.full_circle()
                          ? std::string("the full circle of phi")
                          : "phi in [" + FormatDeg(cs.phi_min()) + ", " + FormatDeg(cs.phi_max()) + "] deg";
  const std::string head = name + ": " + std::to_string(n) + " C-space slices over " + range;
  const double page_w = std::max(grid_x0 + grid_w + 20 + legend_w, margin + SansWidth(head, 18, true)) + margin;
  const double page_h = grid_y0 + std::max(grid_h, legend_h) + margin;
  SvgDocument doc(page_w, page_h);

  doc.SetTitle(head);
  TextStyle t1;
  t1.size_px = 18;
  t1.bold = true;
  doc.Text({margin, margin + 18}, head, t1);
  TextStyle t2;
  t2.size_px = 13;
  doc.Text(
      {margin, margin + 38},
      std::to_string(cs.slabs_size()) + " slabs; the goal's orientation and the middle of slabs spread over the range",
      t2);
  for (int k = 0; k < n; ++k) {
    const int r = k / cols, c = k % cols;
    SliceSummary sum;
    DrawSlicesPanel(&doc, index, FindSlab(cs, phis[k], path), view,
                    {grid_x0 + c * (cell_w + gap), grid_y0 + r * (cell_h + gap)}, panel, panel_title_h, options.ids, k,
                    &sum);
    if (summaries) summaries->push_back(sum);
  }
  DrawLegend(&doc, {grid_x0 + grid_w + 20, grid_y0}, legend_w, "Legend", legend, legend_px);
  return doc.str();
}

}  // namespace fmp::render
