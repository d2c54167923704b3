// Structural validation of artefacts on read: what every stage may trust once ReadArtefact has
// returned. One validator per kind, next to its schema (validate_cspace.cc, validate_graph.cc,
// validate_plan.cc, validate_commands.cc, validate_trace.cc), and the checks common to every message (this file's .cc):
//   - every double finite, every enum value one the schema names, no unknown field;
//   - every index in range, every count consistent, slabs ordered and non-overlapping.
// A violation is refused with kDataError naming the first one, e.g.
//   `cspace.pb: prism 17: cedges has 2 entries, expected 3`.
// The digest check (io/artefact.cc) catches damage; these catch what a digest cannot: a
// hand-edited artefact resealed with `fmp-pb reseal`, or a bug in a writer.
#pragma once

#include <google/protobuf/message.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "commands.pb.h"
#include "cspace.pb.h"
#include "graph.pb.h"
#include "header.pb.h"
#include "plan.pb.h"
#include "trace.pb.h"

namespace fmp::io {

// Every double and float finite (and with max_magnitude, |v| <= max_magnitude), every enum value
// known to the schema, no unknown field (one rule for binary, text and JSON). kDataError: "field
// 'slabs[3].phi_end' is nan; numbers must be finite".
void CheckFields(const google::protobuf::Message& msg, const std::string& path, double max_magnitude = INFINITY);

// No number of an artefact (other than a task, whose every value has its own range, io/task.h
// and io/task_ranges.h) exceeds this magnitude: coordinates stay within 1e5 mm, rho within 1e6
// mm/rad, costs, times and forces far below; the product of two such numbers is finite.
constexpr double kMaxArtefactMagnitude = 1e15;
// The bound of CheckFields for an artefact of `kind`: kMaxArtefactMagnitude, none for a task.
inline double MaxMagnitudeOf(fmp::v1::ArtefactKind kind) {
  return kind == fmp::v1::ARTEFACT_KIND_TASK ? INFINITY : kMaxArtefactMagnitude;
}
// A cell point's coordinates (alpha, beta) lie in [0, 1], alpha + beta <= 1 in a prism, to this
// slack (dimensionless): the rounding of a point computed on a side of its cell.
constexpr double kCellPointSlack = 1e-6;
// A cell point's phi lies in its cell's slab to this slack, rad (the slabs' ends are the critical
// orientations, written and read back exactly; the slack is for a point computed at one).
constexpr double kCellPhiSlackRad = 1e-9;
// A configuration an artefact records has |x|, |y| <= kMaxCoordinateMm (io/task.h) and |phi| at
// most this (rad): the task's phi range (within a full turn of 0) turned by its frame (a half turn
// at most), with room.
constexpr double kMaxConfigurationPhiRad = 4 * M_PI;

// The first non-finite number of msg as "slabs[3].phi_end = nan", or "" when all are finite.
// Writers assert it is "" (io::Serialize): writing a non-finite number is an internal error.
std::string FirstNonFinite(const google::protobuf::Message& msg);

// The validator of each kind (indices, counts, order). path is for messages.
void ValidateCSpace(const fmp::v1::CSpace& cspace, const std::string& path);
void ValidateGraph(const fmp::v1::Graph& graph, const std::string& path);
void ValidatePlan(const fmp::v1::Plan& plan, const std::string& path);
void ValidateCommands(const fmp::v1::Commands& commands, const std::string& path);
void ValidateTrace(const fmp::v1::Trace& trace, const std::string& path);

// The arcs of a subgraph (graph.proto): the written ones and those its cells' nodes imply.
int64_t GraphArcCount(const fmp::v1::SubGraph& g);

// Cross-artefact checks a single file cannot make.
// The graph's cells and C-edges exist in the cspace it was built from.
void ValidateGraphFor(const fmp::v1::Graph& graph, const std::string& graph_path, const fmp::v1::CSpace& cspace);
// (The contacts and C-edges of a plan and of commands against the contact model of their task:
// planning/references.h; of a cspace: cspace::CSpaceIndex.)
// The plan's record of its cspace's sizes is the cspace's, and every arc's C-edges are those of its
// cell there (a reader that has the cspace the plan was made from: cmd-gen --cspace, motion-eval
// CSPACE PLAN).
void ValidatePlanFor(const fmp::v1::Plan& plan, const std::string& plan_path, const fmp::v1::CSpace& cspace);

// Whether the binary serialization of a message of `type` passes CheckFields once parsed: every
// field known to the schema with its wire type, every double and float finite and within
// max_magnitude, every enum value named. A scan of the bytes, linear in them (no reflection,
// nothing copied). False also where CheckFields would pass (a singular field given twice, a
// malformed message): the parsed message's CheckFields decides then.
bool BinaryFieldsOk(const google::protobuf::Descriptor* type, const char* data, size_t size,
                    double max_magnitude = INFINITY);

// CheckFields (unless fields_checked: BinaryFieldsOk held for the bytes msg was parsed from), then
// the validator of the kind (none for a task: io::ValidateTask checks it). Called by ReadArtefact
// on every artefact it returns.
void ValidateArtefact(fmp::v1::ArtefactKind kind, const google::protobuf::Message& msg, const std::string& path,
                      bool fields_checked = false);

namespace internal {
// Where a check is, spelled only when it fails: `what index` ("prism 17"), or `what` alone for
// index -1. Validators walking millions of cells pass this instead of a string they would build
// for every cell.
struct Where {
  const char* what = "";
  long index = -1;
  std::string str() const { return index < 0 ? std::string(what) : std::string(what) + " " + std::to_string(index); }
};
// Throws kDataError at path: "<where>: <what>" (where empty: just what).
[[noreturn]] void Violation(const std::string& path, const std::string& where, const std::string& what);
// Checks 0 <= index < size (or index == -1 when allow_none), naming the field.
void CheckIndex(const std::string& path, const std::string& where, const std::string& field, long index, int size,
                const std::string& of, bool allow_none = false);
// Checks that a repeated field has exactly `expected` entries.
void CheckCount(const std::string& path, const std::string& where, const std::string& field, int count, int expected);
// Checks a cell point's alpha and beta in [0, 1] (alpha + beta <= 1 when prism), to kCellPointSlack.
void CheckCellPoint(const std::string& path, const std::string& where, const std::string& field,
                    const fmp::v1::CellPoint& p, bool prism);
// Checks |x|, |y| <= kMaxCoordinateMm and |phi_rad| <= kMaxConfigurationPhiRad.
void CheckConfiguration(const std::string& path, const std::string& where, const std::string& field,
                        const fmp::v1::Configuration& c);
// An arc's recorded ends (a plan arc's, a motion's): its cell points (in a prism when prism) and
// its configurations.
void CheckArcEnds(const std::string& path, const std::string& where, bool prism, const fmp::v1::CellPoint& from_at,
                  const fmp::v1::CellPoint& to_at, const fmp::v1::Configuration& from,
                  const fmp::v1::Configuration& to);
// Every C-edge of an arc with a kind and two non-negative contacts ("<where>: cedges[k]: ...").
void CheckCEdgeFields(const std::string& path, const std::string& where,
                      const google::protobuf::RepeatedPtrField<fmp::v1::CEdge>& cedges);
// Checks value >= 0, naming the field.
void CheckNonNegative(const std::string& path, const std::string& where, const std::string& field, double value);
// The same at a lazily spelled place: nothing is built unless the check fails.
[[noreturn]] inline void Violation(const std::string& path, const Where& where, const std::string& what) {
  Violation(path, where.str(), what);
}
inline void CheckIndex(const std::string& path, const Where& where, const char* field, long index, int size,
                       const char* of, bool allow_none = false) {
  if ((allow_none && index == -1) || (index >= 0 && index < size)) return;
  CheckIndex(path, where.str(), field, index, size, of, allow_none);
}
inline void CheckCount(const std::string& path, const Where& where, const char* field, int count, int expected) {
  if (count != expected) CheckCount(path, where.str(), field, count, expected);
}
}  // namespace internal

}  // namespace fmp::io
