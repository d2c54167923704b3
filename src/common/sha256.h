// SHA-256 (FIPS 180-4), for artefact lineage digests. Not for security.
#pragma once

#include <string>

namespace fmp {

// Lower-case hex SHA-256 of the bytes.
std::string Sha256Hex(const std::string& bytes);

}  // namespace fmp
