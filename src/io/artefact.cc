#include "io/artefact.h"

#include <fcntl.h>
#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/reflection.h>
#include <google/protobuf/text_format.h>
#include <google/protobuf/util/json_util.h>
#include <limits.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "common/error.h"
#include "common/sha256.h"
#include "common/temp_file.h"
#include "fmp_version.h"
#include "io/validate.h"

namespace fmp::io {

using fmp::v1::ArtefactKind;
using fmp::v1::Header;

uint32_t SchemaVersion(ArtefactKind kind) {
  switch (kind) {
    case fmp::v1::ARTEFACT_KIND_GRAPH:
      return 2;  // 2: in-cell arcs implied by their cells' nodes, cell coordinates and lengths derived
    case fmp::v1::ARTEFACT_KIND_TASK:
    case fmp::v1::ARTEFACT_KIND_CSPACE:
    case fmp::v1::ARTEFACT_KIND_PLAN:
    case fmp::v1::ARTEFACT_KIND_COMMANDS:
    case fmp::v1::ARTEFACT_KIND_TRACE:
      return 1;
    default:
      return 0;
  }
}

std::string KindName(ArtefactKind kind) {
  switch (kind) {
    case fmp::v1::ARTEFACT_KIND_TASK:
      return "task";
    case fmp::v1::ARTEFACT_KIND_CSPACE:
      return "cspace";
    case fmp::v1::ARTEFACT_KIND_GRAPH:
      return "graph";
    case fmp::v1::ARTEFACT_KIND_PLAN:
      return "plan";
    case fmp::v1::ARTEFACT_KIND_COMMANDS:
      return "commands";
    case fmp::v1::ARTEFACT_KIND_TRACE:
      return "trace";
    default:
      return "unspecified (" + std::to_string(int(kind)) + ")";
  }
}

size_t MaxInputBytes() {
  const char* env = std::getenv("FMP_MAX_INPUT_MB");
  if (env && *env) {
    char* end = nullptr;
    errno = 0;
    unsigned long long mb = std::strtoull(env, &end, 10);
    if (*end != '\0' || errno == ERANGE || mb == 0 || mb > (1ull << 20))
      throw Error(ExitCode::kUsage, "",
                  std::string("FMP_MAX_INPUT_MB expects a size in MiB from 1 to 1048576, got '") + env + "'");
    return static_cast<size_t>(mb) << 20;
  }
  return kDefaultMaxInputMiB << 20;
}

namespace {

[[noreturn]] void TooLarge(const std::string& path, size_t limit) {
  throw Error(
      ExitCode::kIoError, path,
      "is larger than the input limit of " + std::to_string(limit >> 20) + " MiB (set FMP_MAX_INPUT_MB to raise it)");
}

// Reads fd to its end, refusing more than `limit` bytes; `size_hint` (a regular file's size) is
// read straight into the result, without a buffer in between or the result growing.
std::string ReadAll(int fd, const std::string& path, size_t limit, size_t size_hint = 0) {
  std::string bytes;
  size_t used = 0;
  bytes.resize(std::max<size_t>(size_hint + 1, 1 << 16));
  for (;;) {
    if (used == bytes.size()) {
      if (bytes.size() > limit) TooLarge(path, limit);
      bytes.resize(std::min(2 * bytes.size(), limit + 1));
    }
    ssize_t n = ::read(fd, &bytes[used], bytes.size() - used);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw Error(ExitCode::kIoError, path, std::string("cannot read: ") + std::strerror(errno));
    if (n == 0) break;
    used += static_cast<size_t>(n);
    if (used > limit) TooLarge(path, limit);
  }
  bytes.resize(used);
  return bytes;
}

std::string ReadStdinOnce(size_t limit) {
  // Read once, however many readers ask (fmp-pb reads a file's header before its body).
  static bool read = false;
  static std::string bytes;
  if (!read) {
    bytes = ReadAll(STDIN_FILENO, "-", limit);
    read = true;
  }
  return bytes;
}

// Memory for large artefacts: anonymous, 2 MiB aligned, advised as transparent huge pages, so that
// filling it faults once per 2 MiB instead of once per 4 KiB page (on a virtual machine a fault
// costs microseconds: page faults were the largest part of reading a large cspace).
constexpr size_t kHugePage = size_t{2} << 20;
size_t HugeRound(size_t n) { return (n + kHugePage - 1) & ~(kHugePage - 1); }

void* HugeAlloc(size_t size) {
  const size_t length = HugeRound(std::max<size_t>(size, 1));
  void* raw = ::mmap(nullptr, length + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  const uintptr_t begin = reinterpret_cast<uintptr_t>(raw);
  const uintptr_t aligned = (begin + kHugePage - 1) & ~(kHugePage - 1);
  if (aligned > begin) ::munmap(raw, aligned - begin);
  if (begin + kHugePage > aligned) ::munmap(reinterpret_cast<void*>(aligned + length), begin + kHugePage - aligned);
  ::madvise(reinterpret_cast<void*>(aligned), length, MADV_HUGEPAGE);
  return reinterpret_cast<void*>(aligned);
}

void HugeFree(void* p, size_t size) { ::munmap(p, HugeRound(std::max<size_t>(size, 1))); }

// The bytes of a file, as ReadFileBytes reads them (the same checks and errors), for a regular
// file in huge-page memory read into directly.
class FileBytes {
 public:
  explicit FileBytes(const std::string& path) {
    const size_t limit = MaxInputBytes();
    if (path == "-") {
      owned_ = ReadStdinOnce(limit);
    } else {
      int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
      if (fd < 0) throw Error(ExitCode::kIoError, path, std::string("cannot open: ") + std::strerror(errno));
      try {
        Read(fd, path, limit);
      } catch (...) {
        ::close(fd);
        throw;
      }
      ::close(fd);
    }
    if (view().empty()) throw Error(ExitCode::kIoError, path, "file is empty");
  }
  ~FileBytes() { Release(); }
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;

  std::string_view view() const {
    return buffer_ ? std::string_view(static_cast<const char*>(buffer_), size_) : std::string_view(owned_);
  }
  void Release() {
    if (buffer_) HugeFree(buffer_, capacity_);
    buffer_ = nullptr;
    std::string().swap(owned_);
  }

 private:
  void Read(int fd, const std::string& path, size_t limit) {
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode))
      throw Error(ExitCode::kIoError, path, std::string("cannot read: ") + std::strerror(EISDIR));
    if (!S_ISREG(st.st_mode) || st.st_size == 0) {
      owned_ = ReadAll(fd, path, limit);
      return;
    }
    if (static_cast<unsigned long long>(st.st_size) > limit) TooLarge(path, limit);
    capacity_ = static_cast<size_t>(st.st_size);
    buffer_ = HugeAlloc(capacity_);
    char* out = static_cast<char*>(buffer_);
    while (size_ < capacity_) {
      ssize_t n = ::read(fd, out + size_, capacity_ - size_);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw Error(ExitCode::kIoError, path, std::string("cannot read: ") + std::strerror(errno));
      if (n == 0) return;  // shorter than it was: what is there
      size_ += static_cast<size_t>(n);
    }
    char more;
    ssize_t n;
    do n = ::read(fd, &more, 1);
    while (n < 0 && errno == EINTR);
    if (n == 0) return;
    // It grew while read: all of it, the ordinary way.
    Release();
    size_ = 0;
    if (::lseek(fd, 0, SEEK_SET) != 0)
      throw Error(ExitCode::kIoError, path, std::string("cannot read: ") + std::strerror(errno));
    owned_ = ReadAll(fd, path, limit);
  }

