// libcrypto's low-level SHA-256 (SHA256_Init/Update/Final), not EVP_Digest: the EVP interface of
// OpenSSL 3 initialises the library and fetches the algorithm from a provider on first use, about
// 2 ms of CPU in every process (reading openssl.cnf, loading the default provider), more than
// hashing a small task's artefacts costs; the low-level functions run the same code (SHA-NI where
// the processor has it) without it. OpenSSL 3 marks them deprecated, not removed.
#define OPENSSL_SUPPRESS_DEPRECATED
#include "common/sha256.h"

#include <openssl/sha.h>

#include <cstdio>
#include <stdexcept>

namespace fmp {

std::string Sha256Hex(const char* data, size_t size) {
  unsigned char digest[SHA256_DIGEST_LENGTH];
  SHA256_CTX ctx;
  // One pass over the caller's bytes: a large artefact is hashed where it lies, not copied.
  if (SHA256_Init(&ctx) != 1 || SHA256_Update(&ctx, data, size) != 1 || SHA256_Final(digest, &ctx) != 1)
    throw std::runtime_error("libcrypto's SHA-256 failed");
  char hex[65];
  for (unsigned int i = 0; i < SHA256_DIGEST_LENGTH; ++i) std::snprintf(hex + 2 * i, 3, "%02x", digest[i]);
  return std::string(hex, 2 * SHA256_DIGEST_LENGTH);
}

std::string Sha256Hex(const std::string& bytes) { return Sha256Hex(bytes.data(), bytes.size()); }

}  // namespace fmp
