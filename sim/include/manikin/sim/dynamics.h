#pragma once
// Kinematics and dynamics of the link forest (docs/theory/dynamics.md):
//   ForwardKinematics  poses and spatial velocities of every link
//   ForwardDynamics    accelerations by the articulated-body algorithm, O(n)
//   InverseDynamics    generalised forces and transmitted joint wrenches (RNEA)
//   MassMatrix         joint-space inertia by the composite-rigid-body algorithm
// Loads enter as spatial forces on links (in link coordinates). Locked joints have zero
// velocity and acceleration; their primitives are treated as fixed.

#include <Eigen/Dense>
#include <vector>

#include "manikin/sim/model.h"

namespace manikin::sim {

struct Kinematics {
  std::vector<SpatialTransform> X_link_parent;  // parent link frame -> link frame
  std::vector<SpatialTransform> X_link_world;   // reference space -> link frame
  std::vector<Vector6d> v_link;                 // spatial velocity, link coordinates
};

// The primitive's joint transform X_J(q): input frame -> link frame.
SpatialTransform PrimitiveTransform(Primitive p, const double* q);

void ForwardKinematics(const Model& model, const State& state, Kinematics& kin);

// External spatial forces per link (link coordinates) from the acceleration fields at
// time t; gravity-like fields act at each link's mass centre.
// With varying_only, only the time-varying parts (a(t) - constant), whose work is not in
// FieldPotentialEnergy.
void CalcFieldForces(const Model& model, const Kinematics& kin, double time,
                     std::vector<Vector6d>& f_ext, bool varying_only = false);

// Generalised accelerations for generalised forces `tau` (nv) and external link forces.
// Optionally the spatial acceleration of every link (link coordinates) and the wrench each
// link's primitive transmits from its parent into the link, f = I^A a + p^A (Featherstone
// section 7.3; link coordinates, about the link origin).
Eigen::VectorXd ForwardDynamics(const Model& model, const State& state, const Kinematics& kin,
                                const Eigen::VectorXd& tau, const std::vector<Vector6d>& f_ext,
                                std::vector<Vector6d>* a_link = nullptr,
                                std::vector<Vector6d>* f_joint = nullptr);

// Generalised forces (nv) equivalent to external link forces: tau_i = S_i^T sum of the
// forces on the subtree of link i. Their product with v is the power of f_ext.
Eigen::VectorXd GeneralisedForces(const Model& model, const State& state, const Kinematics& kin,
                                  const std::vector<Vector6d>& f_ext);
// The same into `tau` (resized to nv), reusing its storage.
void GeneralisedForces(const Model& model, const State& state, const Kinematics& kin,
                       const std::vector<Vector6d>& f_ext, Eigen::VectorXd& tau);

// Generalised forces that produce accelerations `qdd`, and the wrench each link's joint
// primitive transmits from its parent into the link (link coordinates), in `f_joint`.
Eigen::VectorXd InverseDynamics(const Model& model, const State& state, const Kinematics& kin,
                                const Eigen::VectorXd& qdd, const std::vector<Vector6d>& f_ext,
                                std::vector<Vector6d>* f_joint = nullptr);

// Joint-space inertia matrix H(q) (nv x nv); locked joints get identity rows/columns.
Eigen::MatrixXd MassMatrix(const Model& model, const State& state, const Kinematics& kin);

// Kinetic energy [J] and the potential energy of the constant parts of the fields [J].
double KineticEnergy(const Model& model, const Kinematics& kin);
double FieldPotentialEnergy(const Model& model, const Kinematics& kin);
// Linear and angular momentum about the reference-space origin, in reference coordinates.
Vector6d Momentum(const Model& model, const Kinematics& kin);

}  // namespace manikin::sim
