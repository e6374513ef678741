// Content hashes for the co-simulation model cache (cmd_cosim.cpp) and for the
// harness's check that a model was built from the Verilog it is told about.
//
// Two independent 64-bit FNV-1a lanes (different offset bases, the second lane
// fed each byte rotated) finished by a SplitMix64 mix: 128 bits, deterministic
// across runs and machines. Not cryptographic: it guards a cache against
// accidental reuse, not against an adversary. Each add() is length-prefixed, so
// ("ab","c") and ("a","bc") hash differently. Cost: O(bytes), about 1 GB/s.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace gapps::sim {

class ContentHash {
public:
  ContentHash& add(std::string_view bytes);
  ContentHash& add(uint64_t v);
  // Adds a file's bytes; false (and nothing added but a marker) when it cannot be read.
  bool addFile(const std::string& path);
  // 32 lowercase hex digits.
  std::string hex() const;

private:
  void byte(unsigned char c);
  uint64_t a_ = 0xcbf29ce484222325ULL;
  uint64_t b_ = 0x84222325cbf29ce4ULL;
};

// The hash of one text: ContentHash().add(text).hex().
std::string hashText(std::string_view text);

}  // namespace gapps::sim
