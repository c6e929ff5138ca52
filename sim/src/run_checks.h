#pragma once
// Private to the run (run.cc): the checks at the start and during a run, their reports
// (run.h, "Run checks"; docs/tools/manikin-sim.md, "Warnings of a run").

#include <string>
#include <vector>

#include "manikin/core/diagnostics.h"
#include "manikin/sim/forces.h"
#include "manikin/sim/model.h"
#include "manikin/sim/step.h"

namespace manikin::sim::run_detail {

// v with `digits` digits after the point.
std::string Fixed(double v, int digits);

// U0: the elastic energy in the restraints and contacts at the start, the load functions
// integrated from zero to each component's deflection (times the ramp and bending factors
// the evaluation applied) and to each touching pair's penetration (none for an overlap
// INITIAL_TYPE="CORRECT" forgives) [J].
double CalcStoredEnergy(const Model& m, const Data& d, const std::vector<PairDistance>& pairs);

// The <run>.contact_init.csv text (docs/file-formats.md, "Initial contacts").
std::string FormatContactInit(const Model& m, const std::vector<PairDistance>& pairs);

// The log's lines on the initial contacts: a summary (the pairs at or below contact, the
// deepest, the nearest apart), each pair at or below contact, and a warning for each pair
// that starts too deep (also added to `warnings`).
std::string DescribeInitialContacts(const Model& m, const std::vector<PairDistance>& pairs,
                                    const std::string& csv, std::vector<Diagnostic>& warnings);

// The energy check at one output time (run.h): the balance error e, the energy created c
// and the work done W.
struct EnergyCheck {
  double error = 0.0;      // [J] e
  double created = 0.0;    // [J] c
  double work_done = 0.0;  // [J] W
  double stored = 0.0;     // [J] U0
  bool failed() const;     // max(|e|, c) > kEnergyWarningFraction * max(W, kEnergyWarningFloor)
};
EnergyCheck CalcEnergyCheck(const Energy& e0, double stored, const Energy& e, const State& s,
                            double potential_swing);

// The warning of a failed energy check, at the element with the largest power.
Diagnostic EnergyWarning(const Model& m, const Data& d, const EnergyCheck& c, double time,
                         const std::string& deck);

}  // namespace manikin::sim::run_detail
