// The contact model of a task, the input of the C-space construction (DESIGN.md section 2):
// simplified polygons (collinear vertices removed), their convex pieces, every basic contact of
// type A (static vertex on manipulated edge) and B (manipulated vertex on static edge) and the
// four workspace bounds, each as a face equation N(phi) . p = h(phi), and the labelled convex
// Minkowski sums whose union is the C-obstacle slice at any phi.
#pragma once

#include <array>
#include <functional>
#include <map>
#include <tuple>
#include <vector>

#include "cspace.pb.h"
#include "geometry/convex_partition.h"
#include "geometry/free_slice.h"
#include "geometry/types.h"
#include "io/task.h"

namespace fmp::cspace {

using geometry::Vec2;

// a * cos(phi) + b * sin(phi) + k.
struct Trig {
  double c = 0, s = 0, k = 0;
  double At(double phi) const { return At(std::cos(phi), std::sin(phi)); }
  double Derivative(double phi) const { return Derivative(std::cos(phi), std::sin(phi)); }
  // The same from cos(phi) and sin(phi), evaluated once for every term at one orientation.
  double At(double cos_phi, double sin_phi) const { return c * cos_phi + s * sin_phi + k; }
  double Derivative(double cos_phi, double sin_phi) const { return -c * sin_phi + s * cos_phi; }
};

// One contact face: nx(phi) * x + ny(phi) * y = h(phi).
struct Face {
  Trig nx, ny, h;
};

// The task-local frame: world point w is local point (w - centre) / size, centre the
// centre of the workspace and size half its larger side rounded up to a power of two (mm, so
// that the scaling is exact). The manipulated part's own frame is
// scaled by 1 / size (not moved). Every decision of the construction (triple-contact roots, their
// snap and validity, the slices and the structure, triangle signs) is taken in this frame with
// dimensionless tolerances, so that moving or scaling a task changes nothing but the output's
// coordinates, which stay in the world frame.
struct Frame {
  Vec2 centre{0, 0};
  double size = 1;  // mm
  Vec2 ToLocal(Vec2 w) const { return (1 / size) * (w - centre); }
  Vec2 ToWorld(Vec2 l) const { return centre + size * l; }
  Vec2 ToLocalPart(Vec2 a) const { return (1 / size) * a; }  // a point of the manipulated part
};

// The geometry of one basic contact in one frame. Type B: a0 the manipulated vertex (object
// frame), [b0, b1] the static edge (world). Type A: b0 the static vertex, [a0, a1] the
// manipulated edge. Bound: [b0, b1] the box side.
struct ContactGeometry {
  fmp::v1::Contact::Type type = fmp::v1::Contact::TYPE_UNSPECIFIED;
  Vec2 a0, a1, b0, b1;
  Face face;
  // The contact's segment on its face at phi: the reference points p at which the touching
  // features meet within their extents.
  void Segment(double phi, Vec2* p0, Vec2* p1) const;
};

struct ContactDef : ContactGeometry {  // the world frame (as written to the artefact)
  fmp::v1::Contact proto;              // type and original indices (as written to the artefact)
  ContactGeometry local;               // the same contact in the task-local frame (Frame)
};

struct SimplePolygon {
  geometry::Ring ring;        // counter-clockwise, no collinear vertices
  std::vector<int> original;  // original[i]: index of ring[i] in the task's polygon
  std::vector<geometry::ConvexPiece> pieces;
  std::vector<bool> convex_vertex;
};

class Model {
 public:
  explicit Model(const io::TaskModel& task);

  const io::TaskModel& task() const { return *task_; }
  const std::vector<SimplePolygon>& statics() const { return statics_; }
  const SimplePolygon& manipulated() const { return manipulated_; }
  const std::vector<ContactDef>& contacts() const { return contacts_; }
  const geometry::Box& box() const { return box_; }
  const Frame& frame() const { return frame_; }
  const geometry::Box& local_box() const { return local_box_; }
  int bound_contact(int side) const { return bound_[side]; }  // 0 xmin, 1 xmax, 2 ymin, 3 ymax
  bool full_circle() const { return task_->full_circle; }
  double phi_min() const { return task_->phi_min; }
  double phi_max() const { return task_->phi_max; }

  // Contact ids: kNoContact if the pair does not form a contact (a diagonal of a piece).
  static constexpr int kNoContact = geometry::kInternalLabel;
  int ContactA(int object, int static_vertex, int manipulated_edge) const;
  int ContactB(int object, int static_edge, int manipulated_vertex) const;

  // The C-obstacle slice at phi as labelled convex polygons: one convex Minkowski sum
  // P + (-R(phi) Q) per pair of a static piece P and a manipulated piece Q, each edge labelled
  // with its contact (kNoContact for edges from diagonals).
  std::vector<geometry::LabelledPolygon> ObstaclePieces(double phi) const;

  // Whether p lies deeper than `depth` (mm) inside one of the ObstaclePieces at phi (pieces
  // whose bounding box cannot hold p are not built).
  bool DeepInsideObstacle(double phi, Vec2 p, double depth) const;

  // The labelled free slice at phi (workspace box minus the union of ObstaclePieces).
  geometry::FreeSlice FreeSliceAt(double phi) const;
  // The same slice computed in the task-local frame (its vertices are local points): the slice
  // on which cspace-build takes its decisions.
  // With exact_rotation, the slice of the input under a true rotation, by 2 atan(t) with t the
  // double nearest tan(phi / 2) (within 1e-16 rad of phi), exact (geometry::ComputeFreeSlice's
  // rational_t), instead of the exact slice of the vertices rotated in double.
  geometry::FreeSlice LocalFreeSliceAt(double phi, bool exact_rotation = false) const;

  // Structure of a slice as text: one line per loop of contact ids, canonical (rotated to the
  // smallest first label, loops sorted), for comparing slices.
  // With `without`: those contacts' labels left out (a loop left empty is dropped).
  static std::vector<std::string> Structure(const geometry::FreeSlice& slice,
                                            const std::vector<int>* without = nullptr);

  // A convex piece's vertices in one frame, with its box, lowest vertex and edge angles (the
  // Minkowski sums merge the edges of two pieces by angle from their lowest vertices).
  struct PlacedPiece {
    std::vector<Vec2> v;
    geometry::BBox box;
    int lowest = 0;
    std::vector<double> angles;
  };

 private:
  // Builds the Minkowski sums whose bounding box `wanted` accepts and hands each to `emit`, which
  // returns false to stop.
  // `local`: from the task-local rings.
  // `inputs`: also each sum vertex's static and (unturned) manipulated point.
  void ForEachPiece(double phi, bool local, const std::function<bool(const geometry::BBox&)>& wanted,
                    const std::function<bool(geometry::LabelledPolygon&&)>& emit, bool inputs = false) const;

  const io::TaskModel* task_;
  std::vector<SimplePolygon> statics_;
  SimplePolygon manipulated_;
  std::vector<geometry::Ring> local_statics_;  // statics_[o].ring in the task-local frame
  geometry::Ring local_manipulated_;
  std::vector<std::vector<PlacedPiece>> placed_world_, placed_local_;  // [object][piece]
  Frame frame_;
  geometry::Box local_box_;
  std::vector<ContactDef> contacts_;
  std::map<std::tuple<int, int, int>, int> a_index_, b_index_;
  geometry::Box box_;
  std::array<int, 4> bound_{};
};

}  // namespace fmp::cspace
