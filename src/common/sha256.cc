#include "common/sha256.h"

#include <openssl/evp.h>

#include <cstdio>
#include <stdexcept>

namespace fmp {

std::string Sha256Hex(const char* data, size_t size) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  // One call over the caller's bytes: a large artefact is hashed where it lies, not copied.
  if (EVP_Digest(data, size, digest, &length, EVP_sha256(), nullptr) != 1 || length != 32)
    throw std::runtime_error("libcrypto's EVP_Digest(SHA-256) failed");
  char hex[65];
  for (unsigned int i = 0; i < length; ++i) std::snprintf(hex + 2 * i, 3, "%02x", digest[i]);
  return std::string(hex, 64);
}

std::string Sha256Hex(const std::string& bytes) { return Sha256Hex(bytes.data(), bytes.size()); }

}  // namespace fmp
