// Artefact files: reading (binary, text format or JSON, detected), header checks, content
// digests for lineage and integrity (every artefact records the digest of its own payload, and
// every reader verifies it, then validates the structure: io/validate.h), and atomic writing
// (temporary file + rename, so a failed run leaves no partial artefact).
//
// Every artefact message has `Header header = 1` (proto/header.proto). A task written by hand
// has no header; one converted by fmp-pb has one of kind TASK.
#pragma once

#include <google/protobuf/arena.h>
#include <google/protobuf/message.h>

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "header.pb.h"

namespace fmp::io {

enum class Format { kBinary, kText, kJson };

// Schema version this build reads and writes, per kind.
uint32_t SchemaVersion(fmp::v1::ArtefactKind kind);
// "task", "cspace", ...
std::string KindName(fmp::v1::ArtefactKind kind);

// The largest input a reader accepts, in MiB, unless the environment variable FMP_MAX_INPUT_MB
// says otherwise (1 .. 1048576): a bound on the memory a reader may take (`task-check /dev/zero`
// stops at it). The largest artefact of the samples is well below 1 MiB.
constexpr size_t kDefaultMaxInputMiB = 256;
size_t MaxInputBytes();

// Reads a whole file ('-' is stdin, read once: a second read of '-' gives the same bytes).
// Missing, unreadable (a directory), empty or larger than MaxInputBytes(): kIoError.
std::string ReadFileBytes(const std::string& path);

// Which format bytes are in: binary when they parse with an fmp header, JSON when they start
// with '{', text format otherwise.
Format DetectFormat(std::string_view bytes);

// Parses bytes (from path, for messages) into msg in the given format; kDataError with the line
// and column on failure.
void ParseAs(const std::string& path, std::string_view bytes, Format format, google::protobuf::Message* msg);

// Reads the header of any artefact file, without knowing its kind. A file without header
// (a hand-written task) gives a header with kind UNSPECIFIED.
fmp::v1::Header ReadHeader(const std::string& path, std::string_view bytes);

// Options for an arena holding large artefacts (google::protobuf::Arena arena(...)): blocks of 2 MiB
// and more on transparent huge pages, so that parsing a large cspace or graph into it allocates no
// memory per message and faults once per 2 MiB. ReadArtefact parses into whatever msg lives on.
google::protobuf::ArenaOptions LargeArtefactArenaOptions();

// Reads an artefact of `kind` into msg: checks the magic, the kind and the schema version
// (kWrongKind otherwise), the payload digest (kCorrupt), and validates it (io/validate.h:
// kDataError). For kind TASK a missing header, or a header without digest, is accepted.
// Returns the payload's digest, ContentDigest(*msg), for AddInput and CheckLineage: for a binary
// artefact as fmp writes it (deterministic serialization), the SHA-256 of the bytes as read after
// the header's record, so that the message is neither re-serialized nor hashed again.
std::string ReadArtefact(const std::string& path, fmp::v1::ArtefactKind kind, google::protobuf::Message* msg);

// For `fmp-pb reseal`: reads like ReadArtefact (header, parse, finite numbers, known fields) but
// neither checks the payload digest nor validates the structure; returns the file's format.
Format ReadArtefactUnsealed(const std::string& path, fmp::v1::ArtefactKind kind, google::protobuf::Message* msg);

// Checks header.payload_sha256 against ContentDigest(msg): kCorrupt naming both digests on a
// mismatch, or when it is absent (except for a task).
void CheckPayloadDigest(const std::string& path, fmp::v1::ArtefactKind kind, const fmp::v1::Header& header,
                        const google::protobuf::Message& msg);

// Records ContentDigest(*msg) as the payload digest of msg's header (nothing when it has none).
void Seal(google::protobuf::Message* msg);

// Lineage digest: hex SHA-256 of the deterministic binary serialization of msg without its
// header (field 1), so that converting a file between formats keeps its digest.
std::string ContentDigest(const google::protobuf::Message& msg);

// A header for an artefact produced now by `tool`.
fmp::v1::Header MakeHeader(fmp::v1::ArtefactKind kind, const std::string& tool,
                           const std::vector<std::pair<std::string, std::string>>& options);
void AddInput(fmp::v1::Header* header, const std::string& role, fmp::v1::ArtefactKind kind, const std::string& path,
              const google::protobuf::Message& input);
// The same with the input's digest known (what ReadArtefact returned).
void AddInput(fmp::v1::Header* header, const std::string& role, fmp::v1::ArtefactKind kind, const std::string& path,
              const std::string& input_digest);

// Checks that `artefact_header` (read from artefact_path) was made from `input` in `role`;
// kLineageMismatch naming both digests otherwise.
void CheckLineage(const fmp::v1::Header& artefact_header, const std::string& artefact_path, const std::string& role,
                  const google::protobuf::Message& input, const std::string& input_path);
// The same with the input's digest known (what ReadArtefact returned).
void CheckLineage(const fmp::v1::Header& artefact_header, const std::string& artefact_path, const std::string& role,
                  const std::string& input_digest, const std::string& input_path);

// Serializes msg in the format, sealed (its header, if it has one, records its payload digest).
// A non-finite number anywhere in msg is an internal error (kInternal, naming the field): no
// artefact holds one.
std::string Serialize(const google::protobuf::Message& msg, Format format);
// Whether every double and float of msg (and its sub-messages) is finite; fast (no field names:
// FirstNonFinite in io/validate.h names the first one that is not).
bool AllFinite(const google::protobuf::Message& msg);

// Writes bytes to path atomically ('-': stdout): a temporary file PATH.tmp.PID renamed over it,
// removed again on failure or on SIGINT/SIGTERM/SIGHUP (common/temp_file.h). A symbolic link is
// written through to its target; a device or pipe is written in place. Refuses to write binary
// to a terminal.
void WriteFileAtomically(const std::string& path, const std::string& bytes, bool binary = false);

}  // namespace fmp::io
