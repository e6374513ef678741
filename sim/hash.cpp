// Content hashes: see hash.h.
#include "sim/hash.h"

#include <fmt/format.h>

#include <fstream>

namespace gapps::sim {

namespace {

constexpr uint64_t kPrime = 0x100000001b3ULL;

uint64_t mix(uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

void ContentHash::byte(unsigned char c) {
  a_ = (a_ ^ c) * kPrime;
  b_ = (b_ ^ static_cast<unsigned char>((c << 3) | (c >> 5))) * kPrime;
}

ContentHash& ContentHash::add(uint64_t v) {
  for (int i = 0; i < 8; ++i) byte(static_cast<unsigned char>(v >> (8 * i)));
  return *this;
}

ContentHash& ContentHash::add(std::string_view bytes) {
  add(static_cast<uint64_t>(bytes.size()));
  for (char c : bytes) byte(static_cast<unsigned char>(c));
  return *this;
}

bool ContentHash::addFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    add(std::string_view("<unreadable>"));
    return false;
  }
  char buf[1 << 16];
  uint64_t total = 0;
  while (in) {
    in.read(buf, sizeof buf);
    std::streamsize n = in.gcount();
    for (std::streamsize i = 0; i < n; ++i) byte(static_cast<unsigned char>(buf[i]));
    total += static_cast<uint64_t>(n);
  }
  add(total);
  return true;
}

std::string ContentHash::hex() const {
  return fmt::format("{:016x}{:016x}", mix(a_), mix(b_ ^ a_));
}

std::string hashText(std::string_view text) { return ContentHash().add(text).hex(); }

}  // namespace gapps::sim