  void* buffer_ = nullptr;
  size_t size_ = 0, capacity_ = 0;
  std::string owned_;
};

}  // namespace

google::protobuf::ArenaOptions LargeArtefactArenaOptions() {
  google::protobuf::ArenaOptions options;
  // Even a small artefact: one huge page costs less to fault in than its 4 KiB pages one by one.
  options.start_block_size = kHugePage;
  options.max_block_size = 16 * kHugePage;
  options.block_alloc = HugeAlloc;
  options.block_dealloc = HugeFree;
  return options;
}

std::string ReadFileBytes(const std::string& path) {
  const size_t limit = MaxInputBytes();
  std::string bytes;
  if (path == "-") {
    bytes = ReadStdinOnce(limit);
  } else {
    int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw Error(ExitCode::kIoError, path, std::string("cannot open: ") + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
      ::close(fd);
      throw Error(ExitCode::kIoError, path, std::string("cannot read: ") + std::strerror(EISDIR));
    }
    if (S_ISREG(st.st_mode) && static_cast<unsigned long long>(st.st_size) > limit) {
      ::close(fd);
      TooLarge(path, limit);
    }
    try {
      bytes = ReadAll(fd, path, limit, S_ISREG(st.st_mode) ? static_cast<size_t>(st.st_size) : 0);
    } catch (...) {
      ::close(fd);
      throw;
    }
    ::close(fd);
  }
  if (bytes.empty()) throw Error(ExitCode::kIoError, path, "file is empty");
  return bytes;
}

