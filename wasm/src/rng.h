// Counter-based random numbers: every value is a pure function of (seed,
// frame, sample, index), so a sample's noise does not depend on which worker
// draws it or in which order, and the same bits come out natively and in wasm.
// Only integer arithmetic and + * on doubles: no libm, so no last-bit
// differences between glibc and musl either.
#ifndef MOCON_RNG_H_
#define MOCON_RNG_H_

#include <cstdint>

namespace mocon {

// splitmix64's finaliser: a bijective 64-bit mix with good avalanche.
inline uint64_t mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

inline uint64_t counter_hash(uint64_t seed, uint64_t frame, uint64_t sample, uint64_t index) {
  uint64_t h = mix64(seed + 0x9e3779b97f4a7c15ULL);
  h = mix64(h ^ (frame + 0x632be59bd9b4e019ULL));
  h = mix64(h ^ (sample + 0x8cb92ba72f3d8dd7ULL));
  return mix64(h ^ index);
}

// Uniform in [0, 1) from the top 53 bits.
inline double unit_double(uint64_t bits) { return (double)(bits >> 11) * (1.0 / 9007199254740992.0); }

// Standard normal, approximated by the sum of 12 uniforms minus 6 (mean 0,
// variance 1, tails cut at +-6): exact arithmetic, identical on every target.
inline double counter_normal(uint64_t seed, uint64_t frame, uint64_t sample, uint64_t dim) {
  double s = 0;
  for (uint64_t k = 0; k < 12; k++) s += unit_double(counter_hash(seed, frame, sample, dim * 12 + k));
  return s - 6.0;
}

}  // namespace mocon

#endif  // MOCON_RNG_H_
