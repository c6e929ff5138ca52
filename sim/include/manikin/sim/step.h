#pragma once
// One time step of a run, in the order of a table of contents (STYLE.md §1):
//   kinematics -> restraint (and contact) loads -> field loads -> forward dynamics
//   -> sensors -> switches -> integrate -> commit hysteresis and energy.
// Data holds what a step computes (not state): it is reused from step to step.

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "manikin/sim/dynamics.h"
#include "manikin/sim/forces.h"
#include "manikin/sim/model.h"

namespace manikin::sim {

struct Data {
  Kinematics kin;
  ElementLoads loads;             // element loads (restraints, contacts)
  ContactCache contact_cache;     // warm starts and broad phase, kept between steps
  std::vector<Vector6d> f_field;  // (nlink) field loads, link coordinates
  std::vector<Vector6d> f_total;  // (nlink) f_field + loads.f_ext
  Eigen::VectorXd qdd;            // (nv)
  std::vector<Vector6d> a_link;   // (nlink) spatial accelerations, link coordinates
  std::vector<Vector6d> f_joint;  // (nlink) wrench transmitted into each link
  std::vector<double> sensor;     // (nsensor) sensor values at state.time
};

// Everything at `state` without changing it: kinematics, loads, accelerations, the
// transmitted joint wrenches and the sensor values.
void CalcDynamics(const Model& model, const State& state, Data& data);

// Constraint wrench of joint j (what the joint holds beyond its free directions):
// [torque; force] [N*m; N] acting on the child, about the origin of joint frame 2 in its
// axes (child side), or the reaction on the parent in joint frame 1's axes (parent side).
Vector6d CalcJointConstraintLoad(const Model& model, const State& state, const Data& data,
                                 JointIndex j, bool child_side);

// Sensor values at the state `data` was computed for.
void CalcSensors(const Model& model, const State& state, Data& data);
// One sensor's (or output probe's) value: [N | N*m | m | m/s | m/s^2 | rad | rad/s | rad/s^2].
double CalcSensorValue(const Model& model, const State& state, const Data& data,
                       const Sensor& sensor);

// Updates switch states from the sensor values and applies STATE.JOINT: returns the joints
// unlocked in this call.
std::vector<JointIndex> UpdateSwitches(const Model& model, State& state, const Data& data);

// Total mechanical energy terms at `data` (after CalcDynamics).
struct Energy {
  double kinetic = 0.0;    // [J]
  double potential = 0.0;  // [J] of the constant field parts
};
Energy CalcEnergy(const Model& model, const Data& data);

// For a run whose energy balance has failed: "; the element with the largest power is the
// contact 'X' (file:line), 'S1' of body 'A' against 'S2' of the reference space: power P W
// into the bodies, force F N; the restraint with the largest power is 'Y' (file:line)
// between 'A' and 'B' ...; the body with the most kinetic energy is ..." — the element
// with the largest power (a restraint component's |load x rate| or a contact's |sum of its
// pairs' power|) first, then the largest of the other kind (a restraint by power, a
// contact by force), then the body; parts without a candidate are left out. The deck
// location of the leading element goes to `largest_power` when given.
std::string DescribeEnergyCarriers(const Model& model, const Data& data,
                                   SourceLoc* largest_power = nullptr);

// The first half of a step: CalcDynamics at the state, then the switches (a joint they
// unlock is evaluated again, free). Output is recorded between the two halves.
// Returns the joints a STATE.JOINT released in this call.
std::vector<JointIndex> BeginStep(const Model& model, State& state, Data& data);
// The second half: integrates over model.time_step from what BeginStep evaluated, commits
// the hysteresis states and the energy terms. Returns "" or what became non-finite.
std::string FinishStep(const Model& model, State& state, Data& data);

// BeginStep then FinishStep: one step of model.time_step by the model's method. The first
// non-finite value found (acceleration, coordinate, element load) is described in the returned
// string, with the element and the time; "" when the step is sound.
std::string Step(const Model& model, State& state, Data& data);

}  // namespace manikin::sim
