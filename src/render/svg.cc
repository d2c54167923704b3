#include "render/svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/error.h"
#include "render/palette.h"

namespace fmp::render {

bool SegmentMeetsRect(Vec2 a, Vec2 b, const Rect& r) {
  // Liang-Barsky clipping of a + t (b - a), t in [0, 1], against r.
  double t0 = 0, t1 = 1;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - r.x0, r.x1 - a.x, a.y - r.y0, r.y1 - a.y};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0) {
      if (q[k] < 0) return false;
      continue;
    }
    double t = q[k] / p[k];
    if (p[k] < 0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  return true;
}

Vec2 NearestPoint(const Rect& r, Vec2 p) { return {std::clamp(p.x, r.x0, r.x1), std::clamp(p.y, r.y0, r.y1)}; }

Transform Transform::Fit(const geometry::BBox& world, const Rect& page) {
  double w = world.xmax - world.xmin, h = world.ymax - world.ymin;
  double cx = 0.5 * (world.xmin + world.xmax), cy = 0.5 * (world.ymin + world.ymax);
  if (!(w > 0)) w = 1;
  if (!(h > 0)) h = 1;
  if (!std::isfinite(cx)) cx = 0;
  if (!std::isfinite(cy)) cy = 0;
  const double scale = std::min(page.width() / w, page.height() / h);
  const Vec2 c = page.center();
  // c = offset + scale * (cx, -cy).
  return Transform(scale, {c.x - scale * cx, c.y + scale * cy});
}

std::vector<Vec2> Transform::PageFromWorld(const std::vector<Vec2>& ring_world) const {
  std::vector<Vec2> out;
  out.reserve(ring_world.size());
  for (Vec2 p : ring_world) out.push_back(PageFromWorld(p));
  return out;
}

Rect Transform::PageFromWorld(const geometry::BBox& world) const {
  Vec2 a = PageFromWorld(Vec2{world.xmin, world.ymax}), b = PageFromWorld(Vec2{world.xmax, world.ymin});
  return {a.x, a.y, b.x, b.y};
}

double TextWidth(const std::string& text, double size_px) {
  int chars = 0;
  for (unsigned char c : text)
    if ((c & 0xC0) != 0x80) ++chars;
  return 0.61 * size_px * chars;
}

std::string XmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Numbers of at most this magnitude are written in fixed notation (px).
constexpr double kFixedPx = 1e15;

