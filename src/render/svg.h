// A small SVG writer for fmp's pictures (the render tool): a page in px, a world -> page transform
// (world mm with y up -> page px with y down), styled rectangles, lines, polygons, paths with
// holes, circles, text and groups, a legend, a mm scale bar, and a greedy label placer that keeps
// labels from colliding with each other and with reserved areas.
//
// Everything here is plain text output with no dependency beyond the standard library and
// geometry/types.h (no CGAL). Coordinates given to SvgDocument are page px; a caller maps world
// points with Transform::PageFromWorld first. Numbers are written with 2 decimals (1/100 px).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "geometry/types.h"

namespace fmp::render {

using geometry::Vec2;

// An axis-aligned rectangle in page px (x0 <= x1, y0 <= y1).
struct Rect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
  Vec2 center() const { return {0.5 * (x0 + x1), 0.5 * (y0 + y1)}; }
  // Interiors overlap, or come closer than margin px.
  bool Overlaps(const Rect& o, double margin = 0) const {
    return x0 < o.x1 + margin && o.x0 < x1 + margin && y0 < o.y1 + margin && o.y0 < y1 + margin;
  }
  bool Contains(const Rect& o) const { return o.x0 >= x0 && o.x1 <= x1 && o.y0 >= y0 && o.y1 <= y1; }
  bool Contains(Vec2 p) const { return p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1; }
  Rect Inflated(double d) const { return {x0 - d, y0 - d, x1 + d, y1 + d}; }
};

// Whether the segment [a, b] meets the rectangle (closed).
bool SegmentMeetsRect(Vec2 a, Vec2 b, const Rect& r);
// The point of r nearest to p.
Vec2 NearestPoint(const Rect& r, Vec2 p);

// page_from_world: p_page = (offset.x + scale * x_world, offset.y - scale * y_world). The page's y
// axis points down, the world's up.
class Transform {
 public:
  Transform() = default;
  Transform(double scale_px_per_mm, Vec2 offset_px) : scale_(scale_px_per_mm), offset_(offset_px) {}
  // The largest scale at which `world` fits inside `page`, centred in it. A degenerate world box
  // (zero width or height) is widened to 1 mm.
  static Transform Fit(const geometry::BBox& world, const Rect& page);

  Vec2 PageFromWorld(Vec2 p_world) const { return {offset_.x + scale_ * p_world.x, offset_.y - scale_ * p_world.y}; }
  Vec2 WorldFromPage(Vec2 p_page) const { return {(p_page.x - offset_.x) / scale_, (offset_.y - p_page.y) / scale_}; }
  std::vector<Vec2> PageFromWorld(const std::vector<Vec2>& ring_world) const;
  Rect PageFromWorld(const geometry::BBox& world) const;
  double scale() const { return scale_; }  // px per mm
  Vec2 offset() const { return offset_; }

 private:
  double scale_ = 1;
  Vec2 offset_;
};

// Presentation attributes. Empty strings and negative numbers are left out of the element.
struct Style {
  std::string fill = "none";
  std::string stroke = "none";
  double stroke_width = -1;  // px
  double opacity = -1;       // whole element
  double fill_opacity = -1;
  std::string dash;       // stroke-dasharray, e.g. "4 2"
  std::string fill_rule;  // "evenodd" for paths with holes
  std::string line_cap;   // "round", "butt", ...
  std::string css_class;  // class attribute (tests and style sheets find elements by it)
  std::string tooltip;    // a <title> child: what a browser shows when hovering the element
};

struct TextStyle {
  double size_px = 12;
  std::string fill = "#000";
  std::string anchor = "start";  // text-anchor: start, middle, end
  bool bold = false;
  bool monospace = false;  // labels: their width is then predictable (see TextWidth)
  double halo_px = 0;      // a white outline under the glyphs, for text over drawings
  std::string css_class;
};

// Estimated width (px) of text set in the monospace font at size_px: 0.61 em per character
// (DejaVu Sans Mono, Liberation Mono and Courier are 0.60 em). UTF-8 continuation bytes do not
// count.
double TextWidth(const std::string& text, double size_px);
// Escapes &, <, >, " for XML text and attributes.
std::string XmlEscape(const std::string& text);
// A number for an attribute: 2 decimals, trailing zeros removed ("12.5", "3", "-0.25").
std::string Fmt(double value);

