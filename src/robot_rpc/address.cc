#include "robot_rpc/address.h"

#include <cctype>

#include "common/cli.h"

namespace fmp::robot_rpc {

namespace {

[[noreturn]] void Bad(const std::string& text, const std::string& why) {
  UsageError("robot address '" + text + "': " + why +
             " (expected unix:PATH or tcp:HOST:PORT, e.g. tcp:127.0.0.1:5555)");
}

int ParsePort(const std::string& text, const std::string& port) {
  if (port.empty() || port.size() > 5) Bad(text, "port '" + port + "' is not in 0..65535");
  for (char c : port)
    if (!std::isdigit(static_cast<unsigned char>(c))) Bad(text, "port '" + port + "' is not a number");
  int value = std::stoi(port);
  if (value > 65535) Bad(text, "port " + port + " is not in 0..65535");
  return value;
}

}  // namespace

Address ParseAddress(const std::string& text) {
  Address a;
  if (text.rfind("unix:", 0) == 0) {
    a.kind = Address::Kind::kUnix;
    a.path = text.substr(5);
    if (a.path.empty()) Bad(text, "empty socket path");
    if (a.path.size() > kMaxUnixPathBytes)
      Bad(text, "socket path of " + std::to_string(a.path.size()) + " bytes, longer than " +
                    std::to_string(kMaxUnixPathBytes));
    if (a.path.find('\0') != std::string::npos) Bad(text, "NUL in the socket path");
    return a;
  }
  if (text.rfind("tcp:", 0) == 0) {
    a.kind = Address::Kind::kTcp;
    std::string rest = text.substr(4);
    std::size_t colon = rest.rfind(':');
    if (colon == std::string::npos) Bad(text, "no port");
    a.host = rest.substr(0, colon);
    if (a.host.empty()) Bad(text, "empty host");
    for (char c : a.host)
      if (std::isspace(static_cast<unsigned char>(c)) || c == '/') Bad(text, "bad host '" + a.host + "'");
    a.port = ParsePort(text, rest.substr(colon + 1));
    return a;
  }
  Bad(text, "unknown scheme");
}

std::string FormatAddress(const Address& a) {
  if (a.kind == Address::Kind::kUnix) return "unix:" + a.path;
  return "tcp:" + a.host + ":" + std::to_string(a.port);
}

std::string KjAddress(const Address& a) {
  if (a.kind == Address::Kind::kUnix) return "unix:" + a.path;
  return a.host + ":" + std::to_string(a.port);
}

}  // namespace fmp::robot_rpc
