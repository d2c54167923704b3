// The robot server (docs/ROBOT-RPC.md): sim::InProcessTrialRobot served as framed Cap'n Proto
// messages (proto/robot.capnp, message_socket.h). Every connection is served on a thread of its
// own, and every successful handshake gets a robot of its own (a world of its own), so clients
// run in parallel and two never share a trial; a malformed message or a client that disconnects
// ends that connection only.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "io/task.h"

namespace fmp::robot_rpc {

struct ServerOptions {
  // robot-sim --seed: added (mod 2^64) to every trial's world seed before the world is drawn, so
  // that one robot-sim serves another family of worlds than the one the client names. 0 serves
  // exactly the worlds sim::InProcessTrialRobot draws for the same TrialSpec. The nominal world
  // (TrialSpec::nominal) takes no seed and is the same for every offset.
  std::uint64_t seed_offset = 0;
  // Logs each connection, refused handshake and dropped connection on stderr.
  bool verbose = false;
};

// The lineage digest a client names the task by (io::ContentDigest of the task as read).
std::string TaskDigest(const io::TaskModel& task);
// The control period the served robot runs at (the task's, as sim::NominalWorld reads it), s.
double TaskPeriod(const io::TaskModel& task);

// robot-sim's loop: listens at address (address.h), calls ready with the address as bound (a tcp
// port 0 resolved), serves until SIGTERM or SIGINT, then closes every connection and removes its
// Unix socket. A stale Unix socket file at the path (no server answering on it) is replaced; a
// live one, or any other file, is refused (fmp::Error, kIoError). The signals are blocked in the
// calling thread and read from a signalfd: call it before any other thread is started (a thread
// started earlier would take them with their default action).
void ServeUntilSignal(const io::TaskModel& task, const std::string& address, const ServerOptions& options,
                      const std::function<void(const std::string&)>& ready);

// The same server in a thread of its own (tests, benchmarks): listening once the constructor
// returns (it throws fmp::Error when it cannot), stopped and joined by the destructor.
class ServerThread {
 public:
  // task must outlive the server.
  ServerThread(const io::TaskModel& task, const std::string& address, const ServerOptions& options = {});
  ~ServerThread();
  ServerThread(const ServerThread&) = delete;
  ServerThread& operator=(const ServerThread&) = delete;
  const std::string& address() const;  // as bound

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace fmp::robot_rpc
