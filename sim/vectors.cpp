// Corner and random input vectors: see vectors.h.
#include "sim/vectors.h"

#include <fmt/format.h>

#include <algorithm>

namespace gapps::sim {

namespace {

constexpr uint64_t kMaxCornerVectors = 65536;

uint64_t cornerBudget(uint64_t total) { return std::min<uint64_t>(total / 4, kMaxCornerVectors); }

}  // namespace

std::vector<i128> cornerValues(const InputDecl& in) {
  if (in.type.kind == VType::Bool) return {0, 1};
  ValueType t = in.type.valueType();
  std::vector<i128> out;
  for (i128 v : {t.lo, t.hi, static_cast<i128>(0), static_cast<i128>(1), static_cast<i128>(-1)})
    if (v >= t.lo && v <= t.hi && std::find(out.begin(), out.end(), v) == out.end()) out.push_back(v);
  return out;
}

VectorSource::VectorSource(const std::vector<InputDecl>& inputs, uint64_t seed, uint64_t total)
    : inputs_(inputs), seed_(seed), total_(total) {
  for (const InputDecl& in : inputs_) {
    corners_.push_back(cornerValues(in));
    nonzero_.emplace_back();
    for (i128 v : corners_.back())
      if (v != 0) nonzero_.back().push_back(v);
  }
  // The product, saturating: beyond the budget its exact value does not matter.
  const uint64_t budget = cornerBudget(total);
  uint64_t product = 1;
  for (const auto& c : corners_) product = product > budget ? product : product * c.size();
  if (product <= budget) {
    allCombinations_ = true;
    cornerCount_ = product;
  } else {
    // The all-zero vector, then each input's corners other than 0.
    sweepCount_ = 1;
    for (const auto& c : corners_) sweepCount_ += c.size() - 1;
    cornerCount_ = std::min(total, std::max(sweepCount_, budget));
  }
  if (inputs_.empty()) cornerCount_ = std::min<uint64_t>(total, 1);
}

SplitMix64 VectorSource::rngFor(uint64_t stream, uint64_t k) const {
  // Two rounds of SplitMix64 over (seed, stream, k): neighbouring k give unrelated streams.
  SplitMix64 a(seed_ ^ (stream * 0xd1b54a32d192ed03ULL));
  SplitMix64 b(a.next() ^ k);
  return SplitMix64(b.next());
}

void VectorSource::cornerInto(uint64_t k, std::vector<i128>& out) const {
  const size_t n = inputs_.size();
  if (allCombinations_) {
    // Mixed radix: the first input varies fastest.
    for (size_t i = 0; i < n; ++i) {
      const auto& c = corners_[i];
      out[i] = c[k % c.size()];
      k /= c.size();
    }
    return;
  }
  if (k < sweepCount_) {
    std::fill(out.begin(), out.end(), 0);
    if (k == 0) return;
    --k;
    for (size_t i = 0; i < n; ++i) {
      if (k < nonzero_[i].size()) {
        out[i] = nonzero_[i][k];
        return;
      }
      k -= nonzero_[i].size();
    }
    return;
  }
  SplitMix64 rng = rngFor(1, k);
  for (size_t i = 0; i < n; ++i) out[i] = corners_[i][rng.below(corners_[i].size())];
}

void VectorSource::randomInto(SplitMix64& rng, std::vector<i128>& out) const {
  for (size_t i = 0; i < inputs_.size(); ++i) {
    uint64_t r = rng.next();
    if ((r & 7) == 0) {
      out[i] = corners_[i][rng.below(corners_[i].size())];
      continue;
    }
    const TypeSpec& t = inputs_[i].type;
    if (t.kind == VType::Bool) {
      out[i] = (r >> 8) & 1;
      continue;
    }
    // Declared ranges are full power-of-two ranges: masking is exactly uniform.
    out[i] = fromRaw(rng.next(), t.width, t.isSigned);
  }
}

void VectorSource::at(uint64_t k, std::vector<i128>& out) const {
  out.resize(inputs_.size());
  if (k < cornerCount_) {
    cornerInto(k, out);
    return;
  }
  SplitMix64 rng = rngFor(0, k);
  randomInto(rng, out);
}

void VectorSource::sideAt(uint64_t k, std::vector<i128>& out) const {
  out.resize(inputs_.size());
  SplitMix64 rng = rngFor(2, k);
  randomInto(rng, out);
}

std::string VectorSource::describe() const {
  uint64_t corners = std::min(cornerCount_, total_);
  uint64_t mixed = corners > sweepCount_ ? corners - sweepCount_ : 0;
  std::string how = allCombinations_ ? "all combinations"
                                     : fmt::format("each input alone, then {} random combination{}", mixed,
                                                   mixed == 1 ? "" : "s");
  return fmt::format("{} corner vector{} ({}), {} random (seed {})", corners, corners == 1 ? "" : "s", how,
                     total_ - corners, seed_);
}

}  // namespace gapps::sim
