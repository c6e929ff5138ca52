#include "manikin/injury/filter.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "manikin/core/output_file.h"

namespace manikin::injury {

namespace {

// One forward pass of the 2nd-order section over y (in place).
void Pass(const std::vector<double>& c, std::vector<double>& y) {
  const double a0 = c[0], a1 = c[1], a2 = c[2], b1 = c[3], b2 = c[4];
  double x1 = y[0], x2 = y[0], y1 = y[0], y2 = y[0];  // start at rest on the first value
  for (double& v : y) {
    const double x0 = v;
    const double y0 = a0 * x0 + a1 * x1 + a2 * x2 + b1 * y1 + b2 * y2;
    x2 = x1, x1 = x0, y2 = y1, y1 = y0;
    v = y0;
  }
}

// x extended at both ends by n samples of its point reflection.
std::vector<double> Padded(std::span<const double> x, size_t n) {
  std::vector<double> p;
  p.reserve(x.size() + 2 * n);
  for (size_t j = n; j >= 1; --j) p.push_back(2.0 * x.front() - x[j]);
  p.insert(p.end(), x.begin(), x.end());
  const size_t last = x.size() - 1;
  for (size_t j = 1; j <= n; ++j) p.push_back(2.0 * x.back() - x[last - j]);
  return p;
}

}  // namespace

int CfcClassOf(const std::string& filter) {
  if (filter.empty() || filter == "NONE") return 0;
  if (filter == "CFC60") return 60;
  if (filter == "CFC180") return 180;
  if (filter == "CFC600") return 600;
  if (filter == "CFC1000") return 1000;
  return -1;
}

std::vector<double> CfcCoefficients(double cfc, double dt, double design_constant) {
  const double wd = 2.0 * std::numbers::pi * cfc * design_constant;
  if (!(cfc > 0.0) || !(dt > 0.0) || !(design_constant > 0.0) || !(wd * dt < std::numbers::pi)) {
    throw std::invalid_argument(
        "CfcCoefficients: cfc = " + FormatRoundTrip(cfc) + ", dt = " + FormatRoundTrip(dt) +
        " s and design constant " + FormatRoundTrip(design_constant) +
        " need cfc > 0, dt > 0 and a design frequency below the Nyquist frequency 1/(2 dt)");
  }
  const double wa = std::tan(wd * dt / 2.0);
  const double D = 1.0 + std::numbers::sqrt2 * wa + wa * wa;
  const double a0 = wa * wa / D;
  return {a0, 2.0 * a0, a0, -2.0 * (wa * wa - 1.0) / D,
          (-1.0 + std::numbers::sqrt2 * wa - wa * wa) / D};
}

double CfcGain(double f, double cfc, double dt, double design_constant) {
  const double wa = std::tan(std::numbers::pi * cfc * design_constant * dt);
  const double r = std::tan(std::numbers::pi * f * dt) / wa;
  return 1.0 / (1.0 + r * r * r * r);
}

std::vector<double> FilterCfc(std::span<const double> x, double dt, double cfc,
                              const CfcFilterOptions& options) {
  for (size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      throw std::invalid_argument("FilterCfc: sample " + std::to_string(i) + " is " +
                                  FormatRoundTrip(x[i]) + "; a filtered signal must be finite");
    }
  }
  const std::vector<double> c = CfcCoefficients(cfc, dt, options.design_constant);
  if (x.size() < 3) return {x.begin(), x.end()};
  const size_t n = std::min(
      x.size() - 1, static_cast<size_t>(std::max(0.0, std::round(options.padding_time / dt))));
  // Forward over the padded signal, then backward (reverse, pass, reverse).
  std::vector<double> y = Padded(x, n);
  Pass(c, y);
  std::reverse(y.begin(), y.end());
  Pass(c, y);
  std::reverse(y.begin(), y.end());
  return {y.begin() + static_cast<std::ptrdiff_t>(n),
          y.begin() + static_cast<std::ptrdiff_t>(n + x.size())};
}

}  // namespace manikin::injury
