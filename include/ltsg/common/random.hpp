// SPDX-License-Identifier: MIT
// Deterministic random numbers (SPEC §2): xoshiro256** seeded by SplitMix64 from
// (master seed, run index), and our own normal sampler, identical on every standard library.
#pragma once

#include <cstdint>

namespace ltsg {

/// xoshiro256** (Blackman, Vigna 2018). Copyable; one per run.
class Random {
 public:
  /// Seeds the stream of run `run_index` under `master_seed`; distinct pairs give distinct streams.
  Random(std::uint64_t master_seed, std::uint64_t run_index);

  std::uint64_t NextU64();
  /// Uniform in [0, 1) with 53 random bits.
  double Uniform();
  /// Standard normal by the Box-Muller transform (pairs, second value cached).
  double Normal();

 private:
  std::uint64_t s_[4] = {};
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace ltsg
