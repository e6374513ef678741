// Exact integers: see int128.h.
#include "support/int128.h"

#include <algorithm>

namespace gapps {

std::string toString(i128 v) {
  if (v == 0) return "0";
  bool neg = v < 0;
  // Negate through unsigned so that the minimum value is handled.
  unsigned __int128 u = neg ? -static_cast<unsigned __int128>(v) : static_cast<unsigned __int128>(v);
  std::string s;
  while (u > 0) {
    s.push_back(static_cast<char>('0' + static_cast<int>(u % 10)));
    u /= 10;
  }
  if (neg) s.push_back('-');
  std::reverse(s.begin(), s.end());
  return s;
}

std::optional<i128> parseDecimal(const std::string& s) {
  size_t i = 0;
  bool neg = false;
  if (i < s.size() && (s[i] == '-' || s[i] == '+')) neg = s[i++] == '-';
  if (i >= s.size()) return std::nullopt;
  i128 v = 0;
  const i128 limit = pow2(126);
  for (; i < s.size(); ++i) {
    if (s[i] < '0' || s[i] > '9') return std::nullopt;
    int d = s[i] - '0';
    if (v > (limit - d) / 10) return std::nullopt;  // checked before the step: v * 10 must not overflow
    v = v * 10 + d;
  }
  return neg ? -v : v;
}

// Bits of a non-negative value (0 for 0), by counting leading zeros: O(1). The
// widths are computed for every node the simplifier makes; a loop over n was 6%
// of a large reduction.
static int bitLength(i128 v) {
  const auto u = static_cast<unsigned __int128>(v);
  const auto high = static_cast<uint64_t>(u >> 64), low = static_cast<uint64_t>(u);
  if (high) return 128 - __builtin_clzll(high);
  return low ? 64 - __builtin_clzll(low) : 0;
}

// The smallest n >= 1 with -2^(n-1) <= lo and hi <= 2^(n-1) - 1, at most 127.
int signedWidth(i128 lo, i128 hi) {
  int n = 1;
  if (hi >= 0) n = std::max(n, bitLength(hi) + 1);
  if (lo < 0) n = std::max(n, bitLength(~lo) + 1);  // ~lo = -lo - 1 >= 0
  return std::min(n, 127);
}

// The smallest n >= 1 with hi <= 2^n - 1, at most 127.
int unsignedWidth(i128 hi) { return std::min(std::max(1, bitLength(hi)), 127); }

i128 wrapTo(i128 v, int width, bool isSigned) {
  unsigned __int128 mask = (static_cast<unsigned __int128>(1) << width) - 1;
  unsigned __int128 u = static_cast<unsigned __int128>(v) & mask;
  if (isSigned && width > 0 && (u >> (width - 1)) & 1) return static_cast<i128>(u) - pow2(width);
  return static_cast<i128>(u);
}

bool mulChecked(i128 a, i128 b, i128* out) { return !__builtin_mul_overflow(a, b, out); }

bool shlChecked(i128 a, int k, i128* out) {
  if (k >= 126) {
    *out = 0;
    return a == 0;
  }
  return mulChecked(a, pow2(k), out);
}

}  // namespace gapps
