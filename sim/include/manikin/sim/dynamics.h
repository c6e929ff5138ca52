#pragma once
// Kinematics and dynamics of the link forest (docs/theory/dynamics.md):
//   ForwardKinematics  poses and spatial velocities of every link
//   ForwardDynamics    accelerations by the articulated-body algorithm, O(n)
//   InverseDynamics    generalised forces and transmitted joint wrenches (RNEA)
//   MassMatrix         joint-space inertia by the composite-rigid-body algorithm
// Loads enter as spatial forces on links (in link coordinates). Locked joints have zero
// velocity and acceleration; their primitives are treated as fixed.

#include <Eigen/Dense>
#include <utility>
#include <vector>

#include "manikin/sim/model.h"

namespace manikin::sim {

struct Kinematics {
  std::vector<SpatialTransform> X_link_parent;  // parent link frame -> link frame
  std::vector<SpatialTransform> X_link_world;   // reference space -> link frame
  std::vector<Vector6d> v_link;                 // spatial velocity, link coordinates
  // The joint transforms of links without active freedom (locked, fixed) are kept from
  // evaluation to evaluation while their coordinates stay as in q_kept (a Kinematics, like
  // an AbaWorkspace, serves one model).
  std::vector<char> kept;  // (nlink) X_link_parent is X_J(q_kept) X_tree
  Eigen::VectorXd q_kept;  // (nq)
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

// Workspace of the articulated-body algorithm (per link; only the entries of a link's own
// primitive kind are used). Sized on first use and reused, so that a step allocates
// nothing; it lives in the caller's Data (step.h), never in hidden static storage.
// The kernels of each primitive kind use its constant subspace S by column selection, so
// U = I^A S is a column block of I^A and is not stored.
struct AbaWorkspace {
  std::vector<int> nv;             // (nlink) active degrees of freedom
  std::vector<Matrix6d> IA;        // (nlink) articulated inertias
  std::vector<Vector6d> pA, c, a;  // (nlink) bias forces, velocity products,
                                   //   spatial accelerations
  // Spherical primitives (S = [1; 0]): D^-1 and u = tau - S^T p^A.
  std::vector<Eigen::Matrix3d> Dinv3;
  std::vector<Eigen::Vector3d> u3;
  // Free primitives (S = 1): the link's acceleration (I^A)^-1 (tau - p^A), solved in pass 2.
  std::vector<Vector6d> a6;
  // One-axis primitives (revolute, prismatic; S = e_axis): the scalars D and u.
  std::vector<double> D1, u1;

  // Composite bodies (docs/theory/dynamics.md, "Composite bodies"). A link without active
  // freedom below another link (its joint locked, or a bracket) moves rigidly with its
  // nearest ancestor that has freedom, its composite root, as a *member* of it. With
  // merge_locked, the articulated-body passes run over the roots only: a root carries the
  // inertia of its members, and the members' loads, accelerations and transmitted wrenches
  // are carried over by their constant transforms. The result equals the link-by-link
  // passes to round-off (off: the reference a test compares against). The composites are
  // built for the lock state in `composite_locked` and rebuilt at the step a joint is
  // locked or released (a fracture splits them), into the same storage.
  bool merge_locked = true;
  bool composite_built = false;
  bool composite_merged = false;       // built with merge_locked
  std::vector<bool> composite_locked;  // (njoint) the lock state they were built for
  Eigen::VectorXd composite_q;         // (nq) and the positions (members' are read)
  std::vector<std::pair<int, int>> composite_q_ranges;  // members' [first, end) in q
  std::vector<char> member;                             // (nlink) 1: a member of composite_root
  std::vector<LinkIndex> composite_root;   // (nlink) the root a link moves with (itself)
  std::vector<SpatialTransform> X_member;  // (nlink) members: root frame -> member frame
  std::vector<Matrix6d> I_composite;       // (nlink) roots: own and members' inertia
  std::vector<char> composite_massive;     // (nlink) roots: the composite has mass
  std::vector<SpatialTransform> X_up;      // (nlink) roots below a member: parent's root
                                           //   frame -> link frame, this evaluation
  int nmembers = 0;                        // links merged into a root
  int composite_generation = 0;            // counts the builds (element caches key on it)
};

// Brings the composites of `ws` up to date with the lock state and positions of `state`
// (`kin` at that state): a no-op when they are, a rebuild into the same storage when not.
// ForwardDynamics calls it; the step calls it before the loads, so that the restraints can
// tell which of them act within one composite (forces.h).
void UpdateComposites(const Model& model, const State& state, const Kinematics& kin,
                      AbaWorkspace& ws);
// Whether links a and b (not the reference space) move as one rigid body in the composites
// of `ws` (after UpdateComposites).
inline bool SameComposite(const AbaWorkspace& ws, LinkIndex a, LinkIndex b) {
  return a >= 0 && b >= 0 && ws.composite_root[a] == ws.composite_root[b];
}

// Generalised accelerations `qdd` (nv) for generalised forces `tau` (nv) and external link
// forces, through the workspace `ws`. Optionally the spatial acceleration of every link
// (link coordinates) and the wrench each link's primitive transmits from its parent into
// the link, f = I^A a + p^A (Featherstone section 7.3; link coordinates, about the link
// origin). Allocates nothing once `ws`, `qdd` and the outputs have their sizes. Without
// `every_wrench`, f_joint is filled only for the members of composites and the roots
// right below a member (what the Newton-Euler sums within composites need); the others
// are left as they were, and JointWrench (step.h) gives any link's from the workspace.
void ForwardDynamics(const Model& model, const State& state, const Kinematics& kin,
                     const Eigen::VectorXd& tau, const std::vector<Vector6d>& f_ext,
                     AbaWorkspace& ws, Eigen::VectorXd& qdd,
                     std::vector<Vector6d>* a_link = nullptr,
                     std::vector<Vector6d>* f_joint = nullptr, bool every_wrench = true);
// The same with a workspace of its own (for tests and one-off evaluations).
Eigen::VectorXd ForwardDynamics(const Model& model, const State& state, const Kinematics& kin,
                                const Eigen::VectorXd& tau, const std::vector<Vector6d>& f_ext,
                                std::vector<Vector6d>* a_link = nullptr,
                                std::vector<Vector6d>* f_joint = nullptr);

// Generalised forces (nv) equivalent to external link forces: tau_i = S_i^T sum of the
// forces on the subtree of link i. Their product with v is the power of f_ext.
Eigen::VectorXd GeneralisedForces(const Model& model, const State& state, const Kinematics& kin,
                                  const std::vector<Vector6d>& f_ext);
// The same into `tau` (resized to nv), with `subtree` (nlink) as the workspace of the
// subtree sums; both reuse their storage.
void GeneralisedForces(const Model& model, const State& state, const Kinematics& kin,
                       const std::vector<Vector6d>& f_ext, Eigen::VectorXd& tau,
                       std::vector<Vector6d>& subtree);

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
