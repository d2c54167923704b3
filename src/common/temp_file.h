// The temporary file of an atomic write (io::WriteFileAtomically writes OUT.tmp.PID, then renames
// it over OUT): registered here so that SIGINT, SIGTERM or SIGHUP during the write remove it
// instead of leaving it behind. The tool layer installs the handlers (InstallSignalCleanup); the
// handler unlinks the registered file, then lets the signal end the process as it would have.
#pragma once

#include <string>

namespace fmp {

// Installs the handlers for SIGINT, SIGTERM and SIGHUP (once; later calls do nothing).
void InstallSignalCleanup();

// The temporary file being written now (one at a time), and its release once renamed or removed.
void RegisterTemporary(const std::string& path);
void ReleaseTemporary();

}  // namespace fmp
