// Motion regions and their uncertainty bands (thesis 4.2 and 4.3.1; DESIGN.md section 3). For one
// basic contact, a commanded velocity v_t in q = (x, y, rho phi) lies in a motion region: the
// commands that under the generalized damper (uncertainty/damper.h) give the same resulting
// motion: they press into the contact or leave it (border pi_t: N . v_t = 0), slide one way, the
// other, or stick (borders pi_f: the slip of the resulting motion, T . v_o, changes sign; with
// friction the border widens into the wedge of commands that stick), and rotate one way or the
// other (border pi_r0: the resulting rotation rate vanishes). The borders are computed from the
// damper, in 3-vectors with sign tests, never drawn in a dual plane.
//
// Under uncertainty a border becomes a band D_pi: the commands whose resulting sense flips for
// some deviation inside the stated bounds: the normal direction theta in [theta0 +- dtheta], the
// contact point r in the box [r0 +- r_slack]^2 (it holds the disk of uncertainty/force_domain.h),
// mu in [mu_min, mu_max]. Each sense is enclosed by interval arithmetic over that box, split in
// halves up to kBandSplitDepth times where the enclosure holds zero: a command reported outside
// every band has the reported senses for EVERY deviation (a sound inner bound on the motion
// regions: the bands are outer bounds, and a little wide where the enclosure is loose).
#pragma once

#include <string>

#include "uncertainty/bounds.h"
#include "uncertainty/damper.h"
#include "uncertainty/force_domain.h"

namespace fmp::uncertainty {

// +1, -1, or 0: the sense may be either (the command is in the band).
struct MotionRegion {
  int leaves = 0;  // +1 leaves the contact, -1 presses into it, 0 in D_pi_t
  // When pressing (also in D_pi_t, for the worlds in which it presses): the resulting contact mode,
  // known unless the command is in D_pi_f.
  bool mode_known = false;
  ContactMode mode = ContactMode::kLeave;
  int rotation = 0;  // sense of the resulting rotation rate; 0 in D_pi_r0 (or exactly zero, see below)
  // The resulting rotation is zero for every deviation (leaving, or the orientation held, with v_t a
  // pure translation).
  bool rotation_zero = false;
  // In D_pi_t, both outcomes benign: it leaves (M moves along v_t), or it presses and slides with
  // one sense and one sense of rotation for every deviation (the revised reading of
  // Compliant-Configuration, docs/EVALUATION.md).
  bool in_pi_t_benign() const {
    return leaves == 0 && mode_known && mode != ContactMode::kStick && (rotation != 0 || rotation_zero);
  }

  bool in_pi_t() const { return leaves == 0; }
  bool in_pi_f() const { return leaves < 0 && !mode_known; }
  bool in_pi_r0() const { return leaves != 0 && (leaves > 0 || mode_known) && rotation == 0 && !rotation_zero; }
  std::string Describe() const;  // e.g. "presses, slide+, rotation -" or "in D_pi_f"
};

// The motion region of v_t. With bounds.accommodation[2] == 0 (the orientation held stiffly: the
// robot's rotation is position-controlled while x and y comply) the resulting rotation is v_t's
// own for every deviation.
MotionRegion ClassifyCommand(const ForceRange& range, const Vec3& v_t, const Bounds& bounds);

// The generalized normal and tangent of a contact whose reaction direction is theta, applied at
// r (relative to the reference point), mm: N = (n, (r x n) / rho), T = (t, (r x t) / rho).
DamperContact ContactAt(double theta, cspace::Vec2 r, double mu, double rho);

}  // namespace fmp::uncertainty
