// SHA-256 (FIPS 180-4), for artefact lineage digests. Not for security.
#pragma once

#include <cstddef>
#include <string>

namespace fmp {

// Lower-case hex SHA-256 of the bytes: by the processor's SHA extensions where it has them (x86
// SHA-NI, about 1.5 GB/s here), otherwise by the portable code (about 250 MB/s).
std::string Sha256Hex(const std::string& bytes);
std::string Sha256Hex(const char* data, size_t size);

namespace internal {
// The portable code alone, and whether Sha256Hex uses the hardware (for the tests).
std::string Sha256HexPortable(const char* data, size_t size);
bool Sha256UsesHardware();
}  // namespace internal

}  // namespace fmp
