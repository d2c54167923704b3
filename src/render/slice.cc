#include "render/slice.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "common/error.h"
#include "cspace/tolerances.h"
#include "render/svg.h"

namespace fmp::render {

namespace {

using fmp::v1::Contact;

constexpr double kSamePhi = 1e-9;  // rad: M is drawn at a configuration whose phi is this close

// Colours (colour-blind safe pairs: blue / orange for the contact types, green / red-purple for
// initial / goal).
const char* const kObstacleFill = "#c9c9c9";
const char* const kPrismFill = "#e3eefa";
const char* const kPrismStroke = "#8aa9cf";
const char* const kTypeB = "#1f5fbf";
const char* const kTypeA = "#e06000";
const char* const kBoundItem = "#777";
const char* const kStatic = "#5a4632";
const char* const kInitial = "#1a9850";
const char* const kGoal = "#c51b7d";
const char* const kSmallFree = "#004c6d";

// A free component whose page size is below this (px) is circled.
constexpr double kSmallComponentPx = 8;

std::string Printf(const char* format, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, value);
  std::string s = buf;
  if (s == "-0") s = "0";
  return s;
}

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
    case Contact::TYPE_A: return kTypeA;
    case Contact::TYPE_B: return kTypeB;
    default: return kBoundItem;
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
    for (Vec2 p : s.ring)
      view.Add({std::clamp(p.x, limit.xmin, limit.xmax), std::clamp(p.y, limit.ymin, limit.ymax)});
  const double m = 0.04 * std::max(view.xmax - view.xmin, view.ymax - view.ymin);
  view.xmin -= m;
  view.ymin -= m;
  view.xmax += m;
  view.ymax += m;
  return view;
}

const char* const kStaticFillColor = "#b9ad9f";
const char* const kStaticColor = "#5a4632";

