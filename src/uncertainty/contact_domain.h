// Contact identification under uncertainty (DESIGN.md section 3, the reconstruction of thesis
// chapter 3; thesis 4.3.1): the Contact Configuration Domain (CCD) of every basic contact and of
// every two-contact situation, Contact-Identification(c_o, C_S) and Compatible-Configuration(c).
//
// Outer bounds (a compatible contact may in truth be impossible; an impossible one is never
// missed), each a disk-capsule test in the reference point's plane at the observed orientation:
//  - one basic contact: the observed reference point lies within
//    R = d_s + d_m + eps_pr + lever * eps_phir of the contact's segment at phi_o (d_s, d_m: the
//    largest move of the touching static and manipulated features under the declaration,
//    io::PartDeviation::VertexMm; lever: the largest distance from the reference point to the
//    manipulated feature; the sweep of a rotation by eps_phir moves it at most that far), and the
//    contact is applicable at phi_o with its edge directions widened by eps_phir and each edge's
//    turn (io::PartDeviation::EdgeTurnRad);
//  - two basic contacts: the deviations both share are one (the disk of radius eps_pr about p_o,
//    plus M's rigid translation under placement, plus the static object's when both touch the
//    same one, plus the whole move of a vertex both touch with, meets both capsules of radius R
//    less that shared part). Rotations are bounded per contact (their lever terms), which is where
//    the bound is outer.
// Basic contacts are indexed by their static features in a uniform grid over the reference point's
// plane: a query tests only the contacts of the features within reach (the uncertainty radius plus
// the size of the manipulated object) of the observed reference point.
#pragma once

#include <string>
#include <vector>

#include "cspace/model.h"
#include "uncertainty/bounds.h"

namespace fmp::uncertainty {

struct Configuration {
  double x = 0, y = 0, phi = 0;  // mm, mm, rad
};

// A basic contact of the model, with what the uncertainty tests need.
struct BasicContact {
  int id = -1;          // index into cspace::Model::contacts()
  bool type_a = false;  // static vertex on manipulated edge (else type B)
  int static_object = -1;
  int static_feature = -1;       // simplified index: vertex (A) or edge (B)
  int manipulated_feature = -1;  // simplified index: edge (A) or vertex (B)
  double lever_mm = 0;           // largest distance from the reference point to the manipulated feature
  // The largest move of the touching features in a world of the declaration (io::PartDeviation):
  // the static vertex or edge (its end vertices), the manipulated vertex or edge, mm.
  double static_move_mm = 0, manipulated_move_mm = 0;
  double static_edge_len = 0, manipulated_edge_len = 0;  // type B / type A, mm
  // Applicability: the directions (object frame for manipulated, world for static) of the two
  // edges at the touching vertex, which must stay outside the touched edge.
  cspace::Vec2 vertex_edge_dir[2];
  double vertex_edge_len[2] = {0, 0};
  std::string label;  // "B m2/s0e5" / "A s0v3/m1" (the task's indices)
};

// A contact situation: one or two basic contacts (indices into ContactIndex::contacts()), sorted.
struct Situation {
  std::vector<int> contacts;
  bool operator==(const Situation& o) const { return contacts == o.contacts; }
  bool operator<(const Situation& o) const { return contacts < o.contacts; }
};

class ContactIndex {
 public:
  ContactIndex(const cspace::Model& model, const Bounds& bounds);

  const cspace::Model& model() const { return model_; }
  const Bounds& bounds() const { return bounds_; }
  const std::vector<BasicContact>& contacts() const { return contacts_; }
  const cspace::ContactDef& Def(int contact) const { return model_.contacts()[contacts_[contact].id]; }

  // R of the contact (above): no world touches it from an observed reference point further from
  // its segment, mm.
  double Radius(int contact) const { return radius_[contact]; }
  // The contact's segment of reference points at phi (cspace::ContactDef::Segment) and the
  // distance of p to it, mm.
  double Distance(int contact, const Configuration& c) const;
  // The nominal contact configuration nearest to c at c's orientation (c_A of
  // Compliant-Configuration, thesis 4.3.1).
  Configuration NearestContactConfiguration(int contact, const Configuration& c) const;

