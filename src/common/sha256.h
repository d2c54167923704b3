// SHA-256 digests for artefact lineage and payload integrity, computed by OpenSSL's libcrypto (its
// low-level SHA-256 functions, common/sha256.cc). Not used for security: a digest names content, it
// does not authenticate it.
#pragma once

#include <cstddef>
#include <string>

namespace fmp {

// Lower-case hex SHA-256 of the bytes.
std::string Sha256Hex(const std::string& bytes);
std::string Sha256Hex(const char* data, size_t size);

}  // namespace fmp
