// Input vectors for co-simulation and test benches: corner values first, then
// random vectors from a seed. Deterministic: the same inputs, seed and count
// give the same sequence on every machine (no std distributions).
//
// Corners of an input: bool {false, true}; an integer type its minimum, its
// maximum, 0, 1 and -1 where they are in range (duplicates dropped). When the
// product of the corner counts is within the corner budget (a quarter of the
// vectors, at most 65,536), every combination is driven; otherwise each input
// sweeps its corners with the others at 0, and random combinations of corner
// values fill the budget. Random vectors then draw each input uniformly from its
// declared range, or (one time in eight) from its corners.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ir/module.h"

namespace gapps::sim {

// SplitMix64 (Steele, Lea, Flood 2014): one 64-bit state, full period, and
// fast; enough for test vectors.
class SplitMix64 {
public:
  explicit SplitMix64(uint64_t seed) : s_(seed) {}
  // Inline: a dozen instructions, called once or twice per input of every
  // co-simulation vector; inlined, generating the vectors fell from 22% to 16%
  // of the diff_drive loop's time (perf). The sequence is unchanged.
  uint64_t next() {
    uint64_t z = (s_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  // Uniform in [0, n), n > 0 (multiply-shift; the bias is below 2^-32 for the n used here).
  uint64_t below(uint64_t n) { return static_cast<uint64_t>((static_cast<unsigned __int128>(next()) * n) >> 64); }

private:
  uint64_t s_;
};

// The corner values of one input, in the order listed above.
std::vector<i128> cornerValues(const InputDecl& in);

class VectorSource {
public:
  VectorSource(const std::vector<InputDecl>& inputs, uint64_t seed, uint64_t total);

  // Vector k (one value per input, bools 0/1) into out (resized). Random
  // access: every vector is a function of (seed, k) alone, so threads can
  // generate parts of the sequence independently. Beyond `total` vectors the
  // sequence goes on with random ones.
  void at(uint64_t k, std::vector<i128>& out) const;
  // Random vector k of a separate stream (reset cycles use it).
  void sideAt(uint64_t k, std::vector<i128>& out) const;
  // Sequential conveniences: at(0), at(1), ... and sideAt(0), sideAt(1), ...
  void next(std::vector<i128>& out) { at(index_++, out); }
  void side(std::vector<i128>& out) { sideAt(sideIndex_++, out); }

  uint64_t cornerCount() const { return cornerCount_; }
  bool allCombinations() const { return allCombinations_; }
  // One line for reports: "16200 corner vectors (all combinations), 83800 random (seed 1)".
  std::string describe() const;

private:
  void randomInto(SplitMix64& rng, std::vector<i128>& out) const;
  void cornerInto(uint64_t k, std::vector<i128>& out) const;
  // The generator of vector k of a stream: seeded by a mix of (seed, stream, k).
  SplitMix64 rngFor(uint64_t stream, uint64_t k) const;

  std::vector<InputDecl> inputs_;
  std::vector<std::vector<i128>> corners_;
  uint64_t seed_, total_;
  uint64_t cornerCount_ = 0;
  uint64_t sweepCount_ = 0;  // when not all combinations: the one-input-at-a-time prefix
  bool allCombinations_ = false;
  std::vector<std::vector<i128>> nonzero_;  // per input: its corners other than 0, for the sweep
  uint64_t index_ = 0, sideIndex_ = 0;
};

// Raw bits of value v in a port of `width` bits (two's complement, masked).
inline uint64_t rawBits(i128 v, int width) {
  uint64_t u = static_cast<uint64_t>(v);
  return width >= 64 ? u : u & ((uint64_t{1} << width) - 1);
}
// The value of raw bits of a port: sign-extended when signed.
inline i128 fromRaw(uint64_t raw, int width, bool isSigned) {
  if (width < 64) raw &= (uint64_t{1} << width) - 1;
  if (!isSigned) return static_cast<i128>(raw);
  if (width >= 64) return static_cast<i128>(static_cast<int64_t>(raw));
  uint64_t sign = uint64_t{1} << (width - 1);
  return static_cast<i128>(static_cast<int64_t>((raw ^ sign) - sign));
}

}  // namespace gapps::sim
