// Quasi-static motion of the manipulated object under the generalized damper (thesis eq. 4.1,
// DESIGN.md sections 3 and 6) with Coulomb friction and exact polygon contact: an implementation of
// its own, independent of the planner's evaluation (src/uncertainty, src/planning), so that it can
// check the planner's verdicts.
//
// In q = (x, y, rho phi) the damper is v_o = v_c + A R, A = B^-1 diagonal, R = sum over the
// contacts of (lambda_n N + lambda_t T), lambda_n >= 0, |lambda_t| <= mu lambda_n. Each contact
// either separates (lambda = 0, N.v_o >= 0), sticks (N.v_o = T.v_o = 0) or slides (N.v_o = 0,
// lambda_t = -mu lambda_n sign(T.v_o)). This is the planar friction LCP (Anitescu and Potra
// 1997; in the plane the friction cone is exact: two edges N +- mu T), solved by Lemke (lcp.h) for
// any number of contacts: sliding, sticking, pivoting, jamming and wedging all come out of it.
// Motion over an interval is a straight line in configuration space per sub-step (a screw about
// the contact point while one sticks), cut at contact events so that no vertex ends deeper than
// kPenetrationToleranceMm inside the other object.
#pragma once

#include <vector>

#include "sim/contact.h"
#include "sim/world.h"

namespace fmp::sim {

struct ContactState {
  Contact contact;
  double lambda_n = 0;   // normal reaction, N
  double lambda_t = 0;   // tangential reaction along contact.T, N
  double slip_mm_s = 0;  // T . v_o: sliding speed of M at the contact along T
  enum class Mode { kSeparating, kSticking, kSlidingPositive, kSlidingNegative } mode = Mode::kSeparating;
};
const char* ContactModeName(ContactState::Mode m);

// The resulting motion of one solve (DESIGN.md section 3's motion regions).
enum class MotionKind {
  kFree,      // no contact carries force
  kSliding,   // every loaded contact slides
  kPivoting,  // a loaded contact sticks while M moves: M rotates about it
  kJammed,    // loaded contacts and no motion (v_o = 0 for v_c != 0): jamming or wedging
};
const char* MotionKindName(MotionKind k);

struct Response {
  bool solved = true;                  // false: the LCP failed (never seen; reported, M then stays put)
  Vec3 velocity_q{};                   // v_o in q (mm/s, mm/s, rho * rad/s)
  Vec3 reaction_q{};                   // R in q (N, N, N*mm / rho)
  std::vector<ContactState> contacts;  // every contact found, with its force and mode
  MotionKind kind = MotionKind::kFree;
  double reaction_power = 0;  // R . v_o (N*mm/s): <= 0, the reaction never does positive work
};

struct Advance {
  geometry::Pose pose;     // real world_from_gripper at the end
  Response response;       // the solve at the end pose under the same command
  double simulated_s = 0;  // the time simulated (< dt only when kMaxSubSteps ran out)
  int sub_steps = 0;
  int events = 0;                         // sub-steps cut at a contact event
  bool stalled = false;                   // a contact event left no progress (reported, M stops)
  int lcp_failures = 0;                   // sub-steps whose LCP Lemke did not solve (M held still)
  double max_depth_mm = 0;                // the deepest penetration at any sub-step end
  double max_reaction_power = -INFINITY;  // over the sub-steps
};

class QuasiStatic {
 public:
  QuasiStatic(const World& world);
  QuasiStatic(Scene scene, Vec3 damping, double mu);

  // The damper's response at a configuration to a commanded velocity in q (with the damping given
  // at construction, or B's diagonal `damping` in q, N*s/mm).
  Response Solve(const geometry::Pose& pose, const Vec3& commanded_q) const;
  Response Solve(const geometry::Pose& pose, const Vec3& commanded_q, const Vec3& damping) const;
  // Holds the commanded velocity for dt seconds from pose (damping as for Solve).
  Advance Run(const geometry::Pose& pose, const Vec3& commanded_q, double dt) const;
  Advance Run(const geometry::Pose& pose, const Vec3& commanded_q, double dt, const Vec3& damping) const;

  const Scene& scene() const { return scene_; }
  double mu() const { return mu_; }
  const Vec3& damping() const { return damping_; }

 private:
  Response SolveContacts(const std::vector<Contact>& contacts, const Vec3& commanded_q, const Vec3& damping) const;
  geometry::Pose Project(geometry::Pose pose, const std::vector<ContactState>& loaded, const Vec3& damping) const;
  geometry::Pose Move(const geometry::Pose& pose, const Response& r, double h, const Vec3& damping) const;

  Scene scene_;
  Vec3 damping_;
  double mu_;
};

// Wedging: jammed, and the loaded contacts' friction cones (mu) hold each other: a non-zero
// internal reaction (a non-negative combination of cone edges summing to zero) exists, so M would
// stay stuck with no command at all. Costs up to (2k)^3 small solves for k loaded contacts, so it
// is asked for, not computed at every solve.
bool IsWedged(const Response& response, double mu);

// The constant-twist (screw) motion of world_from_gripper for time h at v in q.
geometry::Pose ScrewMotion(const geometry::Pose& pose, const Vec3& velocity_q, double rho, double h);

// Velocities between the robot's (x mm/s, y mm/s, phi rad/s) and q.
Vec3 ToQ(const std::array<double, 3>& v, double rho);
std::array<double, 3> FromQ(const Vec3& v_q, double rho);

}  // namespace fmp::sim
