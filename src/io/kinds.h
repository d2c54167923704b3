// The message type of each artefact kind, and text output at a stated precision (for goldens).
#pragma once

#include <google/protobuf/message.h>

#include <memory>
#include <string>

#include "header.pb.h"

namespace fmp::io {

// A new, empty message of the kind's type; nullptr for a kind this build does not know.
std::unique_ptr<google::protobuf::Message> NewMessageForKind(fmp::v1::ArtefactKind kind);

// Kind from its name ("task", "cspace", ...); UNSPECIFIED if unknown.
fmp::v1::ArtefactKind KindFromName(const std::string& name);

// Text format with every double printed as %.<significant_digits>g (0: shortest exact form).
std::string ToText(const google::protobuf::Message& msg, int significant_digits);

}  // namespace fmp::io