  // Contact-Identification(c_o, C_S), thesis 4.3.1 / chapter 3: whether situation S can occur at
  // the observed configuration for some deviations (outer bound, see above).
  bool ContactIdentification(const Configuration& c_o, const Situation& s) const;

  // Compatible-Configuration(c), thesis 4.3.1: every situation of one or two basic contacts
  // compatible with c, singles first then pairs, each sorted. `nominal` (contact-space arcs): the
  // situation c nominally is in, and every situation within it, left out (thesis: "without taking
  // into account the contact situations where c is involved").
  std::vector<Situation> CompatibleConfiguration(const Configuration& c, const std::vector<int>& nominal = {}) const;

  // The basic contacts compatible with c alone (the singles of CompatibleConfiguration).
  std::vector<int> CompatibleContacts(const Configuration& c) const;

  // Situations of three basic contacts compatible with c, from its compatible pairs (every pair of
  // a triple must be compatible): one robot deviation for all three, every vertex deviation
  // independent (an outer bound of a shared one). Beyond the thesis' one or two contacts: the
  // evaluation adds them where they could change a COMPLIANT or GUARDED verdict
  // (docs/EVALUATION.md).
  std::vector<Situation> CompatibleTriples(const Configuration& c, const std::vector<Situation>& pairs) const;

 private:
  struct Feature {
    cspace::Vec2 a, b;          // the static vertex (a = b) or edge, world
    std::vector<int> contacts;  // its basic contacts
    double reach = 0;           // no contact of it is compatible with a reference point further away, mm
  };
  bool Applicable(int contact, double cs, double sn) const;
  void SegmentAt(int contact, double cs, double sn, cspace::Vec2* p0, cspace::Vec2* p1) const;
  bool Compatible(int contact, const Configuration& c, double cs, double sn) const;
  bool PairIdentification(const Configuration& c, int i, int j) const;
  void BuildGrid();

  const cspace::Model& model_;
  Bounds bounds_;
  std::vector<BasicContact> contacts_;
  // The deviations both contacts of a pair (or all of a triple) share, mm (see above).
  double SharedMove(const std::vector<int>& contacts) const;
  // Placement, two contacts on one static object: the pair test on M's pose relative to that object
  // (its shape kept), the relative rotation sampled. An outer bound like the other; a pair must
  // pass both.
  bool PairAboutPivot(const Configuration& c, int i, int j) const;
  std::vector<cspace::Vec2> static_centre_;  // vertex centroids of the task's rings
  cspace::Vec2 manipulated_centre_;
  std::vector<double> radius_;  // R of each contact (the larger of its ends' below), mm
  // R at the two ends of the contact's segment (SegmentAt's p0 and p1): under the placement model a
  // feature's move grows with its distance from the part's centre of rotation, so a long face moves
  // little near that centre. Along the segment R is at most the ends' linear interpolation (the
  // distance to a point is convex along a segment), the bound Compatible uses.
  std::vector<std::pair<double, double>> radius_ends_;
  std::vector<Feature> features_;
  // Grid over the reference point's plane: cell -> the features whose reach meets it.
  double cell_mm_ = 1, x0_ = 0, y0_ = 0, max_radius_ = 0, object_radius_ = 0;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<int>> cells_;
};

// Whether a disk and capsules (segments [a, b] widened by r; a disk is a = b) have a common point,
// within slack mm: candidate points (extreme points, boundary intersections, the corners of the
// capsules' straight sides) are tested for membership in all. Exact up to the slack for the
// generic and the collinear cases (docs/EVALUATION.md).
struct Capsule {
  cspace::Vec2 a, b;
  double r = 0;
};
bool CapsulesMeet(const std::vector<Capsule>& sets, double slack_mm);

}  // namespace fmp::uncertainty
