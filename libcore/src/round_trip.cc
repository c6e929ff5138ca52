// The shortest round-trip text of a double (output_text.h, WriteRoundTrip): the Schubfach
// algorithm (R. Giulietti, "The Schubfach way to render doubles", 2021, and its Java
// reference DoubleToDecimal) for the decimal digits, laid out as std::to_chars lays out its
// shortest form, so that the text is the same, character for character, as to_chars' (a
// test compares them over millions of values). About twice as fast as to_chars here.

#include <charconv>
#include <cstdint>
#include <cstring>

#include "output_text.h"
#include "round_trip_table.h"

namespace manikin::output {

namespace {

using std::uint32_t;
using std::uint64_t;

constexpr int kMantissaBits = 52;
constexpr uint64_t kHiddenBit = uint64_t{1} << kMantissaBits;
constexpr int kMinExponent = -1074;  // of the lowest mantissa bit of a subnormal

// floor(q log10 2), floor(log10(3/4 2^q)) and floor(e log2 10), exact over the double range.
int FloorLog10Pow2(int q) { return static_cast<int>((q * 661971961083LL) >> 41); }
int FloorLog10ThreeQuartersPow2(int q) {
  return static_cast<int>((q * 661971961083LL - 274743187321LL) >> 41);
}
int FloorLog2Pow10(int e) { return static_cast<int>((e * 913124641741LL) >> 38); }

// The 128-bit product (a GCC and Clang extension, hence __extension__).
__extension__ using Uint128 = unsigned __int128;

uint64_t MulHigh(uint64_t a, uint64_t b) { return static_cast<uint64_t>((Uint128{a} * b) >> 64); }

// cp * g / 2^127 rounded to odd (Schubfach's rop).
uint64_t RoundToOdd(const Pow10Entry& g, uint64_t cp) {
  constexpr uint64_t kMask63 = (uint64_t{1} << 63) - 1;
  const uint64_t x1 = MulHigh(g.lo, cp);
  const uint64_t y0 = g.hi * cp;
  const uint64_t y1 = MulHigh(g.hi, cp);
  const uint64_t z = (y0 >> 1) + x1;
  const uint64_t vbp = y1 + (z >> 63);
  return vbp | (((z & kMask63) + kMask63) >> 63);
}

// The shortest decimal f * 10^e in the rounding interval of c * 2^q (a normal double,
// c with its hidden bit), the one nearest c * 2^q, ties to an even f. f may end in zeros.
void ToDecimal(int q, uint64_t c, uint64_t& f, int& e) {
  const uint64_t out = c & 1;  // an odd c excludes the interval's ends
  const uint64_t cb = c << 2, cbr = cb + 2;
  uint64_t cbl;
  int k;
  if (c != kHiddenBit || q == kMinExponent) {
    cbl = cb - 2;
    k = FloorLog10Pow2(q);
  } else {
    cbl = cb - 1;  // a power of two above the subnormals: the interval below is half as wide
    k = FloorLog10ThreeQuartersPow2(q);
  }
  const int h = q + FloorLog2Pow10(-k) + 2;
  const Pow10Entry& g = kPow10Table[k - kPow10TableMinK];
  const uint64_t vb = RoundToOdd(g, cb << h);
  const uint64_t vbl = RoundToOdd(g, cbl << h);
  const uint64_t vbr = RoundToOdd(g, cbr << h);
  const uint64_t s = vb >> 2;
  e = k;
  // One digit fewer, when exactly one of its two neighbours lies in the interval.
  if (s >= 100) {
    const uint64_t sp10 = s / 10 * 10, tp10 = sp10 + 10;
    const bool upin = vbl + out <= sp10 << 2;
    const bool wpin = (tp10 << 2) + out <= vbr;
    if (upin != wpin) {
      f = upin ? sp10 : tp10;
      return;
    }
  }
  // Else s or s + 1: the one in the interval, or the nearer, ties to even.
  const uint64_t t = s + 1;
  const bool uin = vbl + out <= s << 2;
  const bool win = (t << 2) + out <= vbr;
  if (uin != win) {
    f = uin ? s : t;
    return;
  }
  const int64_t cmp = static_cast<int64_t>(vb - ((s + t) << 1));
  f = cmp < 0 || (cmp == 0 && (s & 1) == 0) ? s : t;
}

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

constexpr uint64_t kPow10[18] = {1ULL,
                                 10ULL,
                                 100ULL,
                                 1000ULL,
                                 10000ULL,
                                 100000ULL,
                                 1000000ULL,
                                 10000000ULL,
                                 100000000ULL,
                                 1000000000ULL,
                                 10000000000ULL,
                                 100000000000ULL,
                                 1000000000000ULL,
                                 10000000000000ULL,
                                 100000000000000ULL,
                                 1000000000000000ULL,
                                 10000000000000000ULL,
                                 100000000000000000ULL};

// Eight decimal digits of v < 10^8, with leading zeros.
void WriteEightDigits(char* p, uint32_t v) {
  const uint32_t a = v / 10000, b = v % 10000;
  std::memcpy(p, kDigitPairs + 2 * (a / 100), 2);
  std::memcpy(p + 2, kDigitPairs + 2 * (a % 100), 2);
  std::memcpy(p + 4, kDigitPairs + 2 * (b / 100), 2);
  std::memcpy(p + 6, kDigitPairs + 2 * (b % 100), 2);
}

// f * 10^e (f < 10^17 without trailing zeros, e <= 0) as std::to_chars writes its shortest
// form: fixed when it is no longer than scientific, else d.ddde-XX.
char* WriteDecimal(char* p, uint64_t f, int e) {
  // The 17 digits of f with leading zeros, two at a time; n of them count.
  char d[40];  // and room for the fixed-size copies below
  const uint64_t hi = f / 100000000;
  d[0] = static_cast<char>('0' + hi / 100000000);
  WriteEightDigits(d + 1, static_cast<uint32_t>(hi % 100000000));
  WriteEightDigits(d + 9, static_cast<uint32_t>(f % 100000000));
  int n = (((64 - __builtin_clzll(f)) * 1233) >> 12) + 1;
  if (f < kPow10[n - 1]) --n;
  const char* digits = d + 17 - n;
  // Fixed (fixed-size copies of 17 characters, of which the first ones count): the lengths
  // tie at e = -3 for one digit ("0.001", "1e-03") and at e = -(n + 3) for more.
  if (e >= (n == 1 ? -3 : -(n + 3))) {
    if (n + e > 0) {
      std::memcpy(p, digits, 17);
      p += n + e;
      if (e < 0) {
        *p++ = '.';
        std::memcpy(p, digits + n + e, 17);
        p += -e;
      }
    } else {
      std::memcpy(p, "0.00000", 8);
      p += 2 - (n + e);
      std::memcpy(p, digits, 17);
      p += n;
    }
    return p;
  }
  // Scientific, with at least two exponent digits.
  *p++ = digits[0];
  if (n > 1) {
    *p++ = '.';
    std::memcpy(p, digits + 1, 16);
    p += n - 1;
  }
  int exponent = e + n - 1;
  *p++ = 'e';
  *p++ = exponent < 0 ? '-' : '+';
  if (exponent < 0) exponent = -exponent;
  if (exponent >= 100) {
    *p++ = static_cast<char>('0' + exponent / 100);
    exponent %= 100;
  }
  std::memcpy(p, kDigitPairs + 2 * exponent, 2);
  return p + 2;
}

}  // namespace

char* WriteRoundTrip(char* p, double x) {
  uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  const uint64_t mantissa = bits & (kHiddenBit - 1);
  const int biased = static_cast<int>(bits >> kMantissaBits) & 0x7ff;
  // Zeros here; subnormals, infinities and NaN as to_chars writes them.
  if (biased == 0 || biased == 0x7ff) {
    if ((bits << 1) == 0) {
      if (bits >> 63) *p++ = '-';
      *p++ = '0';
      return p;
    }
    return std::to_chars(p, p + kRoundTripRoom, x).ptr;
  }
  const int q = biased - 1 + kMinExponent;
  const uint64_t c = kHiddenBit | mantissa;
  uint64_t f;
  int e = 0;
  if (q < 0 && q > -53 && ((c >> -q) << -q) == c) {
    f = c >> -q;  // an integer below 2^53: its own digits
  } else {
    ToDecimal(q, c, f, e);
  }
  while (f % 10 == 0) f /= 10, ++e;
  // Trailing zeros before the point: to_chars' rules for large integers (it may print the
  // exact digits of the double rather than the shortest ones padded with zeros).
  if (e > 0) return std::to_chars(p, p + kRoundTripRoom, x).ptr;
  if (bits >> 63) *p++ = '-';
  return WriteDecimal(p, f, e);
}

}  // namespace manikin::output
