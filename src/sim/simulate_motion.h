// The check of the evaluation by simulation (DESIGN.md section 6): run one
// commanded motion from an observed configuration c_o in a sampled world for a short horizon and
// report what really happened: which basic contacts carried force, the resulting motion, whether
// the error to the nominal trajectory shrank, and the sensed generalized force (to be tested
// against the Generalized Force Domains by the caller). motion-eval --simulate wires it.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "sim/physics.h"
#include "sim/world.h"

namespace fmp::sim {

struct SimulateOptions {
  // The nominal trajectory: the line c(s) = start + s * direction in q (a C-arc's tangent at its
  // nominal configuration). Absent: the observed start and the commanded velocity.
  std::optional<Vec3> nominal_start_q;      // (x mm, y mm, rho phi mm)
  std::optional<Vec3> nominal_direction_q;  // any non-zero length
  bool keep_trace = false;                  // one TraceSample per control period
  // A real start (c_o minus the world's sensing offset) inside an object is not realizable. With
  // back_off, the start is moved back along -v_c (in q) to where it is free, as if the robot had
  // come along v_c and stopped at the contact; otherwise the outcome is kStartPenetrates.
  bool back_off = false;
  double max_back_off_mm = 20;  // in q
};

// One basic contact that carried force during the motion (its identity is the C-space model's
// Contact proto: type A static vertex on manipulated edge, type B manipulated vertex on static edge).
struct ContactSeen {
  Contact contact;          // the contact at its first loaded period
  double first_time_s = 0;  // end of the first period at which it carried force
  ContactState::Mode first_mode = ContactState::Mode::kSeparating;
  ContactState::Mode last_mode = ContactState::Mode::kSeparating;  // at the end (kSeparating: left)
  double max_lambda_n = 0;                                         // N
};

struct TraceSample {
  double t_s = 0;
  geometry::Pose observed;
  std::array<double, 3> sensed_force{};  // f_x N, f_y N, tau N*mm
  MotionKind kind = MotionKind::kFree;
};

struct MotionOutcome {
  enum class Status {
    kSimulated,
    kStartPenetrates,  // the real configuration under c_o penetrates this world: not realizable
    kWorldInfeasible,  // world.status is not feasible
  } status = Status::kSimulated;
  geometry::Pose real_start, real_end, observed_end;
  double backed_off_mm = 0;           // how far (in q) the start was moved back along -v_c
  std::vector<ContactSeen> contacts;  // in order of first contact
  bool contact_occurred = false;
  MotionKind first_contact_kind = MotionKind::kFree;  // the motion at the first loaded period
  MotionKind final_kind = MotionKind::kFree;          // the motion at the end
  bool final_wedged = false;                          // jammed and wedged at the end
  Vec3 final_velocity_q{};                            // v_o at the end
  Vec3 mean_velocity_q{};                             // (end - start) / horizon in q
  double rotation_sense = 0;                          // sign of the final rotation rate (pivot sense): -1, 0, +1
  double error_start_mm = 0;                          // q-distance of the observed configuration to the nominal line
  double error_end_mm = 0;
  bool error_shrank = false;                                 // error_end < error_start (or both 0 within kZeroErrorMm)
  std::array<double, 3> sensed_force{};                      // at the end, with noise
  Vec3 reaction_q{};                                         // at the end, noise-free, in q
  std::optional<std::array<double, 3>> first_contact_force;  // sensed at the first loaded period
  // At the end of the first loaded period: the real pose, v_o, the noise-free reaction (q) and every
  // contact found there with its force and mode (the situation that occurred: its loaded ones).
  geometry::Pose first_contact_real;
  Vec3 first_contact_velocity_q{};
  Vec3 first_contact_reaction_q{};
  std::vector<ContactState> first_contact_states;
  int periods = 0;
  double max_depth_mm = 0;
  bool stalled = false;
  std::vector<TraceSample> trace;
};
const char* MotionStatusName(MotionOutcome::Status s);

// commanded_velocity_q: v_c in q (mm/s, mm/s, rho rad/s), held for ceil(horizon / T) periods.
MotionOutcome SimulateCommandedMotion(const World& world, const geometry::Pose& observed_config,
                                      const Vec3& commanded_velocity_q, double horizon_s,
                                      const SimulateOptions& options = {});

}  // namespace fmp::sim
