// fmp-pb: look inside any fmp artefact, and convert it between binary, text format and JSON.
//
//   fmp-pb dump FILE [--precision N] [--payload]   text format on stdout (doubles at N significant
//                                         digits; --payload: without the header)
//   fmp-pb header FILE                    the artefact header only
//   fmp-pb summary FILE                   counts and results at a stated precision
//   fmp-pb convert FILE --to FORMAT -o OUT   FORMAT: binary, text or json
//   fmp-pb reseal FILE [-o OUT] [--to FORMAT]  record the digest of a hand-edited artefact
#include <iostream>

#include "common/cli.h"
#include "io/artefact.h"
#include "io/kinds.h"
#include "io/summary.h"
#include "io/task.h"

namespace {

using fmp::Error;
using fmp::ExitCode;

// The kind of the artefact at path (from its header, or --kind), and a message of its type.
std::unique_ptr<google::protobuf::Message> NewMessageFor(const std::string& path, const std::string& kind_opt,
                                                         fmp::v1::Header* header, fmp::v1::ArtefactKind* kind_out) {
  std::string bytes = fmp::io::ReadFileBytes(path);
  *header = fmp::io::ReadHeader(path, bytes);
  fmp::v1::ArtefactKind kind = header->kind();
  if (!kind_opt.empty()) {
    fmp::v1::ArtefactKind forced = fmp::io::KindFromName(kind_opt);
    if (forced == fmp::v1::ARTEFACT_KIND_UNSPECIFIED)
      fmp::UsageError("unknown kind '" + kind_opt + "' for --kind (task, cspace, graph, plan, ...)");
    if (kind != fmp::v1::ARTEFACT_KIND_UNSPECIFIED && kind != forced)
      throw Error(ExitCode::kWrongKind, path,
                  "is a " + fmp::io::KindName(kind) + " artefact, expected a " + kind_opt + " artefact");
    kind = forced;
  }
  if (kind == fmp::v1::ARTEFACT_KIND_UNSPECIFIED) kind = fmp::v1::ARTEFACT_KIND_TASK;  // no header
  auto msg = fmp::io::NewMessageForKind(kind);
  if (!msg)
    throw Error(ExitCode::kWrongKind, path, "artefact kind " + fmp::io::KindName(kind) + " is not known to this build");
  *kind_out = kind;
  return msg;
}

std::unique_ptr<google::protobuf::Message> Load(const std::string& path, const std::string& kind_opt,
                                                fmp::v1::Header* header) {
  fmp::v1::ArtefactKind kind;
  auto msg = NewMessageFor(path, kind_opt, header, &kind);
  fmp::io::ReadArtefact(path, kind, msg.get());
  return msg;
}

fmp::io::Format FormatOf(const std::string& to) {
  if (to == "binary") return fmp::io::Format::kBinary;
  if (to == "text") return fmp::io::Format::kText;
  if (to == "json") return fmp::io::Format::kJson;
  fmp::UsageError("option --to expects binary, text or json, got '" + to + "'");
}

// reseal: the artefact as it is, its payload digest recomputed, written in place (or to -o OUT)
// in its own format (or --to). The readers still validate its structure.
int Reseal(const fmp::Args& args, const std::string& path) {
  fmp::v1::Header header;
  fmp::v1::ArtefactKind kind;
  auto msg = NewMessageFor(path, args.Get("kind"), &header, &kind);
  if (header.kind() == fmp::v1::ARTEFACT_KIND_UNSPECIFIED)
    throw Error(ExitCode::kWrongKind, path,
                "has no header, so no digest to record (a hand-written task needs none; `fmp-pb convert` "
                "gives it a header)");
  fmp::io::Format format = fmp::io::ReadArtefactUnsealed(path, kind, msg.get());
  if (args.Has("to")) format = FormatOf(args.Get("to"));
  const std::string out = args.output() == "-" && path != "-" ? path : args.output();
  fmp::io::WriteFileAtomically(out, fmp::io::Serialize(*msg, format), format == fmp::io::Format::kBinary);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  fmp::ToolSpec spec;
  spec.name = "fmp-pb";
  spec.summary = "Look inside an fmp artefact or convert it between binary, text format and JSON.";
  spec.usage = "dump|header|summary|convert|reseal FILE [options]";
  spec.description =
      "  dump FILE      print the artefact in text format (doubles at --precision digits;\n"
      "                 --payload: without its header, to compare two builds' contents)\n"
      "  header FILE    print only its header\n"
      "  summary FILE   print counts and results (mm at %.6f, rad at %.9f)\n"
      "  convert FILE   write it in --to FORMAT (binary, text, json) to -o OUT\n"
      "  reseal FILE    record the payload digest of an artefact edited by hand on purpose,\n"
      "                 in place (or to -o OUT), in its format (or --to FORMAT); readers still\n"
      "                 validate its structure\n"
      "FILE may be binary, text format or JSON; the kind is read from its header (a file\n"
      "without header is a task).";
  spec.min_positional = 2;
  spec.max_positional = 2;
  spec.has_output = true;
  spec.options = {
      {"precision", 0, "N", "significant digits of doubles in dump (0: exact)", "0"},
      {"payload", 0, "", "dump without the header (producer, options, inputs, digest)", ""},
      {"to", 0, "FORMAT", "output format of convert: binary, text or json", ""},
      {"kind", 0, "KIND", "read FILE as this kind (task, cspace, ...) and check it", ""},
  };
  spec.inputs_of = [](const std::vector<std::string>& pos) {
    return std::vector<std::string>(pos.begin() + 1, pos.end());
  };
  return fmp::RunTool(spec, argc, argv, [](const fmp::Args& args) {
    const std::string& cmd = args.positional()[0];
    const std::string& path = args.positional()[1];
    if (cmd != "dump" && cmd != "header" && cmd != "summary" && cmd != "convert" && cmd != "reseal")
      fmp::UsageError("unknown command '" + cmd + "' (dump, header, summary, convert or reseal)");
    long precision = args.GetInt("precision");
    if (precision < 0 || precision > 17)
      fmp::UsageError("option --precision expects 0..17, got " + std::to_string(precision));
    if (cmd == "reseal") return Reseal(args, path);
    fmp::v1::Header header;
    auto msg = Load(path, args.Get("kind"), &header);
    if (cmd == "header") {
      fmp::io::WriteFileAtomically(args.output(), fmp::io::ToText(header, 0));
      return 0;
    }
    if (cmd == "summary") {
      fmp::v1::ArtefactKind kind =
          header.kind() == fmp::v1::ARTEFACT_KIND_UNSPECIFIED ? fmp::v1::ARTEFACT_KIND_TASK : header.kind();
      fmp::io::WriteFileAtomically(args.output(), fmp::io::Summary(kind, *msg));
      return 0;
    }
    if (cmd == "dump") {
      if (args.Has("payload")) {
        const google::protobuf::FieldDescriptor* field = msg->GetDescriptor()->FindFieldByName("header");
        if (field) msg->GetReflection()->ClearField(msg.get(), field);
      }
      fmp::io::WriteFileAtomically(args.output(), fmp::io::ToText(*msg, int(precision)));
      return 0;
    }
    fmp::io::Format format = FormatOf(args.Get("to"));
    if (header.kind() == fmp::v1::ARTEFACT_KIND_UNSPECIFIED || header.kind() == fmp::v1::ARTEFACT_KIND_TASK) {
      // A task (hand-written, or converted and maybe edited since): validate it, and give it a
      // header so that it can be identified.
      fmp::v1::Task task;
      task.CopyFrom(*msg);
      fmp::io::ValidateTask(task, path);
      if (!task.has_header()) *task.mutable_header() = fmp::io::MakeHeader(fmp::v1::ARTEFACT_KIND_TASK, "fmp-pb", {});
      msg->CopyFrom(task);
    }
    fmp::io::WriteFileAtomically(args.output(), fmp::io::Serialize(*msg, format), format == fmp::io::Format::kBinary);
    return 0;
  });
}
