#pragma once
// Load characteristics of restraints and contacts (CHARACTERISTIC.LOAD and
// CHARACTERISTIC.CONTACT) as plain data, and their evaluation as a pure function of the
// deflection, the deflection rate and a small hysteresis state. The equations are in
// docs/theory/characteristics.md; this header states the conventions.
//
// Sign convention. The deflection d [m or rad] is the elongation of a restraint degree of
// freedom or the penetration of a contact. Every load returned here is the load the element
// CARRIES, positive when it resists a positive deflection or deflection rate: a linear
// spring returns +k d. The generalised force the element applies to its degree of freedom
// is therefore -total.
//
// Parts. total = elastic + damping + friction, with
//   elastic  = the load function f(d) through the hysteresis model (below);
//   damping  = a(d) * (DAMP_COEF * v + h(v)), a = DAMP_AMP_FUNC (1 when absent),
//              h = DAMP_VEL_FUNC (0 when absent), v = deflection rate;
//   friction = F_fric * tanh(v / v_eps), a regularised Coulomb friction of magnitude
//              F_fric that changes sign smoothly over |v| ~ v_eps.
//
// Hysteresis (per sign of d; positive and negative extremes are tracked separately in
// HysteresisState). Let d_m be the extreme reached so far on the side of d, f_m = f(d_m),
// s = max(HYS_SLOPE, f_m / d_m) the unloading slope (clamped to at least the secant slope,
// so that unloading never meets zero load at a deflection of the other sign).
//   NONE:    elastic = f(d) on loading and unloading; no dissipation. UNLOAD_FUNC is unused.
//   model 1: plastic set. For |d| < |d_m| the load leaves the loading curve along the line of
//            slope s through (d_m, f_m), u1(d) = f_m - s (d_m - d), and follows the unload
//            function g once it reaches it: u = max(u1, g). It reaches zero load at the
//            permanent set d_p = d_m - f_m / s and stays zero below it.
//   model 2: recoverable (damage-like). For |d| < |d_m| the load follows the power curve
//            through the origin and (d_m, f_m) that leaves the loading curve with slope s:
//            u2(d) = f_m (d / d_m)^n, n = s d_m / f_m >= 1; and the unload function once it
//            reaches it: u = max(u2, g). No permanent set.
//   In both models the elastic load is clamped between 0 and f(d) (it never exceeds the
//   loading curve and never changes sign on unloading); reloading follows the same curve u
//   back to (d_m, f_m) and continues on the loading curve, where d_m grows. While
//   |d_m| <= ELAS_LIMIT, or where f_m does not resist (f_m has not the sign of d_m), the
//   characteristic is elastic: elastic = f(d).

#include <cstdint>
#include <optional>

#include "manikin/core/function.h"

