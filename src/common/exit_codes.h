// Exit codes of every fmp tool. Append-only: a value, once released, keeps its meaning.
// Documented in README.md ("Exit codes"); tests/lit checks them.
#pragma once

namespace fmp {

enum class ExitCode : int {
  kOk = 0,
  kUsage = 1,            // bad command line: unknown option, missing argument
  kDataError = 2,        // an input does not parse, or parses but is invalid (bad geometry, ...)
  kIoError = 3,          // a file is missing, unreadable, empty, or cannot be written
  kWrongKind = 4,        // an artefact of the wrong kind or of an unknown schema version
  kLineageMismatch = 5,  // inputs that were not made from each other
  kNoPlan = 6,           // a result: no path exists (NON-FEASIBLE)
  kInternal = 7,         // a bug: an invariant of fmp itself failed
  kCorrupt = 8,          // an artefact is damaged: its payload does not match the SHA-256 digest in
                         // its header (or it has none), or its binary form does not parse
};

inline int ToInt(ExitCode code) { return static_cast<int>(code); }

}  // namespace fmp
