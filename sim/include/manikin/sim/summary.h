#pragma once
// The model summary of `manikin-check --summary` (docs/tools/manikin-check.md): what an
// engineer checks first after editing a deck — each body's mass, centre of gravity and
// principal moments of inertia in the initial posture, each system's total mass and centre
// of gravity, the joints and their degrees of freedom, the contacts and their pair counts.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "manikin/sim/model.h"

namespace manikin::sim {

struct BodySummary {
  std::string name, system;
  double mass = 0.0;      // [kg]
  Eigen::Vector3d cog_W;  // [m] centre of gravity in the reference space, initial posture
  std::array<double, 3> principal{};  // [kg*m^2] principal moments about the centre, ascending
};

struct SystemSummary {
  std::string name;
  int nbody = 0, njoint = 0, ndof = 0;
  double mass = 0.0;                                // [kg]
  Eigen::Vector3d cog_W = Eigen::Vector3d::Zero();  // [m] (zero when massless)
};

struct ContactSummary {
  std::string name;
  int npairs = 0;  // candidate surface pairs
};

struct ModelSummary {
  std::vector<BodySummary> bodies;     // deck order
  std::vector<SystemSummary> systems;  // in the order their first body appears
  SystemSummary total;                 // all bodies and joints ("" name)
  std::vector<std::pair<JointType, int>>
      joints_by_type;  // joint type -> count, in the order first met
  int nlocked = 0;     // joints locked at the start
  std::vector<ContactSummary> contacts;
  int npairs = 0;
};

// The summary of `model` in its initial state (MakeInitialState).
ModelSummary CalcModelSummary(const Model& model);

// As text: one table of bodies, one of systems, the joints and the contacts.
std::string FormatModelSummary(const ModelSummary& summary);

}  // namespace manikin::sim
