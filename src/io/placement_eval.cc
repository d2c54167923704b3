// The configuration oracle of placement-check (see placement_eval.h): exact overlap tests on the placed
// polygons, line parsing and output formatting.
#include "io/placement_eval.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "common/error.h"
#include "geometry/exact.h"

namespace fmp::io {

using geometry::Pose;
using geometry::Ring;

const char* PlacementClassName(PlacementClass c) {
  switch (c) {
    case PlacementClass::kFree:
      return "free";
    case PlacementClass::kTouching:
      return "touching";
    case PlacementClass::kPenetrating:
      return "penetrating";
    case PlacementClass::kOutside:
      return "outside";
  }
  return "?";
}

bool InsideWorkspace(const TaskModel& task, const Pose& world_from_object) {
  const Pose& p = world_from_object;
  if (!(p.x >= task.x_min && p.x <= task.x_max)) return false;
  if (!(p.y >= task.y_min && p.y <= task.y_max)) return false;
  if (task.full_circle) return std::isfinite(p.phi_rad);
  return p.phi_rad >= task.phi_min && p.phi_rad <= task.phi_max;
}

PlacementEvaluation EvaluatePlacement(const TaskModel& task, Pose world_from_object) {
  if (task.full_circle) world_from_object.phi_rad = std::remainder(world_from_object.phi_rad, 2 * M_PI);
  PlacementEvaluation out;
  const Ring placed = geometry::Place(world_from_object, task.manipulated.ring);
  const geometry::BBox placed_box = geometry::BoundingBox(placed);
  double distance = INFINITY;
  for (const PolygonModel& s : task.statics) {
    // Boxes strictly apart (compared on the same doubles Classify sees): no common point. This
    // only skips the exact test where its answer is certain.
    geometry::Overlap overlap = geometry::Overlap::kSeparate;
    if (placed_box.Overlaps(geometry::BoundingBox(s.ring))) overlap = geometry::Classify(placed, s.ring);
    switch (overlap) {
      case geometry::Overlap::kPenetrating:
        out.penetrating = true;
        out.overlap_area_mm2 += geometry::IntersectionArea(placed, s.ring);
        break;
      case geometry::Overlap::kTouching:
        out.touching = true;
        break;
      case geometry::Overlap::kSeparate:
        distance = std::fmin(distance, geometry::BoundaryDistance(placed, s.ring));
        break;
    }
  }
  out.distance_mm = (out.penetrating || out.touching) ? 0.0 : distance;
  if (!InsideWorkspace(task, world_from_object))
    out.config_class = PlacementClass::kOutside;
  else if (out.penetrating)
    out.config_class = PlacementClass::kPenetrating;
  else if (out.touching)
    out.config_class = PlacementClass::kTouching;
  else
    out.config_class = PlacementClass::kFree;
  return out;
}

namespace {

bool ParseNumber(const std::string& word, double* value) {
  char* end = nullptr;
  errno = 0;
  double v = std::strtod(word.c_str(), &end);
  if (word.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

std::string Quoted(std::string line) {
  constexpr size_t kMax = 120;
  if (line.size() > kMax) line = line.substr(0, kMax) + "...";
  return "'" + line + "'";
}

void AppendNumber(std::string* out, double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  *out += buf;
}

}  // namespace

std::string WorkspaceLine(const TaskModel& task) {
  std::string out;
  auto add = [&](const char* label, double v) {
    out += label;
    AppendNumber(&out, v);
  };
  add("x ", task.x_min);
  add(" ", task.x_max);
  add(" y ", task.y_min);
  add(" ", task.y_max);
  add(" phi ", task.phi_min);
  add(" ", task.phi_max);
  out += task.full_circle ? " full_circle 1" : " full_circle 0";
  add(" rho ", task.rho_mm_per_rad);
  out += '\n';
  return out;
}

std::string EvaluatePlacementLines(const TaskModel& task, std::istream& in, const std::string& input_name,
                                   PlacementCounts* counts) {
  std::string out;
  std::string line;
  long line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words_in(line);
    std::vector<std::string> words;
    for (std::string w; words_in >> w;) words.push_back(w);
    if (words.empty() || words[0][0] == '#') continue;
    double xyz[3];
    const size_t n = words.size();
    bool ok = n >= 3;
    for (size_t k = 0; ok && k < 3; ++k) ok = ParseNumber(words[n - 3 + k], &xyz[k]);
    if (!ok)
      throw Error(ExitCode::kDataError, input_name,
                  "line " + std::to_string(line_number) + ": expected three numbers x y phi, got " + Quoted(line));
    PlacementEvaluation e = EvaluatePlacement(task, Pose{xyz[0], xyz[1], xyz[2]});
    for (size_t k = 0; k + 3 < n; ++k) out += words[k] + " ";
    out += PlacementClassName(e.config_class);
    out += ' ';
    AppendNumber(&out, e.overlap_area_mm2);
    out += ' ';
    AppendNumber(&out, e.distance_mm);
    out += '\n';
    if (counts) {
      ++counts->per_class[static_cast<int>(e.config_class)];
      ++counts->total;
    }
  }
  if (in.bad()) throw Error(ExitCode::kIoError, input_name, "read failed");
  return out;
}

}  // namespace fmp::io
