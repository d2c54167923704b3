# The robot interface over Cap'n Proto RPC (docs/ROBOT-RPC.md; DESIGN.md section 6; thesis 4.5.1,
# Execute-motion and Get-sensory-information): sim::TrialRobot (src/sim/trial_robot.h) across a
# process boundary.
#
# Served by:  robot-sim (the simulator of src/sim, one world per session), or a driver for a real
#             robot implementing RobotServer and TrialRobot.
# Used by:    robot_rpc::RemoteTrialRobot (src/robot_rpc/client.h), the robot execute drives with
#             --robot ADDRESS.
#
# Versioning, like the protobuf artefacts' schema versions: protocolVersion changes whenever a
# change would let an old peer misread a message (a changed meaning, a removed field); the
# handshake carries both sides' versions and the client refuses a server of another version.
# Fields and methods are append-only (Cap'n Proto ordinals), as in proto/*.proto.
#
# Units: mm, rad, s, N, N*mm; every number is a Float64, so a double crosses bit-exactly.
@0xdf100b87ce15e42b;

using Cxx = import "/capnp/c++.capnp";
$Cxx.namespace("fmp::rpc::v1");

const protocolVersion :UInt32 = 2;
# 2: command and step carry the damping of the force controller for the period; step answers the
# truth too (one round trip per control period).

struct Pose {
  # world_from_gripper: x mm, y mm, phi rad.
  x @0 :Float64;
  y @1 :Float64;
  phiRad @2 :Float64;
}

struct Vec3 {
  # A configuration (x mm, y mm, phi rad), a velocity (x mm/s, y mm/s, phi rad/s) or a generalized
  # force (f_x N, f_y N, tau N*mm), as the field naming it says.
  a @0 :Float64;
  b @1 :Float64;
  c @2 :Float64;
}

struct Measured {
  # sim::Measured: what the sensors say at time tS.
  tS @0 :Float64;      # s since Reset
  config @1 :Vec3;     # observed configuration (x mm, y mm, phi rad)
  force @2 :Vec3;      # measured generalized force on M (f_x N, f_y N, tau N*mm)
}

struct TrialSpec {
  # sim::TrialSpec: which world the trial runs in and where the robot starts.
  worldSeed @0 :UInt64;
  nominal @1 :Bool;       # the task's nominal world instead of a sampled one
  shapeErrors @2 :Bool;   # independent vertex deviations instead of rigid displacements
  realStart @3 :Pose;     # the real configuration the robot starts at
}

enum WorldStatus {
  # sim::WorldStatus.
  feasible @0;
  shapeInvalid @1;
  goalNotFree @2;
  goalNotContact @3;
}

struct TrialWorld {
  # sim::TrialWorld: what the world says of itself after Reset.
  status @0 :WorldStatus;
  statusDetail @1 :Text;
  goal @2 :Pose;            # the real robot configuration at the world's goal
  goalInContact @3 :Bool;
  periodS @4 :Float64;
  goalCarried @5 :Bool;     # the world's goal is the nominal goal carried rigidly (sim::TrialWorld)
}

struct Truth {
  # sim::Truth: the simulator's ground truth after the last command (a real robot: its measurement).
  real @0 :Pose;
  contactForceN @1 :Float64;
  contactTorqueNmm @2 :Float64;
  maxDepthMm @3 :Float64;
  contacts @4 :Int32;
  goalContactsHeld @5 :Bool;  # a contact goal: M touches every goal edge (io/contact_goal.h)
}

struct ServerInfo {
  version @0 :UInt32;     # the server's protocolVersion
  taskDigest @1 :Text;    # the served task's lineage digest (hex SHA-256, io::ContentDigest)
  periodS @2 :Float64;    # the served control period, s
}

interface RobotServer {
  # The bootstrap capability of a connection.
  handshake @0 (version :UInt32, taskDigest :Text, periodS :Float64)
      -> (server :ServerInfo, robot :TrialRobot);
  # Names the task the client executes (by its lineage digest) and the control period it expects.
  # The server always answers with its own version, digest and period; it hands out a robot (a
  # world of its own, sim::InProcessTrialRobot for robot-sim) only when all three match, otherwise
  # `robot` is null and the client refuses the server.
}

interface TrialRobot {
  # sim::TrialRobot. Every call is answered after the server has done it; a call before the first
  # reset fails.
  reset @0 (spec :TrialSpec) -> (world :TrialWorld);
  read @1 () -> (measured :Measured);
  command @2 (velocity :Vec3, damping :Vec3) -> ();
  # Holds the velocity (x mm/s, y mm/s, phi rad/s) for one control period with B's diagonal
  # `damping` (b_x, b_y, b_phi) in q = (x, y, rho phi), N*s/mm, as the force controller's
  # damping (sim::PeriodCommand: an entry 0, or no damping, takes the task's control.damping);
  # answered once the period has been simulated (a real robot: once it has elapsed).
  step @3 (velocity :Vec3, damping :Vec3) -> (measured :Measured, truth :Truth);
  # command, then read, then truth: the control loop's round trip in one call
  # (sim::TrialRobot::Step).
  truth @4 () -> (truth :Truth);
}