class SvgDocument {
 public:
  SvgDocument(double width_px, double height_px);

  double width() const { return width_; }
  double height() const { return height_; }
  // The page size may grow once the content is known.
  void SetSize(double width_px, double height_px) {
    width_ = width_px;
    height_ = height_px;
  }

  // <title> of the document (shown by viewers as the tooltip / window title).
  void SetTitle(const std::string& title) { title_ = title; }
  void Comment(const std::string& text);
  // Already formatted, well-formed XML appended as is (an element with animation children:
  // <animate>, <animateTransform>).
  void Raw(const std::string& xml) { body_ += xml + "\n"; }
  // <g> with a class (may be empty) and optional extra attributes already formatted
  // (e.g. `clip-path="url(#box)"`). Groups nest; str() closes any left open.
  void BeginGroup(const std::string& css_class, const std::string& extra_attributes = "");
  void EndGroup();
  // A clip path with id made of one rectangle, to be used as `clip-path="url(#id)"`.
  void ClipRect(const std::string& id, const Rect& r);

  void Rectangle(const Rect& r, const Style& style);
  void Line(Vec2 a, Vec2 b, const Style& style);
  void Polyline(const std::vector<Vec2>& points, const Style& style);
  void Polygon(const std::vector<Vec2>& points, const Style& style);
  // One path of closed rings (outer boundaries and holes; use fill_rule "evenodd").
  void Path(const std::vector<std::vector<Vec2>>& rings, const Style& style);
  void Circle(Vec2 center, double radius_px, const Style& style);
  // Text whose baseline starts (anchor "start") at p.
  void Text(Vec2 p, const std::string& text, const TextStyle& style);

  // The whole document, well-formed XML.
  std::string str() const;

 private:
  void Open(const std::string& element);
  double width_, height_;
  std::string title_;
  std::string body_;
  std::string defs_;
  int open_groups_ = 0;
};

// A legend: one line per entry, a swatch then its text; entries of kind kNote are text only.
struct LegendEntry {
  // kNote: text from the left edge; kBlank: text in the column of the swatches' texts (a
  // continuation line); kCode: see code.
  enum class Swatch { kFill, kLine, kMarker, kNote, kBlank, kCode } swatch = Swatch::kNote;
  Style style;  // the swatch's style (kMarker: a small circle)
  std::string text;
  std::string code;  // kCode: an example set in bold in a column of its own, then text
};
// Legend entries of the common kinds. stroke_width < 0: no outline.
LegendEntry LegendFill(const std::string& fill, const std::string& stroke, double fill_opacity, double stroke_width,
                       const std::string& text);
LegendEntry LegendLine(const std::string& stroke, double width, const std::string& dash, const std::string& text);
LegendEntry LegendNote(const std::string& text);

// Draws the legend with its top-left corner at top_left, inside a framed box `width` px wide;
// returns the box it used.
Rect DrawLegend(SvgDocument* doc, Vec2 top_left, double width, const std::string& heading,
                const std::vector<LegendEntry>& entries, double size_px = 12);
// Height and width the legend needs.
double LegendHeight(const std::vector<LegendEntry>& entries, double size_px = 12);
double LegendWidth(const std::vector<LegendEntry>& entries, const std::string& heading, double size_px = 12);

// A round length for a scale bar about target_mm long: 1, 2 or 5 times a power of ten.
double NiceLength(double target_mm);
// Draws a scale bar of a round length near target_px px, its left end at left_bottom (page px);
// returns the rectangle it covers.
Rect DrawScaleBar(SvgDocument* doc, const Transform& page_from_world, Vec2 left_bottom, double target_px,
                  double size_px = 11);

// The frame of a single-view page: its title (18 px bold) at the top-left margin, a scale bar under
// the view `area`, and the legend to the view's right.
void DrawPageFrame(SvgDocument* doc, const Transform& page_from_world, const Rect& area, double margin,
                   const std::string& title, double legend_width, const std::string& legend_heading,
                   const std::vector<LegendEntry>& legend);