namespace {

// A binary artefact opens with field 1 (the header), length-delimited: tag 0x0a, the length as a
// varint, then the header, whose magic is "fmp". Only that prefix is parsed, so that a file damaged
// after its header is still recognised as binary (and refused as damaged, not as bad text).
bool ParseBinaryHeader(std::string_view bytes, Header* header) {
  if (bytes.empty() || static_cast<unsigned char>(bytes[0]) != 0x0a) return false;
  google::protobuf::io::CodedInputStream in(reinterpret_cast<const uint8_t*>(bytes.data()) + 1,
                                            static_cast<int>(std::min<size_t>(bytes.size() - 1, INT_MAX)));
  uint32_t length = 0;
  if (!in.ReadVarint32(&length) || length > bytes.size()) return false;
  std::string slice;
  if (!in.ReadString(&slice, static_cast<int>(length))) return false;
  Header parsed;
  if (!parsed.ParseFromString(slice) || parsed.magic() != "fmp") return false;
  *header = parsed;
  return true;
}

class Collector : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, int column, const std::string& message) override {
    if (first.empty())
      first = "line " + std::to_string(line + 1) + ", column " + std::to_string(column + 1) + ": " + message;
  }
  void AddWarning(int, int, const std::string&) override {}
  std::string first;
};

}  // namespace

Format DetectFormat(std::string_view bytes) {
  Header header;
  if (ParseBinaryHeader(bytes, &header)) return Format::kBinary;
  size_t i = bytes.find_first_not_of(" \t\r\n");
  if (i != std::string_view::npos && bytes[i] == '{') return Format::kJson;
  return Format::kText;
}

void ParseAs(const std::string& path, std::string_view bytes, Format format, google::protobuf::Message* msg) {
  switch (format) {
    case Format::kBinary:
      if (bytes.size() > static_cast<size_t>(INT_MAX) ||
          !msg->ParseFromArray(bytes.data(), static_cast<int>(bytes.size())))
        throw Error(ExitCode::kCorrupt, path,
                    "binary " + msg->GetTypeName() + " does not parse: the file is damaged (truncated?)");
      return;
    case Format::kJson: {
      auto status =
          google::protobuf::util::JsonStringToMessage(google::protobuf::StringPiece(bytes.data(), bytes.size()), msg);
      if (!status.ok())
        throw Error(ExitCode::kDataError, path,
                    "json does not parse as " + msg->GetTypeName() + ": " + std::string(status.message()));
      return;
    }
    case Format::kText: {
      google::protobuf::TextFormat::Parser parser;
      Collector collector;
      parser.RecordErrorsTo(&collector);
      google::protobuf::io::ArrayInputStream input(bytes.data(),
                                                   static_cast<int>(std::min<size_t>(bytes.size(), INT_MAX)));
      if (!parser.Parse(&input, msg))
        throw Error(ExitCode::kDataError, path,
                    "text does not parse as " + msg->GetTypeName() + ": " + collector.first);
      return;
    }
  }
}

