#pragma once
// Channel frequency class (CFC) filters of SAE J211/1 (Appendix C) for time histories
// sampled on a uniform grid (docs/theory/injury.md, "Filters").
//
// The filter is a 2nd-order Butterworth low-pass designed by the bilinear transform and run
// forward and then backward over the signal, so the result has no phase shift and the
// magnitude of a 4th-order filter:
//   wd = 2 pi CFC k,  wa = tan(wd T / 2),  D = 1 + sqrt(2) wa + wa^2
//   a0 = wa^2 / D,  a1 = 2 a0,  a2 = a0,  b1 = -2 (wa^2 - 1) / D,  b2 = (-1 + sqrt(2) wa - wa^2) /
//   D y[i] = a0 x[i] + a1 x[i-1] + a2 x[i-2] + b1 y[i-1] + b2 y[i-2]
// with T the sample interval and k the design constant: 2.0775 in SAE J211/1 (the default),
// 1.25 * 5/3 = 2.0833 in ISO 6487. The combined gain at frequency f is
//   |H(f)| = 1 / (1 + (tan(pi f T) / wa)^4),
// about -0.45 dB at f = CFC and -3 dB at f = 1.66 CFC (J211's corridor).
//
// End treatment: before each pass the signal is extended at both ends by its point
// reflection (x[-j] = 2 x[0] - x[j], and the same at the end) over `padding` samples, so the
// filter starts from the signal's level and slope instead of from zero; the padding is
// dropped afterwards. This is the treatment ISO 6487 Annex A recommends for data that do not
// start and end at rest (a pre-time-zero record is better when there is one).

#include <span>
#include <string>
#include <vector>

namespace manikin::injury {

inline constexpr double kCfcDesignConstantJ211 = 2.0775;  // SAE J211/1 (2014) Appendix C
inline constexpr double kCfcDesignConstantIso6487 = 1.25 * 5.0 / 3.0;  // ISO 6487 (2015) Annex A

struct CfcFilterOptions {
  double design_constant = kCfcDesignConstantJ211;  // [-] k above
  double padding_time = 0.01;  // [s] length of each end's reflection (capped at the signal's)
};

// The class number of a deck FILTER value ("CFC60" -> 60, ..., "NONE" or "" -> 0); -1 for
// anything else.
int CfcClassOf(const std::string& filter);

// The filter coefficients {a0, a1, a2, b1, b2} for class `cfc` at sample interval dt [s].
// Throws std::invalid_argument unless cfc > 0, dt > 0 and the design frequency lies below
// the Nyquist frequency (wd dt < pi).
std::vector<double> CfcCoefficients(double cfc, double dt,
                                    double design_constant = kCfcDesignConstantJ211);

// The signal x sampled every dt [s], filtered with class `cfc` (60, 180, 600, 1000 or any
// positive class). A signal of fewer than 3 samples is returned unchanged. Throws
// std::invalid_argument on a non-finite sample, naming its index.
std::vector<double> FilterCfc(std::span<const double> x, double dt, double cfc,
                              const CfcFilterOptions& options = {});

// The combined (forward and backward) gain of the digital filter at frequency f [Hz].
double CfcGain(double f, double cfc, double dt, double design_constant = kCfcDesignConstantJ211);

}  // namespace manikin::injury