void DrawTaskGround(SvgDocument* doc, const Transform& t, const io::TaskModel& task) {
  Style box;
  box.stroke = "#000", box.stroke_width = 1, box.dash = "6 3", box.css_class = "workspace";
  doc->Rectangle(t.PageFromWorld(geometry::BBox{task.x_min, task.y_min, task.x_max, task.y_max}), box);
  for (const auto& s : task.statics) {
    Style st;
    st.fill = kStaticFillColor, st.stroke = kStaticColor, st.stroke_width = 1.2, st.css_class = "static";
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

// Draws one slice panel into area (page px) with the world mapped by t.
void DrawPanel(SvgDocument* doc, const cspace::CSpaceIndex& index, const SlabAt& at, const Rect& area,
               const Transform& t, const PanelStyle& ps, const std::string& id, SliceSummary* summary) {
  const fmp::v1::CSpace& cs = index.cspace();
  const cspace::Model& model = index.model();
  const io::TaskModel& task = model.task();
  const cspace::Sections& sections = index.sections();
  const fmp::v1::Slab& slab = cs.slabs(at.slab);
  const double phi = at.phi_rad;
  const geometry::Box& box = model.box();
  const Rect box_page = t.PageFromWorld(geometry::BBox{box.xmin, box.ymin, box.xmax, box.ymax});

  doc->ClipRect(id + "-view", area);
  doc->ClipRect(id + "-box", box_page);
  // data-slab and data-phi-rad let tests match the panel against the artefact.
  doc->BeginGroup("panel", "clip-path=\"url(#" + id + "-view)\" data-slab=\"" + std::to_string(at.slab) +
                               "\" data-phi-rad=\"" + Printf("%.17g", phi) + "\"");

  // The C-obstacle slice: the box filled, the free slice cut out of it.
  std::vector<Vec2> small;  // centres of free components too small to see (page px)
  doc->BeginGroup("c-obstacle");
  Style obstacle;
  obstacle.fill = kObstacleFill;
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

  // The C-prisms of the slab at phi.
  doc->BeginGroup("prisms");
  for (int p : slab.prisms()) {
    cspace::Triangle2 tri = sections.PrismAt(p, phi);
    Style s;
    s.fill = kPrismFill;
    s.stroke = kPrismStroke;
    s.stroke_width = 0.6;
    s.css_class = "prism";
    s.tooltip = "prism " + std::to_string(p);
    doc->Polygon(t.PageFromWorld(std::vector<Vec2>{tri.p[0], tri.p[1], tri.p[2]}), s);
  }
  doc->EndGroup();

  // The workspace box and the static objects.
  Style box_style;
  box_style.stroke = "#000";
  box_style.stroke_width = 1;
  box_style.dash = "6 3";
  box_style.css_class = "workspace";
  doc->Rectangle(box_page, box_style);
  doc->BeginGroup("statics");
  for (const auto& s : task.statics) {
    Style st;
    st.stroke = kStatic;
    st.stroke_width = 1.3;
    st.css_class = "static";
    st.tooltip = s.name;
    doc->Polygon(t.PageFromWorld(s.ring), st);
  }
  doc->EndGroup();

  // The C-items.
  struct ItemPage {
    int id;
    Vec2 a, b;
    std::string label, color;
  };
  std::vector<ItemPage> items;
  doc->BeginGroup("items");
  for (int it : slab.items()) {
    cspace::Segment2 seg = sections.ItemAt(it, phi);
    const Contact& c = cs.contacts(cs.items(it).contact());
    ItemPage ip{it, t.PageFromWorld(seg.a), t.PageFromWorld(seg.b), ContactLabel(c), ItemColor(c)};
    Style s;
    s.stroke = ip.color;
    s.stroke_width = ps.item_width;
    s.line_cap = "round";
    s.css_class = "item";
    s.tooltip = "item " + std::to_string(it) + ": " + ip.label + " (contact " +
                std::to_string(cs.items(it).contact()) + ")";
    doc->Line(ip.a, ip.b, s);
    items.push_back(ip);
  }
  doc->EndGroup();

  // The manipulated object at the initial and goal configurations.
  struct Marker {
    Vec2 p;
    std::string text, color;
  };
  std::vector<Marker> markers;
  doc->BeginGroup("configurations");
  for (int which = 0; which < 2; ++which) {
    const geometry::Pose& pose = which == 0 ? task.initial : task.goal;
    const std::string color = which == 0 ? kInitial : kGoal;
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
    doc->Circle(m.p, ps.marker_r, s);
  }
  doc->EndGroup();
  for (Vec2 c : small) {
    Style s;
    s.stroke = kSmallFree;
    s.stroke_width = 1.2;
    s.dash = "2 2";
    s.css_class = "small-free";
    s.tooltip = "a free component smaller than " + Fmt(kSmallComponentPx) + " px";
    doc->Circle(c, 9, s);
  }
  doc->EndGroup();  // panel

  // Labels, placed greedily: configurations first, then the C-items (longest first), then ids.
  LabelPlacer placer(area.Inflated(-2));
  for (const Marker& m : markers)
    placer.Reserve(Rect{m.p.x, m.p.y, m.p.x, m.p.y}.Inflated(ps.marker_r + 1));
  for (const ItemPage& ip : items) placer.ReserveSegment(ip.a, ip.b, 0.5 * ps.item_width + 0.5);
  // Keep labels off the workspace box's dashed outline too.
  const Vec2 corners[4] = {{box_page.x0, box_page.y0}, {box_page.x1, box_page.y0}, {box_page.x1, box_page.y1},
                           {box_page.x0, box_page.y1}};
  for (int k = 0; k < 4; ++k) placer.ReserveSegment(corners[k], corners[(k + 1) % 4], 1);
  struct Pending {
    PlacedLabel label;
    std::string color, css;
  };
  std::vector<Pending> drawn;
  for (const Marker& m : markers)
    if (auto l = placer.Place(m.p, m.text, ps.label_px, ps.label_min_px, {1, -1}))
      drawn.push_back({*l, m.color, "label config"});
  std::vector<const ItemPage*> order;
  for (const ItemPage& ip : items) order.push_back(&ip);
  std::stable_sort(order.begin(), order.end(), [](const ItemPage* x, const ItemPage* y) {
    return geometry::Norm(x->b - x->a) > geometry::Norm(y->b - y->a);
  });
  int placed_items = 0, skipped_items = 0;
  for (const ItemPage* ip : order) {
    // Prefer the obstacle side (the free side is on the item's left, in the world frame).
    if (!area.Contains(0.5 * (ip->a + ip->b))) continue;  // outside the view (--view)
    const Vec2 d = ip->b - ip->a;
    const Vec2 obstacle_side{-d.y, d.x};  // right of d in the world = this in the page (y down)
    auto l = placer.Place(0.5 * (ip->a + ip->b), ip->label, ps.label_px, ps.label_min_px, obstacle_side);
    if (l) {
      drawn.push_back({*l, ip->color, "label item"});
      ++placed_items;
    } else {
      ++skipped_items;
    }
  }
  if (ps.ids) {
    for (size_t o = 0; o < task.statics.size(); ++o)
      for (size_t v = 0; v < task.statics[o].ring.size(); ++v) {
        Vec2 p = t.PageFromWorld(task.statics[o].ring[v]);
        if (!area.Contains(p)) continue;
        std::string text = "s" + std::to_string(o) + "v" + std::to_string(v);
        if (auto l = placer.Place(p, text, 0.85 * ps.label_px, ps.label_min_px * 0.85, {-1, 1}))
          drawn.push_back({*l, kStatic, "label vertex"});
      }
    for (int p : slab.prisms()) {
      cspace::Triangle2 tri = sections.PrismAt(p, phi);
      Vec2 c = t.PageFromWorld((1.0 / 3) * (tri.p[0] + tri.p[1] + tri.p[2]));
      if (auto l = placer.Place(c, "p" + std::to_string(p), 0.8 * ps.label_px, ps.label_min_px * 0.8))
        drawn.push_back({*l, "#4a6a94", "label prism"});
    }
  }
  doc->BeginGroup("labels");
  for (const Pending& p : drawn) DrawLabel(doc, p.label, p.color, p.css);
  doc->EndGroup();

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
// Estimated width (px) of text in the sans-serif font (DejaVu Sans averages about 0.55 em a
// character on our titles; bold a little more).
double SansWidth(const std::string& text, double size_px, bool bold = false) {
  return TextWidth(text, size_px) * (bold ? 1.05 : 0.95);
}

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

std::string PhiText(double phi) {
  return "phi = " + FormatDeg(phi) + " deg = " + Printf("%.6g", phi) + " rad";
}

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
  fill(kObstacleFill, "", -1, "C-obstacle: box minus free slice");
  fill(kPrismFill, kPrismStroke, -1, "C-prism at phi: a free triangle");
  line(kTypeB, 3.2, "", "C-item, type B: M vertex on S edge");
  line(kTypeA, 3.2, "", "C-item, type A: S vertex on M edge");
  line("#000", 1, "6 3", "workspace box (reference point)");
  line(kStatic, 1.3, "", names[0]);
  for (size_t k = 1; k < names.size(); ++k) {
    LegendEntry l;
    l.swatch = LegendEntry::Swatch::kBlank;
    l.text = names[k];
    e.push_back(l);
  }
  fill(kInitial, kInitial, 0.13, "M '" + m + "' at the initial config.");
  fill(kGoal, kGoal, 0.13, "M '" + m + "' at the goal config.");
  LegendEntry ref;
  ref.swatch = LegendEntry::Swatch::kMarker;
  ref.style.fill = "#444";
  ref.text = "reference point of M there";
  e.push_back(ref);
  line(kSmallFree, 1.2, "2 2", "circled: a free part too small to see");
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
        case Contact::BOUND_X_MIN: return "x=min";
        case Contact::BOUND_X_MAX: return "x=max";
        case Contact::BOUND_Y_MIN: return "y=min";
        case Contact::BOUND_Y_MAX: return "y=max";
        default: return "bound?";
      }
    default:
      return "?";
  }
}

