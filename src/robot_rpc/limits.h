// The robot protocol's timeouts and limits, in one place (docs/ROBOT-RPC.md "Timeouts").
#pragma once

#include <cstdint>

namespace fmp::robot_rpc {

// A call (read, command, step, truth, reset) unanswered for this many control periods means the
// server stopped answering: the client gives up on it with an error (a dead
// server is detected within two control periods).
constexpr double kCallTimeoutPeriods = 2;
// Connecting and the handshake: the server may be busy with another client's call, s.
constexpr double kConnectTimeoutS = 2.0;
// Reset: the simulator draws a world (milliseconds); a real robot moves to the start, s.
constexpr double kResetTimeoutS = 10.0;
// After a failed accept (no file descriptor left), the server tries again after this long, ms.
constexpr int kAcceptRetryMs = 100;
// A side waiting on the shared lane looks at the socket for the peer's end this often, s: a killed
// peer is seen within it (docs/ROBOT-RPC.md "The shared lane").
constexpr double kLaneLookS = 0.002;
// Where both ends of a lane are pinned to one CPU, a waiting side yields the CPU to its peer for up
// to this long before it sleeps on the futex, s: a control period's work on the other side takes a
// few microseconds; an idle peer costs at most this much yielding per wait.
constexpr double kLaneYieldS = 50e-6;
// The largest message either side reads, in 8-byte words (512 KiB; the largest real message, a
// TrialWorld with its status text, is well under 1 KiB). A bigger one ends the connection.
constexpr std::uint64_t kMaxMessageWords = std::uint64_t{1} << 16;

}  // namespace fmp::robot_rpc