Header ReadHeader(const std::string& path, std::string_view bytes) {
  Header header;
  Format format = DetectFormat(bytes);
  if (format == Format::kBinary) {
    ParseBinaryHeader(bytes, &header);
    return header;
  }
  // Text or JSON: parse only the header, skipping every other field.
  fmp::v1::ArtefactPrefix prefix;
  if (format == Format::kJson) {
    google::protobuf::util::JsonParseOptions options;
    options.ignore_unknown_fields = true;
    auto status = google::protobuf::util::JsonStringToMessage(google::protobuf::StringPiece(bytes.data(), bytes.size()),
                                                              &prefix, options);
    if (!status.ok()) throw Error(ExitCode::kDataError, path, "json does not parse: " + std::string(status.message()));
  } else {
    google::protobuf::TextFormat::Parser parser;
    Collector collector;
    parser.RecordErrorsTo(&collector);
    parser.AllowUnknownField(true);
    google::protobuf::io::ArrayInputStream input(bytes.data(),
                                                 static_cast<int>(std::min<size_t>(bytes.size(), INT_MAX)));
    if (!parser.Parse(&input, &prefix))
      throw Error(ExitCode::kDataError, path, "text does not parse: " + collector.first);
  }
  return prefix.header();
}

namespace {

// The header field (field 1) of an artefact message, or nullptr when msg has none.
const google::protobuf::FieldDescriptor* HeaderField(const google::protobuf::Message& msg) {
  const auto* field = msg.GetDescriptor()->FindFieldByNumber(1);
  if (field && field->message_type() && field->message_type()->full_name() == Header::descriptor()->full_name() &&
      !field->is_repeated())
    return field;
  return nullptr;
}

const Header* HeaderOf(const google::protobuf::Message& msg) {
  const auto* field = HeaderField(msg);
  if (!field || !msg.GetReflection()->HasField(msg, field)) return nullptr;
  return dynamic_cast<const Header*>(&msg.GetReflection()->GetMessage(msg, field));
}

void CheckHeader(const std::string& path, ArtefactKind kind, const Header& header) {
  if (header.kind() == fmp::v1::ARTEFACT_KIND_UNSPECIFIED && kind != fmp::v1::ARTEFACT_KIND_TASK) {
    throw Error(ExitCode::kWrongKind, path,
                "not an fmp artefact (no header); expected a " + KindName(kind) + " artefact");
  }
  if (header.kind() == fmp::v1::ARTEFACT_KIND_UNSPECIFIED) return;
  if (header.magic() != "fmp")
    throw Error(ExitCode::kWrongKind, path, "header magic is '" + header.magic() + "', not 'fmp'");
  if (header.kind() != kind)
    throw Error(ExitCode::kWrongKind, path,
                "is a " + KindName(header.kind()) + " artefact" +
                    (header.producer().empty() ? "" : " (made by " + header.producer() + ")") + ", expected a " +
                    KindName(kind) + " artefact");
  if (header.schema_version() != SchemaVersion(kind))
    throw Error(ExitCode::kWrongKind, path,
                KindName(kind) + " schema version " + std::to_string(header.schema_version()) +
                    " is not the supported version " + std::to_string(SchemaVersion(kind)));
}

}  // namespace

namespace {

// The digest a header records is of this payload: kCorrupt when it records none (except for a
// task) or another.
void CheckRecordedDigest(const std::string& path, ArtefactKind kind, const Header& header, const std::string& actual) {
  const std::string& recorded = header.payload_sha256();
  if (recorded.empty()) {
    // A task is written by hand; its header, when it has one, only identifies it.
    if (kind == fmp::v1::ARTEFACT_KIND_TASK) return;
    throw Error(ExitCode::kCorrupt, path,
                "records no payload digest (header.payload_sha256); if it was written by hand on purpose, "
                "`fmp-pb reseal " +
                    path + "` accepts it");
  }
  if (actual != recorded)
    throw Error(ExitCode::kCorrupt, path,
                "payload digest mismatch: the header records " + recorded + ", the content has " + actual +
                    "; the file is damaged, or was edited (if on purpose: `fmp-pb reseal " + path + "`)");
}

// A file that parses as a message with no field set (white space, a comment, a byte that is an
// empty binary message) holds no artefact of any kind.
void RequireSomeField(const std::string& path, ArtefactKind kind, const google::protobuf::Message& msg) {
  if (msg.ByteSizeLong() == 0)
    throw Error(
        ExitCode::kDataError, path,
        "holds no " + KindName(kind) + ": it parses as an empty message (nothing but white space or comments?)");
}

// The length of the record of field 1 (the header) at the start of a binary message's bytes, or 0
// when they do not start with one.
size_t LeadingHeaderRecord(const char* data, size_t size) {
  google::protobuf::io::CodedInputStream in(reinterpret_cast<const uint8_t*>(data),
                                            static_cast<int>(std::min<size_t>(size, 1 << 20)));
  uint32_t length = 0;
  if (in.ReadTag() != ((1u << 3) | 2u) || !in.ReadVarint32(&length)) return 0;
  const size_t end = static_cast<size_t>(in.CurrentPosition()) + length;
  return end <= size ? end : 0;
}

}  // namespace

