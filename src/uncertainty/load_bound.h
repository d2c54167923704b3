// What a situation can sense under a given command (docs/EVALUATION.md, "Force domains under the
// command"). The Generalized Force Domain G'_S (force_domain.h) is the cone of every reaction the
// situation can produce whatever the command, so two situations that share a basic contact always
// meet there. Under the commanded velocity v_t the reaction is not free: every loaded contact i is
// held, N_i . v_o = 0 for the constrained motion v_o = v_t + A R (thesis eq. 4.1), and
// R = sum_i l_i W_i with W_i = N_i + f_i T_i, l_i > 0:
//  - one contact: f = -s mu when it slides with sense s for every deviation (mu in [mu_min,
//    mu_max]); when it sticks for every deviation (pivots), T . v_o = 0 too and (l_n, l_t) solve
//    the 2 x 2 system; otherwise nothing is known beyond G'_S;
//  - two contacts: any f_i in [-mu_max, mu_max] (sliding either way, sticking, the jam: every
//    mode) and (l_j, l_k) solve  sum_i l_i N_a . A W_i = -N_a . v_t  (a = j, k), by Cramer's rule
//    without the determinant (it only scales R): R is along +-(q_j W_j + q_k W_k), q = adj(M) b,
//    with q_j, q_k of one sign (both loads positive);
//  - three contacts whose generalized normals are independent in every world: v_o = 0, R = -B v_t.
// Each is enclosed by interval arithmetic over the deviation box (the normal's turn, the contact
// point's disk, f), split in halves; the corners of the enclosures of R generate a cone that holds
// every reaction of every world of the bounds (an OUTER bound), reduced to its extreme rays (a
// convex hull in a central projection). Where an enclosure cannot exclude the origin the domain is
// the whole G'_S; where no world loads the situation under v_t it has no generators (impossible).
#pragma once

#include <vector>

#include "uncertainty/bounds.h"
#include "uncertainty/force_domain.h"

namespace fmp::uncertainty {

// Whether three held contacts leave the object no motion in any world (their generalized normals
// independent over every deviation): then v_o = 0 and the reaction is R = -B v_t.
bool ThreeHeldStop(const std::vector<ForceRange>& contacts, const Bounds& bounds);

// The reactions a situation can produce under v_t (outer bound, no sensing error): as above, else
// ReactionCone. `refined` says whether it is reduced.
ForceDomain ReactionConeUnder(const std::vector<ForceRange>& contacts, const Vec3& v_t, const Bounds& bounds,
                              bool* refined = nullptr);
// G'_S under v_t: ReactionConeUnder widened by the sensing errors as GeneralizedForceDomain does.
ForceDomain GeneralizedForceDomainUnder(const std::vector<ForceRange>& contacts, const Vec3& v_t, const Bounds& bounds);

// The extreme rays of cone(points) when it is pointed (every point strictly on one side of a
// plane through the origin): false, and nothing, when it is not.
bool ExtremeRays(const std::vector<Vec3>& points, std::vector<Vec3>* rays);

}  // namespace fmp::uncertainty
