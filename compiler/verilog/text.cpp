// Verilog text helpers: see text.h.
#include "verilog/text.h"

#include <fmt/format.h>

#include <algorithm>

namespace gapps::vlog {

i128 lowMask(int w) { return w >= 126 ? ~static_cast<i128>(0) : pow2(w) - 1; }

uint64_t rangeMask(int lo, int hi) {
  uint64_t upto = hi >= 63 ? ~0ULL : (1ULL << (hi + 1)) - 1;
  return upto & ~((1ULL << lo) - 1);
}

std::string valueLit(i128 v, int w) {
  if (v < 0) return fmt::format("(-{}'d{})", w, toString(-v));
  return fmt::format("{}'d{}", w, toString(v));
}

std::string constBits(i128 v, int hi, int lo) {
  int w = hi - lo + 1;
  if (lo == 0 && ((v < 0 && v >= -pow2(w - 1)) || (v >= 0 && v <= lowMask(w)))) return valueLit(v, w);
  i128 seg = (v >> std::min(lo, 126)) & lowMask(w);
  return fmt::format("{}'d{}", w, toString(seg));
}

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    unsigned char u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      out += fmt::format("\\x{:02x}", u);
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string decl(int width, bool isSigned, bool scalar) {
  std::string s = isSigned ? "signed " : "";
  if (!scalar) s += fmt::format("[{}:0] ", width - 1);
  return s;
}

}  // namespace gapps::vlog