void CheckPayloadDigest(const std::string& path, ArtefactKind kind, const Header& header,
                        const google::protobuf::Message& msg) {
  if (header.payload_sha256().empty()) return CheckRecordedDigest(path, kind, header, "");
  CheckRecordedDigest(path, kind, header, ContentDigest(msg));
}

Format ReadArtefactUnsealed(const std::string& path, ArtefactKind kind, google::protobuf::Message* msg) {
  FileBytes file(path);
  const std::string_view bytes = file.view();
  CheckHeader(path, kind, ReadHeader(path, bytes));
  Format format = DetectFormat(bytes);
  ParseAs(path, bytes, format, msg);
  RequireSomeField(path, kind, *msg);
  CheckFields(*msg, path);
  return format;
}

std::string ReadArtefact(const std::string& path, ArtefactKind kind, google::protobuf::Message* msg) {
  FileBytes file(path);
  const std::string_view bytes = file.view();
  Header header = ReadHeader(path, bytes);
  CheckHeader(path, kind, header);
  const Format format = DetectFormat(bytes);
  ParseAs(path, bytes, format, msg);
  RequireSomeField(path, kind, *msg);
  // The header as parsed with the whole message (a damaged file may hold a second one).
  if (const Header* parsed = HeaderOf(*msg)) {
    CheckHeader(path, kind, *parsed);
    header = *parsed;
  }
  // The payload digest over the bytes as read: fmp writes the deterministic serialization, header
  // first, so the bytes after the header's record are what ContentDigest hashes, and a match is
  // that digest. Otherwise (text or JSON, another writer's encoding of the same content, a damaged
  // file) it is computed from the parsed message, which decides.
  std::string digest;
  if (format == Format::kBinary && !header.payload_sha256().empty()) {
    const size_t skip = LeadingHeaderRecord(bytes.data(), bytes.size());
    if (skip > 0) digest = Sha256Hex(bytes.data() + skip, bytes.size() - skip);
  }
  // The field checks over the bytes too (CheckFields on the parsed message when they do not hold).
  const bool fields_ok = format == Format::kBinary &&
                         BinaryFieldsOk(msg->GetDescriptor(), bytes.data(), bytes.size(), MaxMagnitudeOf(kind));
  file.Release();  // the parsed message is all that is needed from here
  if (digest != header.payload_sha256()) digest = ContentDigest(*msg);
  CheckRecordedDigest(path, kind, header, digest);
  ValidateArtefact(kind, *msg, path, fields_ok);
  return digest;
}

namespace {

// The deterministic binary serialization of msg after `room` bytes left free at the front, in one
// allocation of the exact size (a string stream grows it by doubling, copying and zero-filling
// what it has: a fifth of the writing of a 50 MB artefact, and up to three times its size held).
std::string DeterministicBytes(const google::protobuf::Message& msg, size_t room = 0) {
  const size_t size = msg.ByteSizeLong();
  if (size > static_cast<size_t>(INT_MAX))
    throw Error(ExitCode::kInternal, "",
                "internal error: the " + msg.GetTypeName() + " artefact would be " + std::to_string(size) +
                    " bytes, over protobuf's 2 GiB limit");
  std::string bytes(room + size, '\0');
  {
    google::protobuf::io::ArrayOutputStream stream(bytes.data() + room, static_cast<int>(size));
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    msg.SerializeWithCachedSizes(&coded);  // the sizes ByteSizeLong cached
    if (coded.HadError() || static_cast<size_t>(coded.ByteCount()) != size)
      throw std::logic_error("artefact: the serialization is not the size computed for it");
  }
  return bytes;
}

// The length of the header's record at the start of msg's serialization (0 without a header).
// Fields are serialized in field-number order and the header is field 1, so the rest of the
// bytes is the serialization of msg without its header, without copying the message.
size_t HeaderRecordLength(const google::protobuf::Message& msg, std::string_view bytes) {
  if (!HeaderOf(msg)) return 0;
  const size_t length = LeadingHeaderRecord(bytes.data(), bytes.size());
  if (length == 0) throw std::logic_error("artefact: the serialization does not start with the header");
  return length;
}

// The length of a header's record (field 1: its tag, its length, its bytes).
size_t HeaderRecordSize(const Header& header) {
  const size_t size = header.ByteSizeLong();
  return 1 + google::protobuf::io::CodedOutputStream::VarintSize64(size) + size;
}

}  // namespace

