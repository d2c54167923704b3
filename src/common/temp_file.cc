#include "common/temp_file.h"

#include <unistd.h>

#include <csignal>
#include <cstring>

namespace fmp {
namespace {

// Written before the flag is raised, read by the handler only when it is: async-signal-safe.
char g_temporary[4096];
volatile std::sig_atomic_t g_has_temporary = 0;

extern "C" void RemoveTemporaryAndDie(int sig) {
  if (g_has_temporary) ::unlink(g_temporary);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace

void InstallSignalCleanup() {
  static bool installed = false;
  if (installed) return;
  installed = true;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction action;
    std::memset(&action, 0, sizeof action);
    action.sa_handler = RemoveTemporaryAndDie;
    sigemptyset(&action.sa_mask);
    struct sigaction previous;
    // A signal the caller ignores (nohup, a shell's background job) stays ignored.
    if (sigaction(sig, nullptr, &previous) == 0 && previous.sa_handler == SIG_IGN) continue;
    sigaction(sig, &action, nullptr);
  }
}

void RegisterTemporary(const std::string& path) {
  g_has_temporary = 0;
  std::strncpy(g_temporary, path.c_str(), sizeof g_temporary - 1);
  g_temporary[sizeof g_temporary - 1] = '\0';
  g_has_temporary = path.size() < sizeof g_temporary ? 1 : 0;
}

void ReleaseTemporary() { g_has_temporary = 0; }

}  // namespace fmp
