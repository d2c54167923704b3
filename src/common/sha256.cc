#include "common/sha256.h"

#include <cstdint>
#include <cstdio>

#if defined(__x86_64__)
#include <cpuid.h>
#include <immintrin.h>
#endif

namespace fmp {
namespace {

constexpr uint32_t kK[64] = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
    0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
    0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
    0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
    0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
    0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
    0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
    0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};

inline uint32_t Rotr(uint32_t x, int n) { return (x >> n) | (x << (32 - n)); }

void Block(uint32_t h[8], const unsigned char* p) {
  uint32_t w[64];
  for (int i = 0; i < 16; ++i)
    w[i] = (uint32_t(p[4 * i]) << 24) | (uint32_t(p[4 * i + 1]) << 16) |
           (uint32_t(p[4 * i + 2]) << 8) | uint32_t(p[4 * i + 3]);
  for (int i = 16; i < 64; ++i) {
    uint32_t s0 = Rotr(w[i - 15], 7) ^ Rotr(w[i - 15], 18) ^ (w[i - 15] >> 3);
    uint32_t s1 = Rotr(w[i - 2], 17) ^ Rotr(w[i - 2], 19) ^ (w[i - 2] >> 10);
    w[i] = w[i - 16] + s0 + w[i - 7] + s1;
  }
  uint32_t a = h[0], b = h[1], c = h[2], d = h[3], e = h[4], f = h[5], g = h[6], hh = h[7];
  for (int i = 0; i < 64; ++i) {
    uint32_t s1 = Rotr(e, 6) ^ Rotr(e, 11) ^ Rotr(e, 25);
    uint32_t ch = (e & f) ^ (~e & g);
    uint32_t t1 = hh + s1 + ch + kK[i] + w[i];
    uint32_t s0 = Rotr(a, 2) ^ Rotr(a, 13) ^ Rotr(a, 22);
    uint32_t maj = (a & b) ^ (a & c) ^ (b & c);
    uint32_t t2 = s0 + maj;
    hh = g; g = f; f = e; e = d + t1; d = c; c = b; b = a; a = t1 + t2;
  }
  h[0] += a; h[1] += b; h[2] += c; h[3] += d; h[4] += e; h[5] += f; h[6] += g; h[7] += hh;
}

void Blocks(uint32_t h[8], const unsigned char* p, size_t blocks) {
  for (size_t b = 0; b < blocks; ++b) Block(h, p + 64 * b);
}

#if defined(__x86_64__)
// The same blocks by the x86 SHA extensions (SHA-NI: sha256rnds2 does two rounds, sha256msg1 and
// sha256msg2 the message schedule), four rounds per 128-bit group of schedule words:
//   X[g] = W[4g .. 4g+3];  X[g] = msg2(msg1(X[g-4], X[g-3]) + W[4g-7 .. 4g-4], X[g-1]) for g >= 4.
// The state is kept as (A, B, E, F) and (C, D, G, H), as sha256rnds2 wants it.
__attribute__((target("sha,sse4.1,ssse3"))) void BlocksShaNi(uint32_t h[8], const unsigned char* p, size_t blocks) {
  const __m128i kByteSwap = _mm_set_epi64x(0x0c0d0e0f08090a0bULL, 0x0405060700010203ULL);
  __m128i tmp = _mm_loadu_si128(reinterpret_cast<const __m128i*>(&h[0]));  // A B C D (lane 0 first)
  __m128i state1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(&h[4]));  // E F G H
  tmp = _mm_shuffle_epi32(tmp, 0xB1);
  state1 = _mm_shuffle_epi32(state1, 0x1B);
  __m128i state0 = _mm_alignr_epi8(tmp, state1, 8);  // A B E F
  state1 = _mm_blend_epi16(state1, tmp, 0xF0);        // C D G H
  for (size_t b = 0; b < blocks; ++b, p += 64) {
    const __m128i save0 = state0, save1 = state1;
    __m128i x[16];
    for (int g = 0; g < 16; ++g) {
      if (g < 4) {
        x[g] = _mm_shuffle_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16 * g)), kByteSwap);
      } else {
        const __m128i w7 = _mm_alignr_epi8(x[g - 1], x[g - 2], 4);
        x[g] = _mm_sha256msg2_epu32(_mm_add_epi32(_mm_sha256msg1_epu32(x[g - 4], x[g - 3]), w7), x[g - 1]);
      }
      __m128i msg = _mm_add_epi32(x[g], _mm_loadu_si128(reinterpret_cast<const __m128i*>(&kK[4 * g])));
      state1 = _mm_sha256rnds2_epu32(state1, state0, msg);
      msg = _mm_shuffle_epi32(msg, 0x0E);
      state0 = _mm_sha256rnds2_epu32(state0, state1, msg);
    }
    state0 = _mm_add_epi32(state0, save0);
    state1 = _mm_add_epi32(state1, save1);
  }
  tmp = _mm_shuffle_epi32(state0, 0x1B);
  state1 = _mm_shuffle_epi32(state1, 0xB1);
  state0 = _mm_blend_epi16(tmp, state1, 0xF0);  // A B C D
  state1 = _mm_alignr_epi8(state1, tmp, 8);     // E F G H
  _mm_storeu_si128(reinterpret_cast<__m128i*>(&h[0]), state0);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(&h[4]), state1);
}

bool HasShaNi() {
  unsigned a, b, c, d;
  if (!__get_cpuid(1, &a, &b, &c, &d) || !(c & bit_SSSE3) || !(c & bit_SSE4_1)) return false;
  if (!__get_cpuid_count(7, 0, &a, &b, &c, &d)) return false;
  return (b & bit_SHA) != 0;
}
#endif

using BlocksFunction = void (*)(uint32_t h[8], const unsigned char* p, size_t blocks);

BlocksFunction Fastest() {
#if defined(__x86_64__)
  static const bool sha_ni = HasShaNi();
  if (sha_ni) return BlocksShaNi;
#endif
  return Blocks;
}

std::string Digest(BlocksFunction blocks, const char* data, size_t size) {
  uint32_t h[8] = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                   0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  // Whole blocks straight from the input; the padded tail (one or two blocks) apart, so that a
  // large artefact is not copied to be hashed.
  const size_t whole = size - size % 64;
  blocks(h, reinterpret_cast<const unsigned char*>(data), whole / 64);
  std::string tail(data + whole, size - whole);
  uint64_t bit_len = uint64_t(size) * 8;
  tail.push_back(char(0x80));
  while (tail.size() % 64 != 56) tail.push_back('\0');
  for (int i = 7; i >= 0; --i) tail.push_back(char((bit_len >> (8 * i)) & 0xff));
  blocks(h, reinterpret_cast<const unsigned char*>(tail.data()), tail.size() / 64);
  char out[65];
  for (int i = 0; i < 8; ++i) std::snprintf(out + 8 * i, 9, "%08x", h[i]);
  return std::string(out, 64);
}

}  // namespace

std::string Sha256Hex(const char* data, size_t size) { return Digest(Fastest(), data, size); }

namespace internal {
std::string Sha256HexPortable(const char* data, size_t size) { return Digest(Blocks, data, size); }
bool Sha256UsesHardware() { return Fastest() != Blocks; }
}  // namespace internal

std::string Sha256Hex(const std::string& bytes) { return Sha256Hex(bytes.data(), bytes.size()); }

}  // namespace fmp