std::string Fmt(double value) {
  // A picture never holds a non-finite number: the readers keep every input within the ranges in
  // which the drawing's arithmetic stays finite, so one here is a bug.
  if (!std::isfinite(value))
    throw Error(ExitCode::kInternal, "",
                "the picture would hold a non-finite number (" + Num(value) + "); nothing was written");
  char buf[64];
  // Beyond kFixedPx the fixed notation would not fit: such a number is far off the page anyway.
  const bool fixed = std::fabs(value) < kFixedPx;
  std::snprintf(buf, sizeof buf, fixed ? "%.2f" : "%.6e", value);
  std::string s = buf;
  if (fixed && s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

namespace {

std::string StyleAttributes(const Style& s) {
  std::string a;
  a += " fill=\"" + XmlEscape(s.fill.empty() ? "none" : s.fill) + "\"";
  if (!s.stroke.empty() && s.stroke != "none") a += " stroke=\"" + XmlEscape(s.stroke) + "\"";
  if (s.stroke_width >= 0) a += " stroke-width=\"" + Fmt(s.stroke_width) + "\"";
  if (s.opacity >= 0) a += " opacity=\"" + Fmt(s.opacity) + "\"";
  if (s.fill_opacity >= 0) a += " fill-opacity=\"" + Fmt(s.fill_opacity) + "\"";
  if (!s.dash.empty()) a += " stroke-dasharray=\"" + XmlEscape(s.dash) + "\"";
  if (!s.fill_rule.empty()) a += " fill-rule=\"" + XmlEscape(s.fill_rule) + "\"";
  if (!s.line_cap.empty()) a += " stroke-linecap=\"" + XmlEscape(s.line_cap) + "\"";
  if (!s.stroke.empty() && s.stroke != "none") a += " stroke-linejoin=\"round\"";
  if (!s.css_class.empty()) a += " class=\"" + XmlEscape(s.css_class) + "\"";
  return a;
}

// Closes an element: `/>`, or `>` + its tooltip + the end tag.
std::string Close(const std::string& element, const Style& s) {
  if (s.tooltip.empty()) return "/>\n";
  return "><title>" + XmlEscape(s.tooltip) + "</title></" + element + ">\n";
}

std::string Points(const std::vector<Vec2>& points) {
  std::string s;
  for (size_t i = 0; i < points.size(); ++i) {
    if (i) s += ' ';
    s += Fmt(points[i].x) + "," + Fmt(points[i].y);
  }
  return s;
}

}  // namespace

SvgDocument::SvgDocument(double width_px, double height_px) : width_(width_px), height_(height_px) {}

void SvgDocument::Comment(const std::string& text) {
  std::string t = text;
  for (size_t p; (p = t.find("--")) != std::string::npos;) t.replace(p, 2, "- -");
  body_ += "<!-- " + t + " -->\n";
}

void SvgDocument::BeginGroup(const std::string& css_class, const std::string& extra_attributes) {
  std::string e = "<g";
  if (!css_class.empty()) e += " class=\"" + XmlEscape(css_class) + "\"";
  if (!extra_attributes.empty()) e += " " + extra_attributes;
  body_ += e + ">\n";
  ++open_groups_;
}

void SvgDocument::EndGroup() {
  if (open_groups_ == 0) return;
  body_ += "</g>\n";
  --open_groups_;
}

void SvgDocument::ClipRect(const std::string& id, const Rect& r) {
  defs_ += "<clipPath id=\"" + XmlEscape(id) + "\"><rect x=\"" + Fmt(r.x0) + "\" y=\"" + Fmt(r.y0) + "\" width=\"" +
           Fmt(r.width()) + "\" height=\"" + Fmt(r.height()) + "\"/></clipPath>\n";
}

void SvgDocument::Rectangle(const Rect& r, const Style& style) {
  body_ += "<rect x=\"" + Fmt(r.x0) + "\" y=\"" + Fmt(r.y0) + "\" width=\"" + Fmt(r.width()) + "\" height=\"" +
           Fmt(r.height()) + "\"" + StyleAttributes(style) + Close("rect", style);
}

void SvgDocument::Line(Vec2 a, Vec2 b, const Style& style) {
  body_ += "<line x1=\"" + Fmt(a.x) + "\" y1=\"" + Fmt(a.y) + "\" x2=\"" + Fmt(b.x) + "\" y2=\"" + Fmt(b.y) + "\"" +
           StyleAttributes(style) + Close("line", style);
}

void SvgDocument::Polyline(const std::vector<Vec2>& points, const Style& style) {
  body_ += "<polyline points=\"" + Points(points) + "\"" + StyleAttributes(style) + Close("polyline", style);
}

void SvgDocument::Polygon(const std::vector<Vec2>& points, const Style& style) {
  body_ += "<polygon points=\"" + Points(points) + "\"" + StyleAttributes(style) + Close("polygon", style);
}

void SvgDocument::Path(const std::vector<std::vector<Vec2>>& rings, const Style& style) {
  std::string d;
  for (const auto& ring : rings) {
    if (ring.empty()) continue;
    for (size_t i = 0; i < ring.size(); ++i) d += (i == 0 ? "M" : "L") + Fmt(ring[i].x) + "," + Fmt(ring[i].y) + " ";
    d += "Z ";
  }
  if (!d.empty()) d.pop_back();
  body_ += "<path d=\"" + d + "\"" + StyleAttributes(style) + Close("path", style);
}

void SvgDocument::Circle(Vec2 center, double radius_px, const Style& style) {
  body_ += "<circle cx=\"" + Fmt(center.x) + "\" cy=\"" + Fmt(center.y) + "\" r=\"" + Fmt(radius_px) + "\"" +
           StyleAttributes(style) + Close("circle", style);
}

void SvgDocument::Text(Vec2 p, const std::string& text, const TextStyle& s) {
  std::string e = "<text x=\"" + Fmt(p.x) + "\" y=\"" + Fmt(p.y) + "\" font-size=\"" + Fmt(s.size_px) + "\"";
  e += s.monospace ? " font-family=\"DejaVu Sans Mono, Liberation Mono, monospace\""
                   : " font-family=\"DejaVu Sans, Liberation Sans, Arial, sans-serif\"";
  e += " fill=\"" + XmlEscape(s.fill) + "\"";
  if (s.anchor != "start") e += " text-anchor=\"" + XmlEscape(s.anchor) + "\"";
  if (s.bold) e += " font-weight=\"bold\"";
  if (s.halo_px > 0)
    e += " stroke=\"#fff\" stroke-width=\"" + Fmt(s.halo_px) + "\" stroke-linejoin=\"round\" paint-order=\"stroke\"";
  if (!s.css_class.empty()) e += " class=\"" + XmlEscape(s.css_class) + "\"";
  body_ += e + ">" + XmlEscape(text) + "</text>\n";
}

std::string SvgDocument::str() const {
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + Fmt(width_) + "\" height=\"" +
         Fmt(height_) + "\" viewBox=\"0 0 " + Fmt(width_) + " " + Fmt(height_) + "\">\n";
  if (!title_.empty()) out += "<title>" + XmlEscape(title_) + "</title>\n";
  if (!defs_.empty()) out += "<defs>\n" + defs_ + "</defs>\n";
  out += "<rect x=\"0\" y=\"0\" width=\"" + Fmt(width_) + "\" height=\"" + Fmt(height_) +
         "\" fill=\"#fff\" class=\"background\"/>\n";
  out += body_;
  for (int k = 0; k < open_groups_; ++k) out += "</g>\n";
  out += "</svg>\n";
  return out;
}

namespace {
double LegendLine(double size_px) { return 1.55 * size_px; }
constexpr double kSwatchWidth = 26;
// Width of the column of kCode examples.
double CodeColumn(const std::vector<LegendEntry>& entries, double size_px) {
  double w = 0;
  for (const LegendEntry& e : entries)
    if (e.swatch == LegendEntry::Swatch::kCode) w = std::max(w, TextWidth(e.code, size_px));
  return w + 8;
}
}  // namespace

double LegendWidth(const std::vector<LegendEntry>& entries, const std::string& heading, double size_px) {
  double w = TextWidth(heading, size_px);
  const double code = CodeColumn(entries, size_px);
  for (const LegendEntry& e : entries) {
    double indent = e.swatch == LegendEntry::Swatch::kNote   ? 0
                    : e.swatch == LegendEntry::Swatch::kCode ? code
                                                             : kSwatchWidth + 8;
    w = std::max(w, indent + TextWidth(e.text, size_px));
  }
  return w + 16;
}

double LegendHeight(const std::vector<LegendEntry>& entries, double size_px) {
  return 8 + LegendLine(size_px) * (1 + entries.size()) + 6;
}

Rect DrawLegend(SvgDocument* doc, Vec2 top_left, double width, const std::string& heading,
                const std::vector<LegendEntry>& entries, double size_px) {
  const double line = LegendLine(size_px);
  Rect box{top_left.x, top_left.y, top_left.x + width, top_left.y + LegendHeight(entries, size_px)};
  doc->BeginGroup("legend");
  Style frame;
  frame.fill = "#fff";
  frame.stroke = "#888";
  frame.stroke_width = 0.8;
  doc->Rectangle(box, frame);
  TextStyle head;
  head.size_px = size_px;
  head.bold = true;
  double y = box.y0 + 8 + 0.8 * line;
  doc->Text({box.x0 + 8, y}, heading, head);
  TextStyle text;
  text.size_px = size_px;
  text.monospace = true;
  const double swatch_w = kSwatchWidth, text_x = box.x0 + 8 + swatch_w + 8;
  const double code_x = box.x0 + 8 + CodeColumn(entries, size_px);
  TextStyle code = text;
  code.bold = true;
  for (const LegendEntry& e : entries) {
    y += line;
    const double mid = y - 0.33 * size_px;
    switch (e.swatch) {
      case LegendEntry::Swatch::kFill:
        doc->Rectangle({box.x0 + 8, mid - 0.45 * size_px, box.x0 + 8 + swatch_w, mid + 0.45 * size_px}, e.style);
        break;
      case LegendEntry::Swatch::kLine:
        doc->Line({box.x0 + 8, mid}, {box.x0 + 8 + swatch_w, mid}, e.style);
        break;
      case LegendEntry::Swatch::kMarker:
        doc->Circle({box.x0 + 8 + 0.5 * swatch_w, mid}, 0.3 * size_px, e.style);
        break;
      case LegendEntry::Swatch::kNote:
      case LegendEntry::Swatch::kBlank:
        break;
      case LegendEntry::Swatch::kCode:
        doc->Text({box.x0 + 8, y}, e.code, code);
        break;
    }
    const double x = e.swatch == LegendEntry::Swatch::kNote   ? box.x0 + 8
                     : e.swatch == LegendEntry::Swatch::kCode ? code_x
                                                              : text_x;
    if (!e.text.empty()) doc->Text({x, y}, e.text, text);
  }
  doc->EndGroup();
  return box;
}

double NiceLength(double target_mm) {
  if (!(target_mm > 0) || !std::isfinite(target_mm)) return 1;
  const double p = std::pow(10.0, std::floor(std::log10(target_mm)));
  const double m = target_mm / p;  // in [1, 10)
  double nice = m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10;
  return nice * p;
}

void DrawPageFrame(SvgDocument* doc, const Transform& page_from_world, const Rect& area, double margin,
                   const std::string& title, double legend_width, const std::string& legend_heading,
                   const std::vector<LegendEntry>& legend) {
  TextStyle t1;
  t1.size_px = 18, t1.bold = true;
  doc->Text({margin, margin + 18}, title, t1);
  DrawScaleBar(doc, page_from_world, {area.x0, area.y1 + 32}, 120);
  DrawLegend(doc, {area.x1 + 20, area.y0}, legend_width, legend_heading, legend);
}

double SansWidth(const std::string& text, double size_px, bool bold) {
  return TextWidth(text, size_px) * (bold ? 1.05 : 0.95);
}

std::string Printf(const char* format, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, value);
  std::string s = buf;
  if (s == "-0") s = "0";
  return s;
}

Vec2 ViewSize(const geometry::BBox& world, double width_px, double min_width_px) {
  const double vw = world.xmax - world.xmin, vh = world.ymax - world.ymin;
  double w = std::max(min_width_px, width_px), h = w * vh / vw;
  if (h > 1.1 * w) {  // a tall scene: keep the view at most about square
    h = 1.1 * w;
    w = h * vw / vh;
  }
  return {w, h};
}

ViewPage LayoutViewPage(const geometry::BBox& world, double width_px, const std::string& heading,
                        const std::vector<std::string>& lines, const std::vector<LegendEntry>& legend,
                        double legend_px) {
  ViewPage page;
  const double margin = page.margin;
  const double title_h = 34 + 20 * lines.size() + 4;
  const Vec2 size = ViewSize(world, width_px, 200);
  page.area = {margin, margin + title_h, margin + size.x, margin + title_h + size.y};
  page.legend_width = LegendWidth(legend, "Legend", legend_px);
  double title_w = SansWidth(heading, 18, true);
  for (const std::string& l : lines) title_w = std::max(title_w, SansWidth(l, 13));
  page.width = std::max(page.area.x1 + 20 + page.legend_width, margin + title_w) + margin;
  page.height = std::max(page.area.y1 + 44, page.area.y0 + LegendHeight(legend, legend_px)) + margin;
  return page;
}

void DrawViewPageFrame(SvgDocument* doc, const Transform& page_from_world, const ViewPage& page,
                       const std::string& heading, const std::vector<std::string>& lines,
                       const std::string& line_fill) {
  Style frame;
  frame.stroke = palette::kViewFrame;
  frame.stroke_width = 0.8;
  doc->Rectangle(page.area, frame);
  doc->BeginGroup("title");
  TextStyle t1;
  t1.size_px = 18;
  t1.bold = true;
  doc->Text({page.margin, page.margin + 18}, heading, t1);
  TextStyle t2;
  t2.size_px = 13;
  t2.fill = line_fill;
  for (size_t k = 0; k < lines.size(); ++k) doc->Text({page.margin, page.margin + 42 + 20 * k}, lines[k], t2);
  doc->EndGroup();
  DrawScaleBar(doc, page_from_world, {page.area.x0, page.area.y1 + 32}, 120);
}

Rect DrawScaleBar(SvgDocument* doc, const Transform& page_from_world, Vec2 left_bottom, double target_px,
                  double size_px) {
  const double len_mm = NiceLength(target_px / page_from_world.scale());
  const double len_px = len_mm * page_from_world.scale();
  const double x0 = left_bottom.x, y = left_bottom.y - size_px - 4;
  doc->BeginGroup("scale-bar");
  Style black;
  black.fill = "#000";
  doc->Rectangle({x0, y - 3, x0 + 0.5 * len_px, y}, black);
  Style white;
  white.fill = "#fff";
  white.stroke = "#000";
  white.stroke_width = 0.8;
  doc->Rectangle({x0 + 0.5 * len_px, y - 3, x0 + len_px, y}, white);
  Style frame;
  frame.stroke = "#000";
  frame.stroke_width = 0.8;
  doc->Rectangle({x0, y - 3, x0 + len_px, y}, frame);
  TextStyle t;
  t.size_px = size_px;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g mm", len_mm);
  t.anchor = "start";
  doc->Text({x0, left_bottom.y}, "0", t);
  t.anchor = "end";
  doc->Text({x0 + len_px, left_bottom.y}, buf, t);
  doc->EndGroup();
  return {x0, y - 3, x0 + std::max(len_px, TextWidth(buf, size_px) + size_px), left_bottom.y + 0.25 * size_px};
}

namespace {

// The box of a monospace text whose baseline starts at p.
Rect TextBox(Vec2 baseline, const std::string& text, double size_px) {
  const double pad = 1;
  return {baseline.x - pad, baseline.y - 0.78 * size_px - pad, baseline.x + TextWidth(text, size_px) + pad,
          baseline.y + 0.24 * size_px + pad};
}

}  // namespace

bool LabelPlacer::Free(const Rect& box) const {
  if (!bounds_.Contains(box)) return false;
  for (const PlacedLabel& l : placed_)
    if (l.box.Overlaps(box)) return false;
  for (const Rect& r : reserved_)
    if (r.Overlaps(box)) return false;
  for (const Seg& s : segments_)
    if (SegmentMeetsRect(s.a, s.b, box.Inflated(s.half_width))) return false;
  for (const Seg& s : leaders_)
    if (SegmentMeetsRect(s.a, s.b, box.Inflated(s.half_width))) return false;
  return true;
}

namespace {
bool SegmentsCross(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const Vec2 d1 = b - a, d2 = d - c;
  const double den = geometry::Cross(d1, d2);
  if (den == 0) return false;
  const double u = geometry::Cross(c - a, d2) / den, v = geometry::Cross(c - a, d1) / den;
  return u > 0 && u < 1 && v > 0 && v < 1;
}
double DistanceToSegment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = geometry::Dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(geometry::Dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return geometry::Norm(p - (a + t * ab));
}
}  // namespace

bool LabelPlacer::LeaderFree(Vec2 anchor, Vec2 foot, bool cross_segments) const {
  // The leader may not cross a placed label, another leader, or a reserved segment (other than
  // one its anchor lies on).
  for (const PlacedLabel& l : placed_)
    if (SegmentMeetsRect(anchor, foot, l.box)) return false;
  if (!cross_segments)
    for (const Seg& s : segments_)
      if (DistanceToSegment(anchor, s.a, s.b) > s.half_width + 0.5 && SegmentsCross(anchor, foot, s.a, s.b))
        return false;
  for (const Seg& s : leaders_)
    if (SegmentsCross(anchor, foot, s.a, s.b)) return false;
  return true;
}

std::optional<PlacedLabel> LabelPlacer::Place(Vec2 anchor, const std::string& text, double size_px, double min_size_px,
                                              Vec2 preferred) {
  // Candidates: eight directions (page frame, y down) at five distances and a few sizes, tried
  // in order of a cost that grows with the distance, the angle from the preferred direction and
  // the shrinking, so that a label keeps close to its anchor on the preferred side, a little
  // smaller if need be, before it moves away or round to the other side. Without a preferred
  // direction: right-up first, then around.
  struct Candidate {
    double cost;
    int order;  // ties: the order of generation
    Vec2 d;
    double r, size;
  };
  const double s = std::sqrt(0.5);
  const Vec2 compass[8] = {{s, -s}, {1, 0}, {s, s}, {0, 1}, {-s, s}, {-1, 0}, {-s, -s}, {0, -1}};
  const double radii[5] = {3, 9, 18, 30, 46};
  std::vector<double> sizes;
  for (double size = size_px; size >= min_size_px - 1e-9 && sizes.size() < 6; size *= 0.85) {
    sizes.push_back(size);
    if (min_size_px <= 0) break;
  }
  const double pn = geometry::Norm(preferred);
  const Vec2 u = pn > 0 ? (1 / pn) * preferred : Vec2{0, 0};
  std::vector<Candidate> candidates;
  for (size_t si = 0; si < sizes.size(); ++si)
    for (int ri = 0; ri < 5; ++ri)
      for (int di = 0; di < 8; ++di) {
        const Vec2 d = compass[di];
        const double turn = pn > 0 ? 1 - geometry::Dot(d, u) : 0;  // 0 (along) .. 2 (opposite)
        const double cost = 1.0 * ri + 1.2 * turn + 1.5 * si;
        candidates.push_back({cost, static_cast<int>(candidates.size()), d, radii[ri], sizes[si]});
      }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.cost < b.cost - 1e-12; });
  // Two passes: the second lets a leader cross reserved segments (a label for a point walled in
  // by C-items must cross one to get out).
  for (int pass = 0; pass < 2; ++pass)
    for (const Candidate& c : candidates) {
      const double w = TextWidth(text, c.size), h = 1.02 * c.size;
      // Place the box on the side d points to: its near edge r px from the anchor.
      double x0, y0;
      if (c.d.x > 0.3)
        x0 = anchor.x + c.d.x * c.r;
      else if (c.d.x < -0.3)
        x0 = anchor.x + c.d.x * c.r - w;
      else
        x0 = anchor.x - 0.5 * w;
      if (c.d.y > 0.3)
        y0 = anchor.y + c.d.y * c.r;
      else if (c.d.y < -0.3)
        y0 = anchor.y + c.d.y * c.r - h;
      else
        y0 = anchor.y - 0.5 * h;
      const Vec2 baseline{x0, y0 + 0.78 * c.size};
      const Rect box = TextBox(baseline, text, c.size);
      if (!Free(box)) continue;
      const Vec2 foot = NearestPoint(box, anchor);
      const bool leader = geometry::Norm(foot - anchor) > 3.5;
      if (leader && !LeaderFree(anchor, foot, /*cross_segments=*/pass == 1)) continue;
      PlacedLabel label;
      label.text = text;
      label.anchor = anchor;
      label.baseline = baseline;
      label.box = box;
      label.size_px = c.size;
      label.leader = leader;
      placed_.push_back(label);
      if (leader) leaders_.push_back({anchor, foot, 0.5});
      return label;
    }
  ++skipped_;
  return std::nullopt;
}

