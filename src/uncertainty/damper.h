// Motion under the generalized damper with Coulomb friction (thesis eq. 4.1; DESIGN.md section
// 3), quasi-static, for one or two contacts: v_o = v_c + A R with A = B^-1 diagonal in
// q = (x, y, rho phi), R the sum of the contacts' reactions on M. Each contact, with generalized
// normal N and tangent T (uncertainty/friction_cone.h), either leaves (no reaction, N . v >= 0),
// slides (N . v = 0, R = l (N - s mu T) with s the sign of the slip T . v, l >= 0) or sticks
// (N . v = 0, T . v = 0, R = l_n N + l_t T with |l_t| <= mu l_n): with one contact sticking is
// pivoting about the contact point; with two, any sticking contact stops the object (jam,
// v = 0, the reaction -B v_c in the sum of the friction cones). SolveDamper enumerates the modes
// (the small complementarity problem) and returns every consistent one: more than one is
// ambiguity.
#pragma once

#include <string>
#include <vector>

#include "uncertainty/friction_cone.h"

namespace fmp::uncertainty {

struct DamperContact {
  Vec3 N, T;  // generalized normal and tangent of the contact (ContactFrame)
  double mu = 0;
};

enum class ContactMode { kLeave, kSlidePositive, kSlideNegative, kStick };
std::string ContactModeName(ContactMode m);  // "leave", "slide+", "slide-", "stick"

struct DamperSolution {
  std::vector<ContactMode> modes;  // one per contact
  std::vector<Vec3> reactions;     // R_i on M, one per contact
  Vec3 velocity = {0, 0, 0};       // v_o, q-coordinates
  bool jam = false;                // two contacts, v_o = 0
  // "leave", "slide+", "stick (pivot)", "slide along the C-edge", "break: leave 1, slide- 2",
  // "jam".
  std::string Describe() const;
};

// A = diag(accommodation). One or two contacts; v_c nonzero. accommodation[2] == 0: the orientation
// held stiffly (the rotation is commanded, only the translation complies).
std::vector<DamperSolution> SolveDamper(const std::vector<DamperContact>& contacts, const Vec3& v_c,
                                        const Vec3& accommodation);

// The reaction that holds M still under v_c: v_o = v_c + A R = 0, R = -B v_c; with the orientation
// held its torque is 0 (the robot supplies whatever torque it takes).
Vec3 StopReaction(const Vec3& v_c, const Vec3& accommodation);
// Whether reactions of the cone `reactions` can hold M still under v_c (StopReaction in the cone;
// with the orientation held, in the cone's translational part).
bool MayStop(const std::vector<Vec3>& reactions, const Vec3& v_c, const Vec3& accommodation);

// Two contacts' translational normals whose cross product is at most this (unit vectors) are
// parallel: an edge flush on a face, or its vertices within rounding of it.
constexpr double kParallelNormals = 1e-9;

double Dot3(const Vec3& a, const Vec3& b);

}  // namespace fmp::uncertainty
