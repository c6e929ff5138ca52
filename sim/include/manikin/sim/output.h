#pragma once
// The output a deck asks for (OUTPUT_* elements collected by TIME_HISTORY_MB and
// TIME_HISTORY_CONTACT), compiled into channels of time-history files, one file per
// signal family (docs/file-formats.md, "Time histories").

#include <string>
#include <vector>

#include "manikin/core/time_history.h"
#include "manikin/injury/injury.h"
#include "manikin/sim/elements.h"

namespace manikin::sim {

enum class ChannelSource {
  kProbe,      // Model::probes[index]: OUTPUT_BODY, OUTPUT_BODY_REL, OUTPUT_JOINT_CONSTRAINT
  kJointDof,   // joint `index`, degree of freedom `component`, sub 0 POS, 1 VEL, 2 ACC
  kRestraint,  // restraint `index`, component `component`, sub: 0 deflection, 1 rate,
               //   2 load, 3 elastic, 4 damping, 5 friction
  kSensor,     // Model::sensors[index]
  kSwitch,     // Model::switches[index]: 1 on, 0 off
  kContact,    // Model::contact_probes[index], sub 0..2 force X Y Z, 3 resultant, 4 penetration
};

// What one OUTPUT_CONTACT column set reads: the force on the slave surfaces summed over
// `contacts` (one contact, or all of a SUM="ON" list) [N], in reference-space axes or in
// those of `axes_body` (CRDSYS="BODY"), and the deepest penetration among them [m].
struct ContactProbe {
  std::vector<int> contacts;
  BodyIndex axes_body = -1;
};

struct Channel {
  ChannelSource source = ChannelSource::kProbe;
  int index = 0;
  int component = 0;
  int sub = 0;
  TimeHistoryColumn column;  // column.filter: the FILTER asked for ("NONE", "CFC180", ...)
  int cfc = 0;               // its class (0: unfiltered)
  bool extended = false;     // EXTENDED_SAMPLING: sampled and filtered at every integration step
  // A resultant ("R") whose components are the three channels before it in the same list:
  // filtered, it is the norm of the filtered components (SAE J211/1: components first).
  bool resultant_of_previous = false;
  // The deck path of the element the column is about ("/Ped/HeadCG_lac", "/Ped/Human_jnt"):
  // column.signal is that element's NAME, or this path where two elements of one file share
  // the NAME (docs/file-formats.md, "Column names").
  std::string element_path;
};

// One time-history file: <base>.<family>.csv in the run directory.
struct OutputFileSpec {
  std::string base;  // FILENAME of the TIME_HISTORY_* element, or the deck's stem
  // lps lds lvl lac aps avl aac rds dvl rac frc trq jps jvl jac rtf rtt sns swi cntfrc
  std::string family;
  std::vector<Channel> channels;
  std::string file_name() const { return base + "." + family + ".csv"; }
};

// One INJURY.* element, compiled: the criterion and its parameters (manikin::injury), and
// the signals it reads — each the channels of one OUTPUT_* element, recorded for it whether
// or not a TIME_HISTORY file lists that output, with the output's FILTER and
// EXTENDED_SAMPLING. Per kind: HIC, 3 ms: {acceleration}; VC: {distance}; LOAD_CELL:
// {load}; NIJ, NKM, FNIC: {force, torque}; FFC: {force}; NIC: {T1 acceleration, head
// acceleration}; CTI: {acceleration, distance}. Vector signals have four channels X Y Z R,
// distances one.
struct Injury : injury::Criterion {
  std::vector<std::vector<Channel>> inputs;
};
using injury::InjuryKind;

}  // namespace manikin::sim
