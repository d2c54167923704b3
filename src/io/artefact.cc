#include "io/artefact.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/text_format.h>
#include <google/protobuf/util/json_util.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include "common/error.h"
#include "common/sha256.h"
#include "fmp_version.h"

namespace fmp::io {

using fmp::v1::ArtefactKind;
using fmp::v1::Header;

uint32_t SchemaVersion(ArtefactKind kind) {
  switch (kind) {
    case fmp::v1::ARTEFACT_KIND_TASK:
    case fmp::v1::ARTEFACT_KIND_CSPACE:
    case fmp::v1::ARTEFACT_KIND_GRAPH:
    case fmp::v1::ARTEFACT_KIND_PLAN:
    case fmp::v1::ARTEFACT_KIND_COMMANDS:
    case fmp::v1::ARTEFACT_KIND_EXECUTION:
      return 1;
    default:
      return 0;
  }
}

std::string KindName(ArtefactKind kind) {
  switch (kind) {
    case fmp::v1::ARTEFACT_KIND_TASK: return "task";
    case fmp::v1::ARTEFACT_KIND_CSPACE: return "cspace";
    case fmp::v1::ARTEFACT_KIND_GRAPH: return "graph";
    case fmp::v1::ARTEFACT_KIND_PLAN: return "plan";
    case fmp::v1::ARTEFACT_KIND_COMMANDS: return "commands";
    case fmp::v1::ARTEFACT_KIND_EXECUTION: return "execution";
    default: return "unspecified (" + std::to_string(int(kind)) + ")";
  }
}

std::string ReadFileBytes(const std::string& path) {
  std::string bytes;
  if (path == "-") {
    bytes.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  } else {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(ExitCode::kIoError, path, std::string("cannot open: ") + std::strerror(errno));
    // A directory opens, and reading it throws from inside the stream buffer (libstdc++).
    struct stat st;
    if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
      throw Error(ExitCode::kIoError, path, std::string("cannot read: ") + std::strerror(EISDIR));
    try {
      bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    } catch (const std::exception& e) {
      throw Error(ExitCode::kIoError, path, std::string("cannot read: ") + e.what());
    }
    if (in.bad()) throw Error(ExitCode::kIoError, path, "cannot read");
  }
  if (bytes.empty()) throw Error(ExitCode::kIoError, path, "file is empty");
  return bytes;
}

namespace {

bool ParseBinaryHeader(const std::string& bytes, Header* header) {
  if (bytes.empty() || static_cast<unsigned char>(bytes[0]) != 0x0a) return false;
  fmp::v1::ArtefactPrefix prefix;
  if (!prefix.ParseFromString(bytes)) return false;
  if (prefix.header().magic() != "fmp") return false;
  *header = prefix.header();
  return true;
}

class Collector : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, int column, const std::string& message) override {
    if (first.empty())
      first = "line " + std::to_string(line + 1) + ", column " + std::to_string(column + 1) +
              ": " + message;
  }
  void AddWarning(int, int, const std::string&) override {}
  std::string first;
};

}  // namespace

Format DetectFormat(const std::string& bytes) {
  Header header;
  if (ParseBinaryHeader(bytes, &header)) return Format::kBinary;
  size_t i = bytes.find_first_not_of(" \t\r\n");
  if (i != std::string::npos && bytes[i] == '{') return Format::kJson;
  return Format::kText;
}

void ParseAs(const std::string& path, const std::string& bytes, Format format,
             google::protobuf::Message* msg) {
  switch (format) {
    case Format::kBinary:
      if (!msg->ParseFromString(bytes))
        throw Error(ExitCode::kDataError, path, "binary " + msg->GetTypeName() + " does not parse");
      return;
    case Format::kJson: {
      auto status = google::protobuf::util::JsonStringToMessage(bytes, msg);
      if (!status.ok())
        throw Error(ExitCode::kDataError, path,
                    "json does not parse as " + msg->GetTypeName() + ": " +
                        std::string(status.message()));
      return;
    }
    case Format::kText: {
      google::protobuf::TextFormat::Parser parser;
      Collector collector;
      parser.RecordErrorsTo(&collector);
      if (!parser.ParseFromString(bytes, msg))
        throw Error(ExitCode::kDataError, path,
                    "text does not parse as " + msg->GetTypeName() + ": " + collector.first);
      return;
    }
  }
}

Header ReadHeader(const std::string& path, const std::string& bytes) {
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
    auto status = google::protobuf::util::JsonStringToMessage(bytes, &prefix, options);
    if (!status.ok())
      throw Error(ExitCode::kDataError, path, "json does not parse: " + std::string(status.message()));
  } else {
    google::protobuf::TextFormat::Parser parser;
    Collector collector;
    parser.RecordErrorsTo(&collector);
    parser.AllowUnknownField(true);
    if (!parser.ParseFromString(bytes, &prefix))
      throw Error(ExitCode::kDataError, path, "text does not parse: " + collector.first);
  }
  return prefix.header();
}

