#pragma once
// The degrees of freedom of a deck joint in the convention of INITIAL.JOINT_POS:
// translations D1..D3 [m] and successive rotations R1..R3 [rad] (docs/theory/dynamics.md,
// "Joint coordinates"). The solver's own coordinates are per primitive (quaternions for
// spherical and free primitives); this module converts between the two, for restraints on
// joint degrees of freedom (RESTRAINT.JOINT), OUTPUT_JOINT_DOF and the JNTPOS file.
//
// The degrees of freedom of each joint type, in order (Q1, Q2, ... of RESTRAINT.JOINT), and
// which primitive coordinate carries each, are those of the joint table (JointTypes() in
// manikin/core/joint_types.h).
// Three rotations are the successive x-y-z angles of the primitive's quaternion; their
// rates and loads map through the Cardan rate matrix E (see CardanRateMatrix).

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "manikin/sim/model.h"

namespace manikin::sim {

// Names of the degrees of freedom of a joint type, in order (the joint table's, as strings).
const std::vector<std::string>& JointDofNames(JointType joint_type);

// Fills model.joint_ndof and model.link_dof from the joint table, once the tree is built,
// so that the functions below need no lookups in the step. Each joint's links must be the
// table's primitives of its type (or their driven form); std::invalid_argument otherwise.
void BuildJointDofLayout(Model& model);

// For successive x-y-z angles phi, the matrix E(phi) with w = E * dphi/dt, w the angular
// velocity of the rotated frame relative to the base, expressed in the base frame.
// det E = cos(phi2): singular at phi2 = +-pi/2 (gimbal lock).
Eigen::Matrix3d CardanRateMatrix(const Eigen::Vector3d& phi);

// E^-T with the determinant kept at least `min_det` in magnitude: torque in the base frame
// from loads on the three angles (tau . w = Q . dphi/dt). Returns whether it was guarded.
bool CardanLoadMap(const Eigen::Vector3d& phi, double min_det, Eigen::Matrix3d& E_inv_T);
// The successive x-y-z angles phi of R and CardanLoadMap(phi) at once, the sines and
// cosines taken from R's entries (no trigonometric calls away from the singularity).
bool CardanAnglesAndLoadMap(const Eigen::Matrix3d& R, double min_det, Eigen::Vector3d& phi,
                            Eigen::Matrix3d& E_inv_T);

// Degrees of freedom of joint j: values and rates (size JointDofNames(type).size()).
void CalcJointDofs(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                   JointIndex j, std::vector<double>& values, std::vector<double>* rates);

// What the degrees of freedom of a joint's ball primitive (spherical or free; a joint has at
// most one) leave for its load map, so that a restraint on the joint computes the angles
// once per evaluation: the primitive's rotation and the Cardan load map E^-T guarded at
// kJointLoadMinDet.
inline constexpr double kJointLoadMinDet = 1e-2;  // [-] smallest |cos(phi2)| of the load map
struct JointBallMap {
  LinkIndex link = -1;  // the ball primitive's link, -1 when the joint has none
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();        // its rotation (input -> child)
  Eigen::Matrix3d E_inv_T = Eigen::Matrix3d::Identity();  // E^-T guarded at kJointLoadMinDet
  bool guarded = false;                                   // whether the guard acted
};
// CalcJointDofs (the same values and rates, bit for bit), also filling `ball`.
void CalcJointDofs(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                   JointIndex j, std::vector<double>& values, std::vector<double>& rates,
                   JointBallMap& ball);

// Second derivatives of the degrees of freedom of joint j at accelerations qdd (nv):
// [m/s^2 | rad/s^2], the accelerations OUTPUT_JOINT_DOF writes (exact, also for rotations
// held by quaternions).
void CalcJointDofAccelerations(const Model& model, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& v, const Eigen::VectorXd& qdd, JointIndex j,
                               std::vector<double>& acc);

// Adds the generalised loads Q (one per degree of freedom, power Q . rates) of joint j to
// the primitive generalised forces tau (nv).
void AddJointDofLoads(const Model& model, const Eigen::VectorXd& q, JointIndex j, const double* Q,
                      Eigen::VectorXd& tau);
// The same with the ball primitive's rotation and map from CalcJointDofs at the same q.
void AddJointDofLoads(const Model& model, const JointBallMap& ball, JointIndex j, const double* Q,
                      Eigen::VectorXd& tau);

}  // namespace manikin::sim
