// Exact integers for Rex values and ranges.
//
// Every Rex value fits in 64 bits (signed or unsigned: the compiler rejects wider
// ranges), so an __int128 holds any value and any sum or difference of two values
// exactly. Products and shifts of ranges are computed with overflow checks.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace gapps {

using i128 = __int128;

std::string toString(i128 v);
// Parses a decimal integer with optional sign; nullopt if not a number or
// outside [-2^126, 2^126].
std::optional<i128> parseDecimal(const std::string& s);

// Two's complement width: the smallest N (1..127) with v representable.
int signedWidth(i128 lo, i128 hi);
int unsignedWidth(i128 hi);

inline i128 pow2(int n) { return static_cast<i128>(1) << n; }

// Reduces v modulo 2^width into a signed or unsigned type of that width.
i128 wrapTo(i128 v, int width, bool isSigned);

// Multiplication and left shift with overflow detection (false on overflow).
bool mulChecked(i128 a, i128 b, i128* out);
bool shlChecked(i128 a, int k, i128* out);

}  // namespace gapps