void DrawLabel(SvgDocument* doc, const PlacedLabel& label, const std::string& color, const std::string& css_class) {
  if (label.leader) {
    Style leader;
    leader.stroke = "#555";
    leader.stroke_width = 0.6;
    doc->Line(label.anchor, NearestPoint(label.box, label.anchor), leader);
  }
  TextStyle t;
  t.size_px = label.size_px;
  t.monospace = true;
  t.fill = color;
  t.halo_px = 2.5;
  t.css_class = css_class;
  doc->Text(label.baseline, label.text, t);
}

LegendEntry LegendFill(const std::string& fill, const std::string& stroke, double fill_opacity, double stroke_width,
                       const std::string& text) {
  LegendEntry l;
  l.swatch = LegendEntry::Swatch::kFill;
  l.style.fill = fill;
  l.style.stroke = stroke;
  l.style.stroke_width = stroke_width;
  l.style.fill_opacity = fill_opacity;
  l.text = text;
  return l;
}

LegendEntry LegendLine(const std::string& stroke, double width, const std::string& dash, const std::string& text) {
  LegendEntry l;
  l.swatch = LegendEntry::Swatch::kLine;
  l.style.stroke = stroke;
  l.style.stroke_width = width;
  l.style.dash = dash;
  l.text = text;
  return l;
}

LegendEntry LegendNote(const std::string& text) {
  LegendEntry l;
  l.text = text;
  return l;
}

}  // namespace fmp::render
