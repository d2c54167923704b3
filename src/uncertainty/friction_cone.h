// Contact geometry for the uncertainty evaluation (DESIGN.md section 3, reconstruction of thesis
// chapter 3): the contact frame of a basic contact at a configuration and its generalized friction
// cone in q = (x, y, rho phi). The Contact Configuration Domains (contact_domain.h), the
// Generalized Force Domains (force_domain.h) and Arc-Evaluation (planning/evaluation.h, thesis
// 4.3.1) build on these.
#pragma once

#include <array>

#include "cspace/model.h"

namespace fmp::uncertainty {

using Vec3 = std::array<double, 3>;  // (f_x N, f_y N, tau / rho N) or a velocity in q

struct ContactFrame {
  cspace::Vec2 point;    // contact point, world frame, mm
  cspace::Vec2 r;        // contact point relative to the reference point, world frame, mm
  cspace::Vec2 normal;   // unit normal of the reaction on the manipulated object
  cspace::Vec2 tangent;  // unit tangent: normal turned +90 degrees
  Vec3 N;                // generalized normal (n, (r x n) / rho): the C-face normal
  Vec3 T;                // generalized tangent (t, (r x t) / rho)
};

// The frame of a type A or type B contact at configuration (p, phi), assumed to hold there.
ContactFrame FrameOf(const cspace::ContactDef& contact, cspace::Vec2 p, double phi, double rho);

// The edges e+ = N + mu T and e- = N - mu T of the generalized friction cone.
std::array<Vec3, 2> FrictionConeEdges(const ContactFrame& frame, double mu);

}  // namespace fmp::uncertainty
