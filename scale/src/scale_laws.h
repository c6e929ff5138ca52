#pragma once
// Units and similitude laws of the scaler (docs/theory/scaling.md): the exponents of length,
// mass and time of a unit, and the factor each part's scaling gives a quantity. Private to scale/.

#include <optional>
#include <string_view>

#include "manikin/scale/scale.h"

namespace manikin::scale {

// ---------------------------------------------------------------- units and laws

// Exponents of length, mass and time of a unit.
struct Dim {
  double L = 0, M = 0, T = 0;
};

// "N*m*s/rad", "kg*m^2", "m/s^2": each '/' divides by the factor that follows it.
inline std::optional<Dim> ParseUnit(std::string_view u) {
  Dim d;
  if (u.empty()) return d;
  size_t i = 0;
  int sign = 1;
  while (i <= u.size()) {
    size_t j = u.find_first_of("*/", i);
    if (j == std::string_view::npos) j = u.size();
    std::string_view tok = u.substr(i, j - i);
    double power = 1;
    const size_t caret = tok.find('^');
    if (caret != std::string_view::npos) {
      const auto p = ParseNumber(tok.substr(caret + 1));
      if (!p) return std::nullopt;
      power = *p;
      tok = tok.substr(0, caret);
    }
    Dim b;
    if (tok == "m")
      b = {1, 0, 0};
    else if (tok == "kg")
      b = {0, 1, 0};
    else if (tok == "s")
      b = {0, 0, 1};
    else if (tok == "N")
      b = {1, 1, -2};
    else if (tok == "J")
      b = {2, 1, -2};
    else if (tok == "Pa")
      b = {-1, 1, -2};
    else if (tok == "rad" || tok == "1")
      b = {0, 0, 0};
    else
      return std::nullopt;
    d.L += sign * power * b.L;
    d.M += sign * power * b.M;
    d.T += sign * power * b.T;
    if (j >= u.size()) break;
    sign = u[j] == '/' ? -1 : 1;
    i = j + 1;
  }
  return d;
}

// "N/m|N*m/rad": the translational or the rotational alternative.
inline std::string_view UnitAlternative(std::string_view unit, bool rotational) {
  const size_t bar = unit.find('|');
  if (bar == std::string_view::npos) return unit;
  return rotational ? unit.substr(bar + 1) : unit.substr(0, bar);
}

// The laws of one part: geometry per direction, and the mean length factor lambda, mass
// factor mu and time factor tau = sqrt(mu / (lambda e)), where e is the ratio of the
// material moduli (1 unless material factors are asked for): forces then scale as
// e lambda^2 (docs/theory/scaling.md).
struct Law {
  Eigen::Vector3d g = Eigen::Vector3d::Ones();
  double lambda = 1, mu = 1, tau = 1;

  double Of(const Dim& d) const {
    return std::pow(lambda, d.L) * std::pow(mu, d.M) * std::pow(tau, d.T);
  }
  double OfUnit(std::string_view unit) const {
    const auto d = ParseUnit(unit);
    return d ? Of(*d) : NAN;
  }
  std::string Key() const { return DeckNumber(lambda) + "/" + DeckNumber(mu); }
  // The same factor in every direction (then any orientation of a shape scales exactly).
  bool Uniform() const { return (g.array() - g[0]).abs().maxCoeff() < 1e-12 * g[0]; }
};

inline Law MakeLaw(const PartFactors& f, double modulus_ratio) {
  Law l;
  l.g = Eigen::Vector3d(f.geometry[0], f.geometry[1], f.geometry[2]);
  l.lambda = std::cbrt(l.g.prod());
  l.mu = f.mass;
  l.tau = std::sqrt(l.mu / (l.lambda * modulus_ratio));
  return l;
}

inline const Law kUnit{};

}  // namespace manikin::scale