void ReadArtefact(const std::string& path, ArtefactKind kind, google::protobuf::Message* msg) {
  std::string bytes = ReadFileBytes(path);
  Header header = ReadHeader(path, bytes);
  if (header.kind() == fmp::v1::ARTEFACT_KIND_UNSPECIFIED && kind != fmp::v1::ARTEFACT_KIND_TASK) {
    throw Error(ExitCode::kWrongKind, path,
                "not an fmp artefact (no header); expected a " + KindName(kind) + " artefact");
  }
  if (header.kind() != fmp::v1::ARTEFACT_KIND_UNSPECIFIED) {
    if (header.magic() != "fmp")
      throw Error(ExitCode::kWrongKind, path, "header magic is '" + header.magic() + "', not 'fmp'");
    if (header.kind() != kind)
      throw Error(ExitCode::kWrongKind, path,
                  "is a " + KindName(header.kind()) + " artefact" +
                      (header.producer().empty() ? "" : " (made by " + header.producer() + ")") +
                      ", expected a " + KindName(kind) + " artefact");
    if (header.schema_version() != SchemaVersion(kind))
      throw Error(ExitCode::kWrongKind, path,
                  KindName(kind) + " schema version " + std::to_string(header.schema_version()) +
                      " is not the supported version " + std::to_string(SchemaVersion(kind)));
  }
  ParseAs(path, bytes, DetectFormat(bytes), msg);
}

std::string ContentDigest(const google::protobuf::Message& msg) {
  std::unique_ptr<google::protobuf::Message> copy(msg.New());
  copy->CopyFrom(msg);
  const auto* field = copy->GetDescriptor()->FindFieldByNumber(1);
  if (field && field->message_type() &&
      field->message_type()->full_name() == fmp::v1::Header::descriptor()->full_name())
    copy->GetReflection()->ClearField(copy.get(), field);
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream stream(&bytes);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    copy->SerializeToCodedStream(&coded);
  }
  return Sha256Hex(bytes);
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
  auto* in = header->add_inputs();
  in->set_role(role);
  in->set_kind(kind);
  in->set_path(path);
  in->set_sha256(ContentDigest(input));
}

void CheckLineage(const Header& artefact_header, const std::string& artefact_path,
                  const std::string& role, const google::protobuf::Message& input,
                  const std::string& input_path) {
  std::string digest = ContentDigest(input);
  for (const auto& in : artefact_header.inputs()) {
    if (in.role() != role) continue;
    if (in.sha256() == digest) return;
    throw Error(ExitCode::kLineageMismatch, artefact_path,
                "was made from a different " + role + " (" + in.sha256().substr(0, 16) +
                    "...) than " + input_path + " (" + digest.substr(0, 16) +
                    "...); rebuild it from " + input_path);
  }
  throw Error(ExitCode::kLineageMismatch, artefact_path,
              "records no " + role + " input, so it cannot be checked against " + input_path);
}

std::string Serialize(const google::protobuf::Message& msg, Format format) {
  std::string out;
  switch (format) {
    case Format::kBinary: {
      google::protobuf::io::StringOutputStream stream(&out);
      google::protobuf::io::CodedOutputStream coded(&stream);
      coded.SetSerializationDeterministic(true);
      msg.SerializeToCodedStream(&coded);
      break;
    }
    case Format::kText:
      google::protobuf::TextFormat::PrintToString(msg, &out);
      break;
    case Format::kJson: {
      google::protobuf::util::JsonPrintOptions options;
      options.add_whitespace = true;
      options.preserve_proto_field_names = true;
      (void)google::protobuf::util::MessageToJsonString(msg, &out, options);
      break;
    }
  }
  return out;
}

void WriteFileAtomically(const std::string& path, const std::string& bytes, bool binary) {
  if (path == "-") {
    if (binary && isatty(STDOUT_FILENO))
      throw Error(ExitCode::kUsage, "", "refusing to write a binary artefact to a terminal; use -o FILE");
    std::cout.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    std::cout.flush();
    if (!std::cout) throw Error(ExitCode::kIoError, "<stdout>", "write failed");
    return;
  }
  // Only a regular file (or a new one) is replaced atomically; a device or a pipe (-o /dev/null,
  // -o /dev/stderr) is written in place, never renamed over.
  struct stat st;
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    std::ofstream out(path, std::ios::binary);
    if (!out) throw Error(ExitCode::kIoError, path, std::string("cannot open for writing: ") + std::strerror(errno));
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) throw Error(ExitCode::kIoError, path, "write failed");
    return;
  }
  std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(ExitCode::kIoError, path, std::string("cannot create: ") + std::strerror(errno));
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      throw Error(ExitCode::kIoError, path, "write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    int err = errno;
    std::remove(tmp.c_str());
    throw Error(ExitCode::kIoError, path, std::string("cannot rename into place: ") + std::strerror(err));
  }
}

}  // namespace fmp::io
