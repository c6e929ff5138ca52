#pragma once
// Injury criteria computed from sampled time histories (docs/theory/injury.md): the head
// injury criterion and the 3 ms criteria. They depend only on the signals, so the same code
// serves simulation runs and test data (issue 5).
//
// All functions take the sample times [s] and values of one signal. The times must be
// finite and strictly increasing and the values finite; anything else throws
// std::invalid_argument naming the function, the sample index and the value.

#include <array>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace manikin::injury {

// A criterion's value and, where it has one, the interval that gives it [s].
struct CriterionResult {
  double value = 0.0;
  double t1 = 0.0;  // [s]
  double t2 = 0.0;  // [s]
};

// Head injury criterion (NHTSA FMVSS 208 S6.2; Versace 1971):
//   HIC = max over t1 < t2, t2 - t1 <= window of (t2 - t1) [ 1/(t2 - t1) integral a dt ]^2.5
// with a the resultant acceleration in g (9.81 m/s^2 units) and t in s. Exact on the
// sample grid: t1 and t2 run over the sample times and the integral is the trapezoid rule
// over the samples, so every candidate interval is evaluated (brute force, O(n window/dt)).
// Intervals whose mean acceleration is not positive do not count. Needs at least two
// samples and window > 0.
CriterionResult CalcHic(std::span<const double> time, std::span<const double> acceleration_g,
                        double window);

// The 3 ms criteria (ECE R94, FMVSS 208 chest acceleration), on a uniform sample grid
// where each sample stands for one interval dt (sample and hold), so that m = round(0.003 /
// dt) samples make 3 ms:
//   contiguous: the highest level the signal stays at or above for 3 ms without a break,
//               max over windows of m consecutive samples of their minimum; t1..t2 is the
//               window (t2 = t1 + m dt);
//   cumulative: the highest level the signal is at or above for 3 ms in total, the m-th
//               largest sample; t1 = t2 = the time of that sample.
// contiguous <= cumulative always. Needs a uniform grid (spacing equal within 1e-6 of dt)
// and at least m samples (and two).
CriterionResult CalcContiguous3ms(std::span<const double> time, std::span<const double> value,
                                  double duration = 0.003);
CriterionResult CalcCumulative3ms(std::span<const double> time, std::span<const double> value,
                                  double duration = 0.003);

// Viscous criterion (Lau & Viano 1986; ECE R94 Annex 3 / R95 Annex 4 differentiation):
//   V(t) = [8 (D(t+dt) - D(t-dt)) - (D(t+2dt) - D(t-2dt))] / (12 dt)
//   VC(t) = scale * V(t) * D(t) / deformation_constant
// with D the deflection [m] (compression positive) on a uniform grid; the result is the
// maximum of VC(t) [m/s] and its time (t1 = t2). The four samples at the ends have no
// centred difference and are left out. ECE R95 (ES-2 dummy): scale 1.0, constant 0.140 m;
// the human models use scale 1.0 and their own chest depth (INJURY.VC CHEST_DEPTH).
// With `history`, VC(t) at every sample (0 at the four end samples).
CriterionResult CalcViscousCriterion(std::span<const double> time,
                                     std::span<const double> deflection, double scale,
                                     double deformation_constant,
                                     std::vector<double>* history = nullptr);

// The critical intercepts of a force-moment interaction criterion (Nij, Nkm) for one
// occupant: injury/data/nij_intercepts.csv (force = axial: positive tension, negative
// compression) and injury/data/nkm_intercepts.csv (force = shear: positive anterior, negative
// posterior). Moments: positive flexion, negative extension.
struct NeckIntercepts {
  std::string occupant;         // e.g. hybrid3_50m
  double force_positive = 0.0;  // [N] for force >= 0 (Nij: tension; Nkm: anterior shear)
  double force_negative = 0.0;  // [N] for force < 0, a positive number (compression; posterior)
  double flexion = 0.0;         // [N*m] for moment >= 0
  double extension = 0.0;       // [N*m] for moment < 0, a positive number
  std::string source;           // regulation or paper, section
};
using NijIntercepts = NeckIntercepts;

// The intercept tables embedded from injury/data, in file order.
const std::vector<NeckIntercepts>& NijInterceptTable();
const std::vector<NeckIntercepts>& NkmInterceptTable();
// The row of `occupant`; throws std::invalid_argument naming the known ones when absent.
const NeckIntercepts& FindNijIntercepts(const std::string& occupant);
const NeckIntercepts& FindNkmIntercepts(const std::string& occupant);