// Estimated width (px) of text in the sans-serif font of titles (DejaVu Sans averages about 0.55
// em a character on our titles; bold a little more).
double SansWidth(const std::string& text, double size_px, bool bold = false);
// printf of one number, "-0" written "0".
std::string Printf(const char* format, double value);

// The size (px, x the width, y the height) of a view of `world` about width_px wide (at least
// min_width_px) and at most 1.1 times as tall as wide: a tall scene is drawn narrower instead.
Vec2 ViewSize(const geometry::BBox& world, double width_px, double min_width_px);

// A page with one view (render plan, render slice): a title block at the top (a heading, then
// lines 20 px apart), the view under it, the legend to the view's right, a scale bar under it.
struct ViewPage {
  double margin = 16;
  Rect area;                     // the view, page px
  double width = 0, height = 0;  // the page, px
  double legend_width = 0;
};
// The layout of such a page for a view of `world` about width_px wide (at least 200 px), for the
// heading (18 px bold), the lines (13 px) and the legend (entries at legend_px).
ViewPage LayoutViewPage(const geometry::BBox& world, double width_px, const std::string& heading,
                        const std::vector<std::string>& lines, const std::vector<LegendEntry>& legend,
                        double legend_px);
// The page's frame around the view, its title block (a "title" group; lines in line_fill) and the
// scale bar under the view.
void DrawViewPageFrame(SvgDocument* doc, const Transform& page_from_world, const ViewPage& page,
                       const std::string& heading, const std::vector<std::string>& lines,
                       const std::string& line_fill = "#000");

// Greedy label placement: labels are placed one at a time, each at the first of a few candidate
// positions around its anchor where its box stays inside the bounds and meets no placed label, no
// reserved rectangle and no reserved segment. The candidates (8 directions, 5 distances, sizes
// from size_px down to min_size_px) are tried in order of a cost growing with the distance, the
// angle from the preferred direction and the shrinking; a label that fits nowhere is skipped. A
// label placed away from its anchor gets a leader line (from the anchor to the nearest point of
// its box); leader lines cross no placed label and no other leader line, and later labels do not
// cover them. A leader crosses a reserved segment (but the one the anchor is on) only when no
// candidate avoids it.
struct PlacedLabel {
  std::string text;
  Vec2 anchor;    // page px
  Vec2 baseline;  // where the text starts (text-anchor start)
  Rect box;       // the text's box (with a small padding)
  double size_px = 0;
  bool leader = false;  // the box is away from the anchor: draw a leader line
};

class LabelPlacer {
 public:
  explicit LabelPlacer(const Rect& bounds) : bounds_(bounds) {}
  // Areas labels must not cover: a title, a legend, markers, anchors of other labels.
  void Reserve(const Rect& r) { reserved_.push_back(r); }
  // A drawn segment labels must not cover (by more than its half width).
  void ReserveSegment(Vec2 a, Vec2 b, double half_width_px) { segments_.push_back({a, b, half_width_px}); }

  // Places text near anchor. preferred: a direction to try first (zero: any); its length is
  // ignored. Returns nothing when the label had to be skipped.
  std::optional<PlacedLabel> Place(Vec2 anchor, const std::string& text, double size_px, double min_size_px,
                                   Vec2 preferred = {0, 0});
  const std::vector<PlacedLabel>& placed() const { return placed_; }
  int skipped() const { return skipped_; }

 private:
  bool Free(const Rect& box) const;
  bool LeaderFree(Vec2 anchor, Vec2 foot, bool cross_segments) const;
  struct Seg {
    Vec2 a, b;
    double half_width;
  };
  Rect bounds_;
  std::vector<Rect> reserved_;
  std::vector<Seg> segments_;
  std::vector<Seg> leaders_;  // of the placed labels
  std::vector<PlacedLabel> placed_;
  int skipped_ = 0;
};

// Draws a placed label: its leader line (if any) then its text with a white halo.
void DrawLabel(SvgDocument* doc, const PlacedLabel& label, const std::string& color,
               const std::string& css_class = "label");

}  // namespace fmp::render