std::string ContentDigest(const google::protobuf::Message& msg) {
  const std::string bytes = DeterministicBytes(msg);
  const size_t skip = HeaderRecordLength(msg, bytes);
  return Sha256Hex(bytes.data() + skip, bytes.size() - skip);
}

Header MakeHeader(ArtefactKind kind, const std::string& tool,
                  const std::vector<std::pair<std::string, std::string>>& options) {
  Header h;
  h.set_magic("fmp");
  h.set_kind(kind);
  h.set_schema_version(SchemaVersion(kind));
  h.set_producer(tool);
  h.set_producer_version(FMP_VERSION_STRING);
  for (const auto& [name, value] : options) {
    auto* o = h.add_options();
    o->set_name(name);
    o->set_value(value);
  }
  return h;
}

void AddInput(Header* header, const std::string& role, ArtefactKind kind, const std::string& path,
              const google::protobuf::Message& input) {
  AddInput(header, role, kind, path, ContentDigest(input));
}

void AddInput(Header* header, const std::string& role, ArtefactKind kind, const std::string& path,
              const std::string& input_digest) {
  auto* in = header->add_inputs();
  in->set_role(role);
  in->set_kind(kind);
  in->set_path(path);
  in->set_sha256(input_digest);
}

void CheckLineage(const Header& artefact_header, const std::string& artefact_path, const std::string& role,
                  const google::protobuf::Message& input, const std::string& input_path) {
  CheckLineage(artefact_header, artefact_path, role, ContentDigest(input), input_path);
}

void CheckLineage(const Header& artefact_header, const std::string& artefact_path, const std::string& role,
                  const std::string& digest, const std::string& input_path) {
  for (const auto& in : artefact_header.inputs()) {
    if (in.role() != role) continue;
    if (in.sha256() == digest) return;
    throw Error(ExitCode::kLineageMismatch, artefact_path,
                "was made from a different " + role + " (" + in.sha256().substr(0, 16) + "...) than " + input_path +
                    " (" + digest.substr(0, 16) + "...); rebuild it from " + input_path);
  }
  throw Error(ExitCode::kLineageMismatch, artefact_path,
              "records no " + role + " input, so it cannot be checked against " + input_path);
}

namespace {

// The binary artefact with its header sealed (Seal), from one serialization of msg and no copy
// of the message: the sealed header's record, then the rest of msg's bytes. The payload is
// serialized where it stays, behind room for the sealed record (the digest's 64 hex digits and
// its field's tag and length more than the unsealed one).
std::string SerializeSealedBinary(const google::protobuf::Message& msg) {
  const Header* header = HeaderOf(msg);
  if (!header) return DeterministicBytes(msg);
  Header sealed = *header;
  sealed.set_payload_sha256(std::string(64, '0'));  // a SHA-256 in hex: the sealed record's size
  const size_t sealed_size = HeaderRecordSize(sealed), unsealed_size = HeaderRecordSize(*header);
  const size_t room = sealed_size > unsealed_size ? sealed_size - unsealed_size : 0;
  std::string bytes = DeterministicBytes(msg, room);
  const std::string_view serialized = std::string_view(bytes).substr(room);
  const size_t skip = HeaderRecordLength(msg, serialized);
  sealed.set_payload_sha256(Sha256Hex(serialized.data() + skip, serialized.size() - skip));
  std::string out;
  {
    google::protobuf::io::StringOutputStream stream(&out);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    coded.WriteTag((1u << 3) | 2u);
    coded.WriteVarint32(static_cast<uint32_t>(sealed.ByteSizeLong()));
    sealed.SerializeWithCachedSizes(&coded);
  }
  // The sealed header's record in place of the unsealed one (and the room before it); the payload
  // moves only when the room is not the difference (a header sealed before with another digest).
  bytes.replace(0, room + skip, out);
  return bytes;
}

}  // namespace

namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;

// Whether messages of this type can hold a double or float (in themselves or a sub-message).
bool HoldsNumbers(const Descriptor* d, std::map<const Descriptor*, bool>* memo) {
  auto it = memo->find(d);
  if (it != memo->end()) return it->second;
  (*memo)[d] = false;  // a recursive type is settled by its other fields
  bool holds = false;
  for (int k = 0; k < d->field_count() && !holds; ++k) {
    const FieldDescriptor* f = d->field(k);
    holds = f->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE || f->cpp_type() == FieldDescriptor::CPPTYPE_FLOAT ||
            (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE && HoldsNumbers(f->message_type(), memo));
  }
  return (*memo)[d] = holds;
}

// The fields of a message type that can hold a double or float (HoldsNumbers), listed once per
// type as the walk below first meets it: the walk reads only those.
class NumberFields {
 public:
  const std::vector<const FieldDescriptor*>& Of(const Descriptor* d) {
    for (const auto& [type, fields] : known_)
      if (type == d) return fields;
    std::vector<const FieldDescriptor*> fields;
    for (int k = 0; k < d->field_count(); ++k) {
      const FieldDescriptor* f = d->field(k);
      if (f->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE || f->cpp_type() == FieldDescriptor::CPPTYPE_FLOAT ||
          (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE && HoldsNumbers(f->message_type(), &holds_)))
        fields.push_back(f);
    }
    known_.emplace_back(d, std::move(fields));
    return known_.back().second;
  }

 private:
  std::map<const Descriptor*, bool> holds_;
  std::deque<std::pair<const Descriptor*, std::vector<const FieldDescriptor*>>> known_;  // few types
};

bool AllFiniteIn(const google::protobuf::Message& msg, NumberFields* number_fields) {
  const auto* refl = msg.GetReflection();
  for (const FieldDescriptor* f : number_fields->Of(msg.GetDescriptor())) {
    switch (f->cpp_type()) {
      case FieldDescriptor::CPPTYPE_DOUBLE:
        if (f->is_repeated()) {
          for (double v : refl->GetRepeatedFieldRef<double>(msg, f))
            if (!std::isfinite(v)) return false;
        } else if (!std::isfinite(refl->GetDouble(msg, f))) {
          return false;
        }
        break;
      case FieldDescriptor::CPPTYPE_FLOAT:
        if (f->is_repeated()) {
          for (float v : refl->GetRepeatedFieldRef<float>(msg, f))
            if (!std::isfinite(v)) return false;
        } else if (!std::isfinite(refl->GetFloat(msg, f))) {
          return false;
        }
        break;
      default:  // a message
        if (f->is_repeated()) {
          const int n = refl->FieldSize(msg, f);
          for (int i = 0; i < n; ++i)
            if (!AllFiniteIn(refl->GetRepeatedMessage(msg, f, i), number_fields)) return false;
        } else if (refl->HasField(msg, f) && !AllFiniteIn(refl->GetMessage(msg, f), number_fields)) {
          return false;
        }
        break;
    }
  }
  return true;
}

}  // namespace

bool AllFinite(const google::protobuf::Message& msg) {
  NumberFields number_fields;
  return AllFiniteIn(msg, &number_fields);
}

