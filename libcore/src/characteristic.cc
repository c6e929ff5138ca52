#include "manikin/core/characteristic.h"

#include "manikin/core/assert.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace manikin {
namespace {

std::string NumberText(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// Unless `ok`, throws std::invalid_argument naming the field, its value and the rule.
void Require(bool ok, const char* field, double value, const char* rule) {
  if (!ok) {
    throw std::invalid_argument(std::string("LoadCharacteristic: ") + field + " = " +
                                NumberText(value) + " must be " + rule);
  }
}

// f(d) of an optional function, `absent` when there is none; the table search starts at
// *segment when there is a record of it.
double ValueOr(const std::optional<PiecewiseLinear>& f, double x, double absent,
               uint32_t* segment = nullptr) {
  if (!f) return absent;
  return segment ? f->Evaluate(x, *segment) : f->Evaluate(x);
}

}  // namespace

namespace {

// The common case of ValidateCharacteristic in one test.
inline bool PlainlyValid(const LoadCharacteristic& c) {
  return c.hysteresis_slope >= 0.0 && c.elastic_limit >= 0.0 && c.damping_coefficient >= 0.0 &&
         c.friction_load >= 0.0 && c.friction_velocity > 0.0 &&
         std::isfinite(c.hysteresis_slope + c.elastic_limit + c.damping_coefficient +
                       c.friction_load + c.friction_velocity);
}

}  // namespace

void ValidateCharacteristic(const LoadCharacteristic& c) {
  if (PlainlyValid(c)) return;
  Require(std::isfinite(c.hysteresis_slope) && c.hysteresis_slope >= 0.0, "hysteresis_slope",
          c.hysteresis_slope, "finite and >= 0");
  Require(std::isfinite(c.elastic_limit) && c.elastic_limit >= 0.0, "elastic_limit",
          c.elastic_limit, "finite and >= 0");
  Require(std::isfinite(c.damping_coefficient) && c.damping_coefficient >= 0.0,
          "damping_coefficient", c.damping_coefficient, "finite and >= 0");
  Require(std::isfinite(c.friction_load) && c.friction_load >= 0.0, "friction_load",
          c.friction_load, "finite and >= 0");
  Require(std::isfinite(c.friction_velocity) && c.friction_velocity > 0.0, "friction_velocity",
          c.friction_velocity, "finite and > 0");
}

namespace {

// CalcElasticLoad, with the segment records of `seg` when it is not null.
double ElasticLoad(const LoadCharacteristic& c, const HysteresisState& state, double deflection,
                   CharacteristicSegments* seg) {
  const double f_d =
      ValueOr(c.load_function, deflection, 0.0, seg ? &seg->load : nullptr);  // [N | N*m]
  if (c.hysteresis_model == HysteresisModel::kNone) return f_d;

  // Work on the side of d mirrored to positive values: x = |d|, phi(x) = sign * f(sign * x),
  // so that one set of equations serves both signs.
  const double sign = deflection >= 0.0 ? 1.0 : -1.0;
  const double x = sign * deflection;                                            // [m | rad]
  const double x_m = sign > 0.0 ? state.max_deflection : -state.min_deflection;  // [m | rad]
  const double phi_x = sign * f_d;                                               // [N | N*m]

  // On or beyond the extreme, or while the extreme is within the elastic limit: the loading
  // curve.
  if (x >= x_m || x_m <= c.elastic_limit) return f_d;
  // Where the loading curve does not resist at the extreme there is nothing to unload.
  const double phi_m =
      sign * ValueOr(c.load_function, sign * x_m, 0.0, seg ? &seg->load_extreme : nullptr);
  if (!(phi_m > 0.0)) return f_d;

  // Unloading slope, at least the secant slope of the loading curve at the extreme.
  const double s = std::max(c.hysteresis_slope, phi_m / x_m);  // [N/m | N*m/rad]

  // The unloading curve of the model through (x_m, phi_m).
  double u = 0.0;  // [N | N*m]
  if (c.hysteresis_model == HysteresisModel::kModel1) {
    u = phi_m - s * (x_m - x);
  } else {
    const double n = s * x_m / phi_m;  // [-] >= 1
    u = phi_m * std::pow(x / x_m, n);
  }

  // The unload function where the unloading curve has reached it.
  if (c.unload_function) {
    const double g = seg ? c.unload_function->Evaluate(deflection, seg->unload)
                         : c.unload_function->Evaluate(deflection);  // [N | N*m]
    u = std::max(u, sign * g);
  }

  // Between zero and the loading curve.
  u = std::min(std::max(u, 0.0), phi_x);
  return sign * u;
}

// Evaluate, with the segment records of `seg` when it is not null.
CharacteristicLoad EvaluateLoad(const LoadCharacteristic& c, HysteresisState& state,
                                double deflection, double deflection_rate,
                                CharacteristicSegments* seg) {
  // Validated once where the characteristic was made (the solver's compiler); checked
  // here only as an invariant of Debug builds. A non-finite deflection or rate gives a
  // non-finite load, which the caller detects (the solver stops the run and reports it).
  MANIKIN_ASSERT(PlainlyValid(c),
                 "Evaluate(LoadCharacteristic): ValidateCharacteristic was not met");

  // The state takes in the new deflection first.
  state.max_deflection = std::max(state.max_deflection, deflection);
  state.min_deflection = std::min(state.min_deflection, deflection);

  CharacteristicLoad load;
  // Elastic part through the hysteresis model.
  load.elastic = ElasticLoad(c, state, deflection, seg);

  // Damping: linear plus the velocity function, amplified by the deflection function.
  const double damping = c.damping_coefficient * deflection_rate +
                         ValueOr(c.damping_velocity_function, deflection_rate, 0.0,
                                 seg ? &seg->damping_velocity : nullptr);  // [N | N*m]
  load.damping = ValueOr(c.damping_amplification_function, deflection, 1.0,
                         seg ? &seg->damping_amplification : nullptr) *
                 damping;

  // Regularised Coulomb friction (most characteristics have none: no tanh for them).
  load.friction = c.friction_load > 0.0
                      ? c.friction_load * std::tanh(deflection_rate / c.friction_velocity)
                      : 0.0;

  load.total = load.elastic + load.damping + load.friction;
  return load;
}

}  // namespace

double CalcElasticLoad(const LoadCharacteristic& c, const HysteresisState& state,
                       double deflection) {
  return ElasticLoad(c, state, deflection, nullptr);
}

CharacteristicLoad Evaluate(const LoadCharacteristic& c, HysteresisState& state, double deflection,
                            double deflection_rate) {
  return EvaluateLoad(c, state, deflection, deflection_rate, nullptr);
}

CharacteristicLoad Evaluate(const LoadCharacteristic& c, HysteresisState& state, double deflection,
                            double deflection_rate, CharacteristicSegments& segments) {
  return EvaluateLoad(c, state, deflection, deflection_rate, &segments);
}

}  // namespace manikin
