#pragma once
// One time step of a run, in the order of a table of contents (STYLE.md §1):
//   kinematics -> restraint (and contact) loads -> field loads -> forward dynamics
//   -> sensors -> switches -> integrate -> commit hysteresis and energy.
// Data holds what a step computes (not state): it is reused from step to step.

#include <Eigen/Dense>
#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "manikin/sim/dynamics.h"
#include "manikin/sim/forces.h"
#include "manikin/sim/model.h"

namespace manikin::sim {

struct Data;

// A Data owned by another one that copies deeply (the RK4 stages' evaluation inside the
// step's Data). Made on first use: an EULER run never makes one.
class StageData {
 public:
  StageData();
  ~StageData();
  StageData(const StageData& other);
  StageData& operator=(const StageData& other);
  StageData(StageData&&) noexcept;
  StageData& operator=(StageData&&) noexcept;
  Data& Get();  // made when first asked for
 private:
  std::unique_ptr<Data> data_;
};

// Scratch of FinishStep and the RK4 stages, sized in the first step and reused.
struct IntegratorWorkspace {
  Eigen::VectorXd Q_el;                         // (nv) generalised element loads
  Eigen::VectorXd Q_field;                      // (nv) of the time-varying field parts
  std::vector<Vector6d> f_varying;              // (nlink) link loads of the varying field parts
  std::vector<Vector6d> subtree;                // (nlink) GeneralisedForces' subtree sums
  std::vector<std::pair<int, double>> Q_presc;  // (velocity index, load) of prescribed motion
  Eigen::VectorXd v_old, v_mean;                // (nv) velocities at the start, mean over the step
  // RK4: the state at the start of the step, the stage state and the stage rates.
  State s0, stage;
  std::array<Eigen::VectorXd, 4> dq, dv;  // (nq), (nv) per stage
};

// What a step computes (not state): reused from step to step, so that after the first
// step an EULER step allocates nothing. Every scratch buffer of the step lives here.
struct Data {
  Kinematics kin;
  ElementLoads loads;             // element loads (restraints, contacts)
  ContactCache contact_cache;     // warm starts and broad phase, kept between steps
  std::vector<Vector6d> f_field;  // (nlink) field loads, link coordinates
  std::vector<Vector6d> f_total;  // (nlink) f_field + loads.f_ext
  Eigen::VectorXd qdd;            // (nv)
  std::vector<Vector6d> a_link;   // (nlink) spatial accelerations, link coordinates
  // (nlink) wrench transmitted into each link, for the members of composites and the links
  // right below them (the step forms the others on demand: JointWrench)
  std::vector<Vector6d> f_joint;
  std::vector<double> sensor;  // (nsensor) sensor values at state.time
  AbaWorkspace aba;            // articulated-body algorithm
  IntegratorWorkspace integrator;
  // RK4: the evaluation of stages 2 to 4, kept from step to step (its contact cache stays
  // warm), so that `loads`, `kin` and the rest above still describe the step's start.
  StageData rk4_stage;
};

// Everything at `state` without changing it: kinematics, loads, accelerations, the
// transmitted joint wrenches and the sensor values.
void CalcDynamics(const Model& model, const State& state, Data& data);

// The wrench transmitted from its parent into `link` (link coordinates, about its origin)
// at the evaluation of `data`: I^A a + p^A from the workspace for a root of the composites,
// Data::f_joint for a member and the links right below one.
Vector6d JointWrench(const Model& model, const Data& data, LinkIndex link);

// Constraint wrench of joint j (what the joint holds beyond its free directions):
// [torque; force] [N*m; N] acting on the child, about the origin of joint frame 2 in its
// axes (child side), or the reaction on the parent in joint frame 1's axes (parent side).
Vector6d CalcJointConstraintLoad(const Model& model, const State& state, const Data& data,
                                 JointIndex j, bool child_side);

// The value a JOINT_CONSTRAINT sensor (or OUTPUT_JOINT_CONSTRAINT probe) takes from its
// joint's constraint wrench `f` [N*m; N], CalcJointConstraintLoad of the sensor's joint and
// side: the torque or force component it selects [N*m | N]. Sensors of one joint and side
// share one wrench.
double CalcJointConstraintSignal(const Sensor& sensor, const Vector6d& f);

// Sensor values at the state `data` was computed for. The constraint wrench of a joint is
// computed once for the consecutive sensors on the same joint and side.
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
// The second half: integrates over model.time_step from what BeginStep evaluated, by the
// model's method (INT_MTH, integrate.h), commits the hysteresis states and the energy
// terms. Returns "" or what went wrong (below).
std::string FinishStep(const Model& model, State& state, Data& data);

// BeginStep then FinishStep: one step of model.time_step by the model's method. A step
// that produces a non-finite value (an acceleration or an element load in any evaluation,
// RK4 stages included, or a coordinate) is described in the returned string: the time, the
// element with the largest power and its deck location (DescribeEnergyCarriers); "" when
// the step is sound. The state is then not to be stepped again.
std::string Step(const Model& model, State& state, Data& data);

}  // namespace manikin::sim