std::string Serialize(const google::protobuf::Message& msg, Format format) {
  // The fast test first (no field names, message types without numbers skipped); the walk that
  // names the field only when there is one to name.
  const std::string non_finite = AllFinite(msg) ? "" : FirstNonFinite(msg);
  if (!non_finite.empty())
    throw Error(ExitCode::kInternal, "",
                "internal error: refusing to write a non-finite number into the " + msg.GetTypeName() +
                    " artefact: " + non_finite);
  if (format == Format::kBinary) return SerializeSealedBinary(msg);
  std::unique_ptr<google::protobuf::Message> sealed;
  if (HeaderOf(msg)) {
    sealed.reset(msg.New());
    sealed->CopyFrom(msg);
    Seal(sealed.get());
  }
  const google::protobuf::Message& out_msg = sealed ? *sealed : msg;
  std::string out;
  switch (format) {
    case Format::kBinary: {
      google::protobuf::io::StringOutputStream stream(&out);
      google::protobuf::io::CodedOutputStream coded(&stream);
      coded.SetSerializationDeterministic(true);
      out_msg.SerializeToCodedStream(&coded);
      break;
    }
    case Format::kText:
      google::protobuf::TextFormat::PrintToString(out_msg, &out);
      break;
    case Format::kJson: {
      google::protobuf::util::JsonPrintOptions options;
      options.add_whitespace = true;
      options.preserve_proto_field_names = true;
      (void)google::protobuf::util::MessageToJsonString(out_msg, &out, options);
      break;
    }
  }
  return out;
}

void Seal(google::protobuf::Message* msg) {
  const auto* field = HeaderField(*msg);
  if (!field || !msg->GetReflection()->HasField(*msg, field)) return;
  auto* header = dynamic_cast<Header*>(msg->GetReflection()->MutableMessage(msg, field));
  if (header) header->set_payload_sha256(ContentDigest(*msg));
}

namespace {

// The file a path names once every symbolic link on the way is followed (a missing target is
// the file to create), so that -o LINK writes through to its target instead of replacing LINK.
std::string FollowSymlinks(const std::string& path) {
  std::string current = path;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st;
    if (::lstat(current.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return current;
    char target[PATH_MAX];
    ssize_t n = ::readlink(current.c_str(), target, sizeof target - 1);
    if (n < 0) return current;
    target[n] = '\0';
    std::string next = target;
    if (next[0] != '/') {
      size_t slash = current.rfind('/');
      if (slash != std::string::npos) next = current.substr(0, slash + 1) + next;
    }
    current = next;
  }
  throw Error(ExitCode::kIoError, path, "too many levels of symbolic links");
}

// Tests only: seconds to wait with the temporary file written and not yet renamed, so that a
// test can signal the tool in the middle of a write (FMP_TEST_WRITE_DELAY_S).
void TestWriteDelay() {
  const char* env = std::getenv("FMP_TEST_WRITE_DELAY_S");
  if (env && *env) ::sleep(static_cast<unsigned>(std::atoi(env)));
}

void WriteStdout(const std::string& bytes, bool binary) {
  if (binary && isatty(STDOUT_FILENO))
    throw Error(ExitCode::kUsage, "", "refusing to write a binary artefact to a terminal; use -o FILE");
  std::cout.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout))
    throw Error(ExitCode::kIoError, "<stdout>", std::string("write failed: ") + std::strerror(errno));
}

void WriteInPlace(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error(ExitCode::kIoError, path, std::string("cannot open for writing: ") + std::strerror(errno));
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw Error(ExitCode::kIoError, path, "write failed");
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& bytes, bool binary) {
  if (path == "-") return WriteStdout(bytes, binary);
  const std::string target = FollowSymlinks(path);
  // Only a regular file (or a new one) is replaced atomically; a device or a pipe (-o /dev/null,
  // -o /dev/stderr) is written in place, never renamed over.
  struct stat st;
  if (::stat(target.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) return WriteInPlace(target, bytes);
  std::string tmp = target + ".tmp." + std::to_string(::getpid());
  RegisterTemporary(tmp);
  auto fail = [&](const std::string& message) {
    std::remove(tmp.c_str());
    ReleaseTemporary();
    throw Error(ExitCode::kIoError, path, message);
  };
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      int err = errno;
      ReleaseTemporary();
      throw Error(ExitCode::kIoError, path, std::string("cannot create: ") + std::strerror(err));
    }
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) fail("write failed");
  }
  TestWriteDelay();
  if (std::rename(tmp.c_str(), target.c_str()) != 0)
    fail(std::string("cannot rename into place: ") + std::strerror(errno));
  ReleaseTemporary();
}

}  // namespace fmp::io
