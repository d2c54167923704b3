#include "io/kinds.h"

#include <google/protobuf/text_format.h>

#include <cstdio>

#include "commands.pb.h"
#include "common/error.h"
#include "cspace.pb.h"
#include "graph.pb.h"
#include "io/artefact.h"
#include "plan.pb.h"
#include "task.pb.h"
#include "trace.pb.h"

namespace fmp::io {

std::unique_ptr<google::protobuf::Message> NewMessageForKind(fmp::v1::ArtefactKind kind) {
  switch (kind) {
    case fmp::v1::ARTEFACT_KIND_TASK:
      return std::make_unique<fmp::v1::Task>();
    case fmp::v1::ARTEFACT_KIND_CSPACE:
      return std::make_unique<fmp::v1::CSpace>();
    case fmp::v1::ARTEFACT_KIND_GRAPH:
      return std::make_unique<fmp::v1::Graph>();
    case fmp::v1::ARTEFACT_KIND_PLAN:
      return std::make_unique<fmp::v1::Plan>();
    case fmp::v1::ARTEFACT_KIND_COMMANDS:
      return std::make_unique<fmp::v1::Commands>();
    case fmp::v1::ARTEFACT_KIND_TRACE:
      return std::make_unique<fmp::v1::Trace>();
    default:
      return nullptr;
  }
}

fmp::v1::ArtefactKind KindFromName(const std::string& name) {
  for (int k = 1; fmp::v1::ArtefactKind_IsValid(k); ++k)
    if (KindName(static_cast<fmp::v1::ArtefactKind>(k)) == name) return static_cast<fmp::v1::ArtefactKind>(k);
  return fmp::v1::ARTEFACT_KIND_UNSPECIFIED;
}

namespace {
class PrecisionPrinter : public google::protobuf::TextFormat::FastFieldValuePrinter {
 public:
  explicit PrecisionPrinter(int digits) : digits_(digits) {}
  void PrintDouble(double val, google::protobuf::TextFormat::BaseTextGenerator* gen) const override {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits_, val);
    // Print -0 as 0 so that goldens do not depend on the sign of a zero.
    if (std::string(buf) == "-0") buf[0] = '0', buf[1] = '\0';
    gen->PrintString(buf);
  }
  void PrintFloat(float val, google::protobuf::TextFormat::BaseTextGenerator* gen) const override {
    PrintDouble(val, gen);
  }

 private:
  int digits_;
};
}  // namespace

std::string ToText(const google::protobuf::Message& msg, int significant_digits) {
  google::protobuf::TextFormat::Printer printer;
  if (significant_digits > 0) printer.SetDefaultFieldValuePrinter(new PrecisionPrinter(significant_digits));
  std::string out;
  printer.PrintToString(msg, &out);
  return out;
}

}  // namespace fmp::io
