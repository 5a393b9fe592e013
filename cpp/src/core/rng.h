// Counter-based random numbers: a sample's value depends only on (seed,
// pixel, sample index), never on which thread draws it, so renders are
// identical for any thread count.
#pragma once
#include <cstdint>

namespace furrow {

inline uint64_t mix64(uint64_t z) {  // SplitMix64 finaliser
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

class Rng {
 public:
  Rng(uint64_t seed, uint64_t stream) : state_(mix64(seed ^ mix64(stream))) {}
  float uniform() {  // [0, 1)
    state_ = mix64(state_);
    return float(state_ >> 40) * (1.0f / 16777216.0f);
  }

 private:
  uint64_t state_;
};

}  // namespace furrow
