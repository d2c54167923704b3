// `fmp-pb summary`: a short text summary of any artefact, at a stated precision (%.6f mm and
// %.9f rad), for people and for the golden tests of tests/lit/golden/.
#pragma once

#include <google/protobuf/message.h>

#include <string>

#include "header.pb.h"

namespace fmp::io {

std::string Summary(fmp::v1::ArtefactKind kind, const google::protobuf::Message& msg);

}  // namespace fmp::io
