#pragma once
// A whole run: steps from the start to the end time, recording the deck's time histories,
// the JNTPOS file and the kinematics file into a run directory, with a run log
// (docs/file-formats.md, docs/tools/manikin-sim.md).

#include <atomic>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "manikin/core/jntpos.h"
#include "manikin/sim/model.h"
#include "manikin/sim/step.h"

namespace manikin::sim {

// ---- Run checks (docs/tools/manikin-sim.md, "Warnings of a run").

// A contact pair that starts deeper than this fraction of its thinner surface (an
// ellipsoid's smallest semi-axis, a cylinder's radius; docs/theory/contacts.md, "Initial
// distances") is warned about. Half the smallest semi-axis is far beyond what a model
// means by a resting overlap (flesh against a seat or the ground settles at millimetres
// against semi-axes of centimetres) and well before the stop at 200 %, where one solid has
// passed through the other; an ellipsoid behind a reversed plane is always at 100 % or more.
inline constexpr double kInitialPenetrationWarningFraction = 0.5;  // [-]
// The energy check warns once when the energy balance is off by more than this fraction
// of the work done (RunSimulation, below) ...
inline constexpr double kEnergyWarningFraction = 0.01;  // [-]
// ... taken as at least this much, so that a model at rest is not held to round-off.
inline constexpr double kEnergyWarningFloor = 1.0;  // [J]

struct RunOptions {
  std::string run_dir = ".";                     // created when missing
  std::string deck_path;                         // for the log and the kinematics file
  std::optional<double> end_time;                // [s] overrides TIME_END
  std::vector<std::string> remarks;              // compile warnings, copied into the log
  const std::atomic<bool>* interrupt = nullptr;  // set (e.g. by SIGINT) to stop cleanly
  // Called about five times per wall-clock second: simulated time, end time, steps, wall [s].
  std::function<void(double, double, long, double)> progress;
};

struct RunSummary {
  bool completed = false;   // reached the end time
  std::string stop_reason;  // why not: instability (element, bodies, time), interruption, I/O
  long steps = 0;
  double end_time = 0.0;  // [s] simulated time reached
  double wall_seconds = 0.0;
  double us_per_step = 0.0;
  Energy initial, final;         // [J]
  double work_elements = 0.0;    // [J] restraints and contacts
  double work_dissipated = 0.0;  // [J] of which damping and friction
  double work_fields = 0.0;      // [J] time-varying acceleration fields
  double work_prescribed = 0.0;  // [J] loads driving prescribed motion
  double energy_error = 0.0;     // [J] (T + V) - (T0 + V0) - work
  double stored_initial =
      0.0;                  // [J] U0, elastic energy in the restraints and contacts at the start
  int energy_warnings = 0;  // output times at which the energy check failed
  // Every contact pair at the start (also in <run>.contact_init.csv).
  std::vector<PairDistance> initial_contacts;
  // What the run warns about, with the deck line of the element (a contact that starts too
  // deep, the energy balance off): also in the log; a tool prints them with the compile
  // diagnostics.
  std::vector<Diagnostic> warnings;
  std::vector<std::string> files;  // written, relative to run_dir
  // Joints a STATE.JOINT released during the run (fracture joints), with the time [s] of
  // the step that first evaluated them free; also written to the log as they happen.
  std::vector<std::pair<double, JointIndex>> released;
};

// Runs the model. The log goes to <run_dir>/<run_name>.log and to `log`.
//
// At the start, every contact pair's distance is written to <run>.contact_init.csv and
// the pairs at or below contact are listed in the log; a pair deeper than
// kInitialPenetrationWarningFraction of its thinner surface is warned about (not for an
// overlap INITIAL_TYPE="CORRECT" forgives).
//
// At every output time the energy check compares two errors with the work done
//   W = T0 + U0 + max |V - V0| + sum over steps of |work of the varying fields| and
//       |work of each prescribed motion|
// (initial kinetic energy, elastic energy stored at the start, the largest swing of the
// potential energy, the work done from outside, in and out): the balance error
//   e = (T + V) - (T0 + V0) - W_elements - W_fields - W_prescribed
// (what the integrator's books do not account for) and the energy created
//   c = (T + V) - (T0 + V0 + U0) - W_fields - W_prescribed - W_dissipated,
// which passive restraints and contacts keep at or below zero (c = e - U - hysteresis
// loss): c > 0 means an element gave back more than was ever stored in it (a contact that
// starts deep, a plane pushing from its wrong side). The first output time where
// max(|e|, c) > kEnergyWarningFraction * max(W, kEnergyWarningFloor) is warned about with
// the element of the largest power; the count is in State::energy_warnings.
RunSummary RunSimulation(const Model& model, const RunOptions& options, std::ostream& log);

// The value a time-history channel records at the state `data` was computed for.
double CalcChannelValue(const Model& model, const State& state, const Data& data,
                        const Channel& channel);

// Every joint's degrees of freedom in the INITIAL.JOINT_POS convention, for the JNTPOS file.
std::vector<JointDofs> CalcJntposJoints(const Model& model, const State& state);

}  // namespace manikin::sim