std::string FormatDeg(double phi_rad) { return Printf("%.6g", phi_rad * 180 / M_PI); }

SlabAt FindSlab(const fmp::v1::CSpace& cs, double phi_rad, const std::string& path) {
  SlabAt at;
  double phi = cs.full_circle() ? Wrap(phi_rad) : phi_rad;
  if (!std::isfinite(phi) || phi < cs.phi_min() - cspace::kPhiTolerance ||
      phi > cs.phi_max() + cspace::kPhiTolerance)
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

std::string RenderSlice(const cspace::CSpaceIndex& index, const std::string& path, const SliceOptions& options,
                        SliceSummary* summary) {
  const fmp::v1::CSpace& cs = index.cspace();
  const io::TaskModel& task = index.model().task();
  const SlabAt at = FindSlab(cs, options.phi_rad, path);
  const fmp::v1::Slab& slab = cs.slabs(at.slab);

  const double margin = 16, base_title_h = 78, legend_px = 12;
  const geometry::BBox view = options.has_view ? options.view : ViewBox(task);
  const double vw = view.xmax - view.xmin, vh = view.ymax - view.ymin;
  double w = std::max(200.0, options.width_px), h = w * vh / vw;
  if (h > 1.1 * w) {  // a tall scene: keep the page at most about square
    h = 1.1 * w;
    w = h * vw / vh;
  }
  std::vector<LegendEntry> legend = Legend(task, options.ids);
  legend.insert(legend.end(), options.extra_legend.begin(), options.extra_legend.end());
  const double legend_w = LegendWidth(legend, "Legend", legend_px), legend_h = LegendHeight(legend, legend_px);
  const double title_h = options.extra_line.empty() ? base_title_h : base_title_h + 20;
  const Rect area{margin, margin + title_h, margin + w, margin + title_h + h};
  const std::string name = cs.task().name().empty() ? "(unnamed task)" : cs.task().name();
  const std::string head =
      options.title.empty() ? name + ": C-space slice at " + PhiText(at.phi_rad) : options.title;
  std::string line2 = "slab " + std::to_string(at.slab) + " of " + std::to_string(cs.slabs_size()) +
                      ", phi in " + SlabRange(slab);
  if (at.on_boundary)
    line2 += " (phi is on the boundary of slabs " + std::to_string(at.slab - 1) + " and " +
             std::to_string(at.slab) + ": the slab after it is shown)";
  else if (at.slab == cs.slabs_size() - 1 && at.phi_rad >= slab.phi_end() - cspace::kPhiTolerance)
    line2 += " (phi is the end of the range: the last slab is shown)";
  if (std::fabs(at.phi_rad - options.phi_rad) > 1e-12)
    line2 += "; phi given as " + FormatDeg(options.phi_rad) + " deg";
  std::string line3 = std::to_string(slab.prisms_size()) + " C-prisms, " + std::to_string(slab.items_size()) +
                      " C-items; decomposition range " +
                      (cs.full_circle() ? std::string("full circle")
                                        : "[" + FormatDeg(cs.phi_min()) + ", " + FormatDeg(cs.phi_max()) + "] deg") +
                      ", " + std::to_string(cs.slabs_size()) + " slabs";
  const double title_w = std::max({SansWidth(head, 18, true), SansWidth(line2, 13), SansWidth(line3, 13),
                                   SansWidth(options.extra_line, 13)});
  const double page_w = std::max(area.x1 + 20 + legend_w, margin + title_w) + margin;
  const double page_h = std::max(area.y1 + 44, area.y0 + legend_h) + margin;
  SvgDocument doc(page_w, page_h);
  const Transform t = Transform::Fit(view, area);

  SliceSummary sum;
  DrawPanel(&doc, index, at, area, t, PanelStyle{legend_px, 9, 3.2, 4.5, options.ids}, "slice", &sum);
  if (options.overlay) {
    doc.BeginGroup("overlay", "clip-path=\"url(#slice-view)\"");
    options.overlay(&doc, t, area, at);
    doc.EndGroup();
  }
  Style frame;
  frame.stroke = "#888";
  frame.stroke_width = 0.8;
  doc.Rectangle(area, frame);

  // Title.
  doc.SetTitle(head);
  doc.BeginGroup("title");
  TextStyle t1;
  t1.size_px = 18;
  t1.bold = true;
  doc.Text({margin, margin + 18}, head, t1);
  TextStyle t2;
  t2.size_px = 13;
  doc.Text({margin, margin + 42}, line2, t2);
  doc.Text({margin, margin + 62}, line3, t2);
  if (!options.extra_line.empty()) doc.Text({margin, margin + 82}, options.extra_line, t2);
  doc.EndGroup();

  DrawScaleBar(&doc, t, {area.x0, area.y1 + 32}, 120);
  if (sum.labels_skipped > 0) {
    TextStyle n;
    n.size_px = 11;
    n.fill = "#a00";
    const std::string note = std::to_string(sum.labels_skipped) + " of " + std::to_string(sum.items) +
                             " C-item labels left out for lack of room: hover an item for its label, or use"
                             " --width or --view";
    doc.Text({area.x0, area.y1 + 50}, note, n);
    doc.SetSize(std::max(doc.width(), area.x0 + SansWidth(note, 11) + margin),
                std::max(doc.height(), area.y1 + 50 + margin));
  }
  DrawLegend(&doc, {area.x1 + 20, area.y0}, legend_w, "Legend", legend, legend_px);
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
  const double vw = view.xmax - view.xmin, vh = view.ymax - view.ymin;
  double pw = std::max(160.0, options.panel_width_px), ph = pw * vh / vw;
  if (ph > 1.1 * pw) {
    ph = 1.1 * pw;
    pw = ph * vw / vh;
  }
  const double cell_w = pw, cell_h = panel_title_h + ph + 30;
  const std::vector<LegendEntry> legend = Legend(task, options.ids);
  const double legend_w = LegendWidth(legend, "Legend", legend_px), legend_h = LegendHeight(legend, legend_px);
  const double grid_x0 = margin, grid_y0 = margin + title_h;
  const double grid_w = cols * cell_w + (cols - 1) * gap, grid_h = rows * cell_h + (rows - 1) * gap;
  const std::string name = cs.task().name().empty() ? "(unnamed task)" : cs.task().name();
  std::string range = cs.full_circle() ? std::string("the full circle of phi")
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
  doc.Text({margin, margin + 38},
           std::to_string(cs.slabs_size()) + " slabs; the goal's orientation and the middle of slabs spread over the range",
           t2);

  int skipped = 0;
  for (int k = 0; k < n; ++k) {
    const int r = k / cols, c = k % cols;
    const double x0 = grid_x0 + c * (cell_w + gap), y0 = grid_y0 + r * (cell_h + gap);
    const Rect area{x0, y0 + panel_title_h, x0 + pw, y0 + panel_title_h + ph};
    const SlabAt at = FindSlab(cs, phis[k], path);
    const Transform t = Transform::Fit(view, area);
    SliceSummary sum;
    DrawPanel(&doc, index, at, area, t, PanelStyle{10, 7.5, 2.6, 3.5, options.ids}, "panel" + std::to_string(k),
              &sum);
    skipped += sum.labels_skipped;
    if (summaries) summaries->push_back(sum);
    Style frame;
    frame.stroke = "#888";
    frame.stroke_width = 0.8;
    doc.Rectangle(area, frame);
    doc.BeginGroup("panel-title");
    TextStyle pt;
    pt.size_px = 12;
    pt.bold = true;
    std::string l1 = PhiText(at.phi_rad);
    if (SamePhi(cs, task.goal.phi_rad, at.phi_rad)) l1 += " (goal)";
    doc.Text({x0, y0 + 13}, l1, pt);
    TextStyle ps;
    ps.size_px = 11;
    std::string l2 = "slab " + std::to_string(at.slab) + " " + SlabRange(cs.slabs(at.slab));
    if (at.on_boundary) l2 += " (after the boundary)";
    l2 += ": " + std::to_string(sum.prisms) + " prisms, " + std::to_string(sum.items) + " items";
    doc.Text({x0, y0 + 29}, l2, ps);
    doc.EndGroup();
    DrawScaleBar(&doc, t, {area.x0, area.y1 + 26}, 80, 10);
    if (sum.labels_skipped > 0) {
      TextStyle note;
      note.size_px = 10;
      note.fill = "#a00";
      note.anchor = "end";
      doc.Text({area.x1, area.y1 + 26}, std::to_string(sum.labels_skipped) +
                                            (sum.labels_skipped == 1 ? " label" : " labels") + " left out", note);
    }
  }
  DrawLegend(&doc, {grid_x0 + grid_w + 20, grid_y0}, legend_w, "Legend", legend, legend_px);
  return doc.str();
}

}  // namespace fmp::render
