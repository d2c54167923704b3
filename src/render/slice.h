// Pictures of a C-space decomposition at fixed orientations (`render slice`, `render slices`):
// what a user debugging a task looks at first. One panel shows, at orientation phi (DESIGN.md
// section 2, "The slice", "C-prisms", "C-items"):
//   - the workspace box (the reference point's x and y bounds), dashed;
//   - the static objects' outlines (world frame, from the task);
//   - the C-obstacle slice, filled: the workspace box minus the free slice (Model::FreeSliceAt);
//   - the C-prisms of the slab containing phi evaluated at phi (Sections::PrismAt): the
//     triangulation of the free slice, thin lines, each triangle lightly filled;
//   - the C-items at phi (Sections::ItemAt), thick segments coloured by contact type, each with
//     its contact label (ContactLabel), placed without collisions (LabelPlacer);
//   - the manipulated object at the task's initial and goal configurations when their phi equals
//     the panel's within 1e-9 rad, else only their reference points.
// A picture adds a title, a legend and a mm scale bar. Every prism is one <polygon
// class="prism">, every C-item one <line class="item">, so tests can count them.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "cspace.pb.h"
#include "cspace/query.h"
#include "render/svg.h"

namespace fmp::render {

// The short label of a contact, as drawn beside its C-items and explained in the legend. Indices
// are the task's own (vertex lists as written; edge k starts at vertex k):
//   "B m2/s0e5"  type B: vertex 2 of the manipulated object on edge 5 of static object 0
//   "A s0v3/m1"  type A: vertex 3 of static object 0 on edge 1 of the manipulated object
//   "x=min", "x=max", "y=min", "y=max"  a workspace bound (no contact)
std::string ContactLabel(const fmp::v1::Contact& contact);

// The slab a picture at phi shows.
struct SlabAt {
  int slab = -1;
  double phi_rad = 0;        // phi, wrapped into [-pi, pi) for a full-circle range
  bool on_boundary = false;  // phi is on the boundary of slab - 1 and slab (within 1e-9 rad)
};
// The slab whose range holds phi; on a boundary between two slabs (or in a gap thinner than the
// decomposition's tolerance), the slab after it; at the end of the range, the last slab.
// Throws fmp::Error kDataError (file: path) when phi is outside the decomposition's range, or the
// decomposition has no slab.
SlabAt FindSlab(const fmp::v1::CSpace& cspace, double phi_rad, const std::string& path);

// Degrees for titles and messages: %.6g, "-0" written "0".
std::string FormatDeg(double phi_rad);

struct SliceOptions {
  double phi_rad = 0;
  double width_px = 900;  // width of the drawing (the legend comes beside it)
  bool ids = false;       // also label prisms with their ids and the static vertices with indices
  // The world region drawn (mm); default: the workspace box, M at the initial and goal
  // configurations and the static objects near them.
  bool has_view = false;
  geometry::BBox view;
  // For pictures drawn over a slice (`render graph`): overlay draws after the panel (with the
  // panel's page transform and area, and the slab shown); title replaces the first title line;
  // extra_line is a fourth title line; extra_legend is appended to the legend.
  std::function<void(SvgDocument*, const Transform&, const Rect&, const SlabAt&)> overlay;
  std::string title;
  std::string extra_line;
  std::vector<LegendEntry> extra_legend;
};

// The world region a picture of the task shows by default: the workspace box, M at the initial
// and goal configurations and the static objects near them, with a 4 % margin.
geometry::BBox TaskViewBox(const io::TaskModel& task);

// The ground of a picture of the task: the workspace box (<rect class="workspace">, dashed) and
// the static objects (<polygon class="static">, with their names as tooltips), mapped by t; the
// static objects in a group of class statics_group when it is not empty.
void DrawTaskGround(SvgDocument* doc, const Transform& t, const io::TaskModel& task,
                    const std::string& statics_group = "");
// The static objects alone, filled, as DrawTaskGround draws them.
void DrawStatics(SvgDocument* doc, const Transform& t, const io::TaskModel& task);

// What was drawn, for --verbose and tests.
struct SliceSummary {
  int slab = -1;
  int prisms = 0;
  int items = 0;
  int labels = 0;          // item labels placed
  int labels_skipped = 0;  // item labels left out for lack of room
};

// `render slice`: one slice at options.phi_rad, as an SVG document. index rebuilds the model from
// the artefact read from path (named in errors).
std::string RenderSlice(const cspace::CSpaceIndex& index, const std::string& path, const SliceOptions& options,
                        SliceSummary* summary = nullptr);

struct SlicesOptions {
  int count = 6;  // panels
  double panel_width_px = 480;
  bool ids = false;
  bool has_view = false;  // as in SliceOptions
  geometry::BBox view;
};

// The orientations `render slices` shows, increasing: the goal's orientation, and the
// mid-orientations of count - 1 slabs chosen evenly over the range (the slab holding each of
// count - 1 evenly spaced orientations, or the nearest slab not yet shown). Fewer when the
// decomposition has fewer slabs.
std::vector<double> SliceOrientations(const fmp::v1::CSpace& cspace, double goal_phi_rad, int count,
                                      const std::string& path);

// `render slices`: a grid of slice panels, each with its own small title, one shared legend.
std::string RenderSlices(const cspace::CSpaceIndex& index, const std::string& path, const SlicesOptions& options,
                         std::vector<SliceSummary>* summaries = nullptr);

}  // namespace fmp::render
