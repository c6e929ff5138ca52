#pragma once
// Time integration (docs/theory/dynamics.md, "Integration"):
//   StepEuler          INT_MTH="EULER": semi-implicit (symplectic) Euler, v first, then q
//                      with the new v; quaternions advanced by the exact exponential map.
//   StepRungeKutta4    INT_MTH="RUNGE_KUTTA": classical RK4 on (q, v), quaternions in R^4
//                      renormalised after the step; for checking, not for production runs.

#include <Eigen/Dense>

#include "manikin/sim/dynamics.h"
#include "manikin/sim/model.h"

namespace manikin::sim {

// Generalised accelerations at `state`: kinematics, field loads, articulated-body algorithm.
Eigen::VectorXd CalcAccelerations(const Model& model, const State& state, Kinematics& kin);

// dq/dt for velocities v at positions q (nq): the map the RK4 integrator needs.
Eigen::VectorXd PositionDerivative(const Model& model, const Eigen::VectorXd& q,
                                   const Eigen::VectorXd& v);
// q <- q (+) v*dt on every primitive (exponential map for rotations).
void IntegratePositions(const Model& model, const Eigen::VectorXd& v, double dt,
                        Eigen::VectorXd& q);
void NormalizeQuaternions(const Model& model, Eigen::VectorXd& q);
// Zeroes the velocity (or acceleration) entries of locked joints.
void ZeroLockedVelocities(const Model& model, const std::vector<bool>& locked, Eigen::VectorXd& v);

void StepEuler(const Model& model, State& state, double dt, Kinematics& kin);
void StepRungeKutta4(const Model& model, State& state, double dt, Kinematics& kin);

}  // namespace manikin::sim