namespace manikin {

// HYS_MODEL.
enum class HysteresisModel {
  kNone,    // NONE: elastic, f(d) both ways
  kModel1,  // 1: unloading line of slope HYS_SLOPE to a permanent set (plastic)
  kModel2,  // 2: unloading power curve of initial slope HYS_SLOPE back to the origin
};

// v_eps of the friction regularisation when none is given: 1 mm/s (or 1 mrad/s), far
// below the sliding speeds of an impact and large enough for a 1e-5 s time step.
inline constexpr double kDefaultFrictionVelocity = 1e-3;  // [m/s | rad/s]

// One characteristic, in SI. Translational units are shown first, rotational second.
struct LoadCharacteristic {
  // f(d): elastic load as a function of deflection; absent means zero elastic load.
  std::optional<PiecewiseLinear> load_function;  // [N | N*m] of [m | rad]
  // g(d): the unload function of hysteresis models 1 and 2; absent means g = 0.
  std::optional<PiecewiseLinear> unload_function;  // [N | N*m] of [m | rad]
  HysteresisModel hysteresis_model = HysteresisModel::kNone;
  // HYS_SLOPE: unloading slope of models 1 and 2 (0: the secant slope f(d_m) / d_m).
  double hysteresis_slope = 0.0;  // [N/m | N*m/rad] >= 0
  // ELAS_LIMIT: no hysteresis while the extreme deflection stays at or below it.
  double elastic_limit = 0.0;  // [m | rad] >= 0
  // DAMP_COEF: linear damping.
  double damping_coefficient = 0.0;  // [N*s/m | N*m*s/rad] >= 0
  // h(v), DAMP_VEL_FUNC: damping load as a function of the deflection rate, added to the
  // linear damping; absent means zero.
  std::optional<PiecewiseLinear> damping_velocity_function;  // [N | N*m] of [m/s | rad/s]
  // a(d), DAMP_AMP_FUNC: factor on the whole damping load as a function of deflection;
  // absent means 1.
  std::optional<PiecewiseLinear> damping_amplification_function;  // [-] of [m | rad]
  // F_fric: Coulomb friction load (from the element, e.g. a restraint's FRIC_LOAD).
  double friction_load = 0.0;  // [N | N*m] >= 0
  // v_eps: deflection rate over which the friction load changes sign.
  double friction_velocity = kDefaultFrictionVelocity;  // [m/s | rad/s] > 0
};

// The history of one characteristic in use (one per degree of freedom, kept in the
// solver's State). A fresh state is a virgin element.
struct HysteresisState {
  double max_deflection = 0.0;  // [m | rad] >= 0, the largest deflection reached so far
  double min_deflection = 0.0;  // [m | rad] <= 0, the most negative deflection reached so far
};

// Where the table searches of one characteristic in use ended last time, one record per
// function argument (PiecewiseLinear::Evaluate with a segment): kept by the caller next to
// the HysteresisState of the use (the solver keeps them in its Data, not in State), a
// fresh record is all zeros. It only shortens the searches and never changes a value.
struct CharacteristicSegments {
  uint32_t load = 0;                   // f at the deflection
  uint32_t load_extreme = 0;           // f at the extreme of the deflection's side
  uint32_t unload = 0;                 // g at the deflection
  uint32_t damping_velocity = 0;       // h at the deflection rate
  uint32_t damping_amplification = 0;  // a at the deflection
};

// The load carried by a characteristic, by part (see the sign convention above).
struct CharacteristicLoad {
  double elastic = 0.0;   // [N | N*m] load function through the hysteresis model
  double damping = 0.0;   // [N | N*m] a(d) * (c v + h(v))
  double friction = 0.0;  // [N | N*m] F_fric * tanh(v / v_eps)
  double total = 0.0;     // [N | N*m] elastic + damping + friction
};

// Evaluates the characteristic at deflection d [m | rad] and deflection rate v
// [m/s | rad/s]: first the state takes in d (its extremes grow to include it), then the
// parts are computed from the updated state. The characteristic must satisfy
// ValidateCharacteristic (checked once, where it is made; asserted in Debug builds only:
// the evaluation runs millions of times in a step loop). A non-finite deflection or rate
// gives non-finite loads and never throws; the caller detects them.
CharacteristicLoad Evaluate(const LoadCharacteristic& characteristic, HysteresisState& state,
                            double deflection, double deflection_rate);
// The same loads, bit for bit, with the table searches started from (and leaving their
// segments in) `segments`, the record of this use of the characteristic.
CharacteristicLoad Evaluate(const LoadCharacteristic& characteristic, HysteresisState& state,
                            double deflection, double deflection_rate,
                            CharacteristicSegments& segments);

// The elastic part alone at deflection d for a state that already includes d (no update);
// CalcElasticLoad(c, s, d) == Evaluate(c, s, d, v).elastic after the update.
double CalcElasticLoad(const LoadCharacteristic& characteristic, const HysteresisState& state,
                       double deflection);

// Throws std::invalid_argument when the characteristic's numbers are out of range (negative
// slope, limit, damping or friction load, non-positive friction velocity, non-finite
// values). The solver's compiler calls it once per characteristic and turns the message
// into a diagnostic with the deck's file and line; Evaluate does not check again.
void ValidateCharacteristic(const LoadCharacteristic& characteristic);

}  // namespace manikin
