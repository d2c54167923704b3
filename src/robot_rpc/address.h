// Addresses of a robot server (docs/ROBOT-RPC.md): `unix:PATH` (a Unix domain socket) or
// `tcp:HOST:PORT` (for example tcp:127.0.0.1:5555; a listener given port 0 picks a free one).
#pragma once

#include <string>

namespace fmp::robot_rpc {

struct Address {
  enum class Kind { kUnix, kTcp } kind = Kind::kUnix;
  std::string path;  // kUnix: the socket's path
  std::string host;  // kTcp
  int port = 0;      // kTcp: 0 .. 65535
};

// The longest socket path a sockaddr_un holds (sun_path less the terminating NUL), bytes.
constexpr std::size_t kMaxUnixPathBytes = 107;

// Parses `unix:PATH` or `tcp:HOST:PORT`; a usage fmp::Error naming the text otherwise.
Address ParseAddress(const std::string& text);
// The address in the form above (ParseAddress(FormatAddress(a)) == a).
std::string FormatAddress(const Address& address);
// The form kj::Network::parseAddress reads: `unix:PATH` or `HOST:PORT`.
std::string KjAddress(const Address& address);

}  // namespace fmp::robot_rpc
