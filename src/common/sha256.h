// SHA-256 (FIPS 180-4), for artefact lineage digests. Not for security.
#pragma once

#include <cstddef>
#include <string>

namespace fmp {

// Lower-case hex SHA-256 of the bytes.
std::string Sha256Hex(const std::string& bytes);
std::string Sha256Hex(const char* data, size_t size);

}  // namespace fmp
