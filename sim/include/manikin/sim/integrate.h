#pragma once
// Time integration helpers (docs/theory/dynamics.md, "Integration"). The integrators
// themselves run inside FinishStep (step.h), the code every deck runs through:
//   INT_MTH="EULER"        semi-implicit (symplectic) Euler: v first, then q with the new v;
//                          rotations advanced by the exact exponential map. First order;
//                          the energy error stays bounded (no drift) for conservative models.
//   INT_MTH="RUNGE_KUTTA"  classical fourth-order Runge-Kutta on (q, v), quaternions added
//                          in R^4 and renormalised after each stage and the step; element
//                          states (hysteresis, contact offsets) are those of the step's
//                          start. Fourth order for smooth models (tests/sim/integrate_test.cc
//                          measures it); four evaluations per step, and no better than
//                          EULER across the kinks of piecewise-linear characteristics.

#include <Eigen/Dense>
#include <vector>

#include "manikin/sim/model.h"

namespace manikin::sim {

// dq/dt (nq, into `qd`, resized) for velocities v at positions q: the map RK4 needs.
void PositionDerivative(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                        Eigen::VectorXd& qd);
// q <- q (+) v*dt on every primitive (exponential map for rotations).
void IntegratePositions(const Model& model, const Eigen::VectorXd& v, double dt,
                        Eigen::VectorXd& q);
// Renormalises every quaternion of q (spherical and free primitives).
void NormalizeQuaternions(const Model& model, Eigen::VectorXd& q);
// Zeroes the velocity (or acceleration) entries of locked joints.
void ZeroLockedVelocities(const Model& model, const std::vector<bool>& locked, Eigen::VectorXd& v);

}  // namespace manikin::sim