// Nij (FMVSS 208 S6.6; Eppinger et al. 2000) at each sample from the upper-neck axial force
// Fz [N] (tension positive), shear Fx [N] and moment My [N*m] (flexion positive) in the load
// cell's axes, moved to the occipital condyles: My_oc = My - condyle_offset * Fx
// (condyle_offset [m]: 0.01778 for the Hybrid III 50th male load cell, 0 when the loads
// are already at the condyles). Each sample falls in one of four load cases:
//   NTE tension-extension, NTF tension-flexion, NCE compression-extension, NCF
//   compression-flexion, Nij = |Fz| / Fzc + |My_oc| / Myc with that case's intercepts.
// The result per case is its maximum over time and the time it occurs (t1 = t2); a case
// that never occurs has value 0.
struct NijResult {
  CriterionResult nte, ntf, nce, ncf;
};
// With `history`, Nij(t) per case (NTE, NTF, NCE, NCF), 0 where a sample is in another case.
NijResult CalcNij(std::span<const double> time, std::span<const double> fz,
                  std::span<const double> fx, std::span<const double> my,
                  const NijIntercepts& intercepts, double condyle_offset,
                  std::array<std::vector<double>, 4>* history = nullptr);

// Nkm for low-speed rear impacts (Schmitt et al. 2002) from the shear Fx [N] (anterior
// positive) and moment My [N*m] (flexion positive) at the occipital condyles:
//   NFA flexion-anterior, NEA extension-anterior, NFP flexion-posterior, NEP
//   extension-posterior, Nkm = |Fx| / Fint + |My| / Mint with that case's intercepts.
struct NkmResult {
  CriterionResult nfa, nea, nfp, nep;
};
// With `history`, Nkm(t) per case (NFA, NEA, NFP, NEP), 0 where a sample is in another case.
NkmResult CalcNkm(std::span<const double> time, std::span<const double> fx,
                  std::span<const double> my, const NeckIntercepts& intercepts,
                  std::array<std::vector<double>, 4>* history = nullptr);

// Neck injury criterion for rear impacts (Bostroem et al. 1996):
//   a_rel = a_T1 - a_head (x components [m/s^2], T1 and head CG or OC, in the vehicle's
//   forward axis), v_rel = integral of a_rel dt (trapezoid, from the first sample),
//   NIC(t) = length * a_rel(t) + v_rel(t)^2   [m^2/s^2], length 0.2 m in the definition.
// The result is the maximum over the samples up to t_end (the head's contact with the
// head restraint or 150 ms in the definition; pass +inf for all) and its time.
// With `history`, NIC(t) at every sample (also after t_end).
CriterionResult CalcNic(std::span<const double> time, std::span<const double> a_t1,
                        std::span<const double> a_head, double t_end, double length = 0.2,
                        std::vector<double>* history = nullptr);

// Time at level against a limit curve (ECE R94-style neck and femur criteria): on a uniform
// grid with sample and hold, the level the signal reaches or passes for a cumulative
// duration T is its k-th largest sample, T = k dt. With the limit curve L(T) (points
// (duration [s], level), increasing durations, linear between, constant beyond the ends),
// the result is max over T of level(T) / L(T): 1 means the signal touches the curve. t1 is
// the duration T of the maximum, t2 the time of the sample that sets the level.
CriterionResult CalcTimeAtLevel(std::span<const double> time, std::span<const double> value,
                                const std::vector<std::pair<double, double>>& limit_curve);

// A limit curve of injury/data/limit_curves.csv (e.g. "r94_neck_tension"): (duration [s],
// level [unit]) points in order, the unit of the levels ("N", "N*m") and the source of its
// breakpoints.
struct LimitCurve {
  std::string name;
  std::vector<std::pair<double, double>> points;
  std::string unit;
  std::string source;
};
const std::vector<LimitCurve>& LimitCurveTable();
// Throws std::invalid_argument naming the known curves when `name` is not one.
const LimitCurve& FindLimitCurve(const std::string& name);

// The intercepts of the combined thoracic index for one occupant (injury/data/cti_intercepts.csv).
struct CtiIntercepts {
  std::string occupant;
  double acceleration_g = 0.0;  // [g] A_int
  double deflection = 0.0;      // [m] D_int
  std::string source;
};
const std::vector<CtiIntercepts>& CtiInterceptTable();
// Throws std::invalid_argument naming the known occupants when `occupant` is not one.
const CtiIntercepts& FindCtiIntercepts(const std::string& occupant);

// Combined thoracic index (Kleinberger et al. 1998):
//   CTI = A / A_int + D / D_int
// with A the cumulative 3 ms clip of the resultant spine acceleration [g] (CalcCumulative3ms)
// and D the peak chest deflection [m] (compression positive), each over the whole signal
// (they need not occur at the same time). t1 is the time of A, t2 that of D.
CriterionResult CalcCti(std::span<const double> time, std::span<const double> acceleration_g,
                        std::span<const double> deflection, const CtiIntercepts& intercepts);

}  // namespace manikin::injury
