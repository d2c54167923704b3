# The robot interface (docs/ROBOT-RPC.md; DESIGN.md section 6; thesis 4.5.1, Execute-motion and
# Get-sensory-information): sim::TrialRobot (src/sim/trial_robot.h) across a process boundary, as
# a stream of framed Cap'n Proto messages on one connection: the client sends a Request, the
# server answers it with one Reply, and so on in lockstep. The first request of a connection is
# the handshake; every other one is a call of sim::TrialRobot.
#
# Framing: Cap'n Proto's standard stream framing (capnp::writeMessage / readMessage: a segment
# table, then the segments), one message after the other, nothing else on the connection.
#
# Served by:  robot-sim (the simulator of src/sim, one world per connection), or a driver for a
#             real robot reading Requests and writing Replies.
# Used by:    robot_rpc::RemoteTrialRobot (src/robot_rpc/client.h), the robot execute drives with
#             --robot ADDRESS.
#
# Versioning, like the protobuf artefacts' schema versions: protocolVersion changes whenever a
# change would let an old peer misread a message (a changed meaning, a removed field); the
# handshake carries both sides' versions and the client refuses a server of another version. The
# handshake (Request.handshake, Reply.server) keeps its ordinals and fields in every version, so
# that any two versions understand each other's. Fields and union members are otherwise
# append-only (Cap'n Proto ordinals), as in proto/*.proto.
#
# Units: mm, rad, s, N, N*mm; every number is a Float64, so a double crosses bit-exactly.
@0xdf100b87ce15e42b;

using Cxx = import "/capnp/c++.capnp";
$Cxx.namespace("fmp::rpc::v1");

const protocolVersion :UInt32 = 3;
# 2: command and step carry the damping of the force controller for the period; step answers the
# truth too (one round trip per control period).
# 3: framed Request and Reply messages in lockstep instead of Cap'n Proto RPC interfaces.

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
  reactionFxN @6 :Float64;    # the reaction on M, noise-free: world frame, N
  reactionFyN @7 :Float64;
  reactionTauNmm @8 :Float64; # about M's reference point, N*mm
}

struct ServerInfo {
  version @0 :UInt32;     # the server's protocolVersion
  taskDigest @1 :Text;    # the served task's lineage digest (hex SHA-256, io::ContentDigest)
  periodS @2 :Float64;    # the served control period, s
  sharedLane @3 :Bool;    # the server takes Request.lane on a Unix socket (robot-sim does; a peer
                          # that leaves it false is spoken to on the socket only)
}

struct Lane {
  # Request.lane: from the next request on, the connection's messages travel through memory the
  # two processes share instead of the socket (docs/ROBOT-RPC.md "The shared lane"). The memory
  # is a file the client passes along with this request (SCM_RIGHTS, one descriptor of at least
  # robot_rpc::LaneBytes() bytes, laid out as robot_rpc::LaneWords says in
  # src/robot_rpc/message_socket.h). The socket stays open and carries nothing more: its end is
  # the peer's end.
  cpu @0 :Int32;          # the CPU the client's thread is pinned to, for the server's thread of
                          # the connection to run on too; -1: none
}

struct Handshake {
  # The first request of a connection: names the task the client executes (by its lineage digest)
  # and the control period it expects. The server always answers Reply.server with its own
  # version, digest and period; it serves the connection a robot (a world of its own,
  # sim::InProcessTrialRobot for robot-sim) only when all three match, and otherwise closes the
  # connection after the answer. The client refuses a server whose answer differs.
  version @0 :UInt32;
  taskDigest @1 :Text;
  periodS @2 :Float64;
}

struct PeriodCommand {
  # sim::PeriodCommand: hold `velocity` (x mm/s, y mm/s, phi rad/s) for one control period with
  # B's diagonal `damping` (b_x, b_y, b_phi) in q = (x, y, rho phi), N*s/mm, as the force
  # controller's damping (an entry 0, or no damping, takes the task's control.damping).
  velocity @0 :Vec3;
  damping @1 :Vec3;
}

struct StepResult {
  # sim::StepResult: the measurement after the period and the truth.
  measured @0 :Measured;
  truth @1 :Truth;
}

struct Request {
  union {
    handshake @0 :Handshake;
    reset @1 :TrialSpec;      # -> world: draws the trial's world, the robot at rest at realStart
    read @2 :Void;            # -> measured
    command @3 :PeriodCommand;  # -> done, once the period has been simulated (a real robot: elapsed)
    step @4 :PeriodCommand;   # -> step: command, then read, then truth (the control loop's period)
    truth @5 :Void;           # -> truth: the ground truth after the last command
    lane @6 :Lane;            # -> lane: the messages after this one through the shared lane
                              # (only after a handshake whose answer offered it)
  }
}

struct Reply {
  # The answer to the request before it: the member the request names, or `refused`.
  union {
    refused @0 :Text;         # the call was refused (before the first reset, a non-finite
                              # velocity, a malformed request): why; the robot stays usable
                              # unless the request was malformed, when the connection is closed
    server @1 :ServerInfo;    # handshake
    world @2 :TrialWorld;     # reset
    measured @3 :Measured;    # read
    done @4 :Void;            # command
    step @5 :StepResult;      # step
    truth @6 :Truth;          # truth
    lane @7 :Void;            # lane: taken; the next request comes through the lane
  }
}
