// Generalized Force Domains (DESIGN.md section 3; thesis 4.3.1 eq. 4.2): the set of generalized
// forces F = (f_x, f_y, tau / rho) a contact situation can produce, over every deviation, as a
// convex polyhedral cone given by generators, and the test whether two such cones meet.
//
// What a basic contact can do at an observed configuration c_o (ForceRange): its reaction
// direction in the plane is the contact normal turned by at most dtheta (type B: the static
// edge's direction, asin(2 eps_s / L); type A: the manipulated edge's, eps_phir + asin(2 eps_m /
// L)) and then by at most atan(mu_max) (friction); its point of application relative to the real
// reference point lies in a disk (type B: R(phi_o) a_i widened by eps_m + |a_i| eps_phir; type A:
// b_k - p_o widened by eps_s + eps_pr).
//
// The domain is an OUTER bound, never exact: the union of those cones over the deviations is
// contained in the cone generated, for each direction u at the ends of <= 80 degree pieces of
// the direction range, by (u, (r0 x u) / rho +- s / rho). A situation of two contacts produces the
// sum of its contacts' reactions: the cone of the union of their generators. Sensing errors
// (|e_f| <= eps_f on each force component, |e_tau| <= eps_tau) are added at the desired force: the
// generators are scaled to |g| = f_d and each is replaced by the 8 corners of g + [-eps_f, eps_f]^2
// x [-eps_tau / rho, eps_tau / rho]; every sensed force of a contact pressed with |F| >= f_d then
// lies in the cone (docs/EVALUATION.md proves it).
#pragma once

#include <vector>

#include "uncertainty/bounds.h"
#include "uncertainty/contact_domain.h"

namespace fmp::uncertainty {

struct ForceRange {
  double theta0 = 0;   // direction of the nominal contact normal (the reaction on M), rad
  double dtheta = 0;   // how far the normal can turn, rad
  cspace::Vec2 r0;     // nominal contact point relative to the reference point, mm
  double r_slack = 0;  // radius of the disk of contact points about r0, mm
};

ForceRange ForceRangeOf(const ContactIndex& index, int contact, const Configuration& c_o);

struct ForceDomain {
  std::vector<Vec3> generators;  // the cone they generate; at least one
  bool under_command = false;    // reduced under a command (load_bound.h), not the whole G'_S
  bool impossible = false;       // under that command no world loads the situation: no generators
  // When under_command: the whole G'_S as well. Both are outer bounds, so the domain is their
  // intersection (the reduction's enclosures may stick out of the whole cone a little).
  std::vector<Vec3> whole;
};

// Whether a sensed force lies in a domain (in every cone it is given by).
bool DomainContains(const ForceDomain& d, const Vec3& x);
// Whether two domains may have a common point other than the origin: false when a cone of one and
// a cone of the other are disjoint (an outer answer: "meet" may be said of disjoint domains).
bool DomainsMeet(const ForceDomain& a, const ForceDomain& b, Vec3* witness = nullptr);

// The Generalized Force Domain G'_S of a situation (outer bound; sensing errors included).
ForceDomain GeneralizedForceDomain(const std::vector<ForceRange>& contacts, const Bounds& bounds);
// The sensing errors added to a cone of reactions: each generator scaled to f_d and replaced by the
// 8 corners of its noise box (GeneralizedForceDomain = SensedForceDomain(ReactionCone)).
ForceDomain SensedForceDomain(const ForceDomain& reactions, const Bounds& bounds);
// The angle of the pieces ReactionCone splits a contact's direction range into (at most 80
// degrees), and how many.
double ReactionPieceAngle(const ForceRange& f, const Bounds& bounds, int* pieces = nullptr);
// The cone of the contacts' reactions alone, without the sensing error (outer bound).
ForceDomain ReactionCone(const std::vector<ForceRange>& contacts, const Bounds& bounds);

// Whether cone(a) and cone(b) have a common point other than the origin (a cone that is not
// pointed meets everything): the linear feasibility problem  sum_i l_i a_i = sum_j m_j b_j,
// sum_i l_i = 1, l, m >= 0, by a phase-1 simplex. witness, if given, receives a common point.
bool ConesIntersect(const std::vector<Vec3>& a, const std::vector<Vec3>& b, Vec3* witness = nullptr);
// Whether x lies in cone(g) (x = 0 always does).
bool ConeContains(const std::vector<Vec3>& g, const Vec3& x);

}  // namespace fmp::uncertainty
