#pragma once
// Model and State: what a deck compiles into, and what changes during a run (STYLE.md §1).
//
// The multibody system is a forest of *links* hanging from the reference space. Every deck
// joint becomes one or more joint *primitives* (a revolute or prismatic axis, a spherical
// or a free joint), each moving one link; the links between the primitives of one joint
// are massless, and the last one carries the child body. All arrays are flat and indexed
// by typed indices; links are in topological order (a parent before its children).
// See docs/theory/dynamics.md for the frames and equations.

#include <Eigen/Dense>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "manikin/core/diagnostics.h"
#include "manikin/core/function.h"
#include "manikin/core/joint_types.h"
#include "manikin/core/spatial.h"
#include "manikin/sim/elements.h"
#include "manikin/sim/output.h"

namespace manikin::sim {

// The motion one joint primitive allows (the enum is defined with the joint table in
// libcore, manikin/core/joint_types.h), and its numbers of position and velocity coordinates.
using Primitive = manikin::Primitive;
int PrimitiveNq(Primitive p);
int PrimitiveNv(Primitive p);
// Motion subspace S (6 x nv) in link coordinates; constant for every primitive. At most six
// columns, stored inline (no heap allocation in the dynamics passes).
using MotionSubspace = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>;
MotionSubspace PrimitiveSubspace(Primitive p);

// A uniform acceleration field (gravity, a crash pulse) acting on some links:
// a(t) = constant + (f_x(t), f_y(t), f_z(t)) with the functions optional.
// A function that does not change with time is folded into `constant` at compile time, so
// that gravity written as a constant table has a potential energy.
struct AccelerationField {
  Eigen::Vector3d constant = Eigen::Vector3d::Zero();      // [m/s^2] in the reference space
  std::array<std::optional<PiecewiseLinear>, 3> function;  // [m/s^2] against time [s]
  std::vector<bool> on_link;                               // (nlink)

  Eigen::Vector3d At(double time) const {
    Eigen::Vector3d a = constant;
    for (int k = 0; k < 3; ++k) {
      if (function[k]) a[k] += function[k]->Evaluate(time);
    }
    return a;
  }
};

struct Model {
  // ---- Links (nlink), topological order.
  std::vector<LinkIndex> link_parent;  // kWorld for roots
  std::vector<Primitive> link_primitive;
  std::vector<SpatialTransform> link_X_tree;  // parent link frame -> primitive input frame
  std::vector<Matrix6d> link_inertia;  // spatial inertia about the link origin [kg, kg*m, kg*m^2]
  std::vector<double> link_mass;       // [kg]
  std::vector<Eigen::Vector3d> link_com;  // mass centre in link frame [m]
  std::vector<int> link_q;                // first position coordinate
  std::vector<int> link_v;                // first velocity coordinate
  std::vector<JointIndex> link_joint;     // the deck joint the primitive belongs to
  std::vector<BodyIndex> link_body;       // the body it carries, or -1 (massless link)
  std::vector<int> link_prescribed;       // index into `prescribed`, or -1

  // ---- Bodies (nbody): BODY.RIGID.
  std::vector<std::string> body_name;
  std::vector<std::string> body_path;    // e.g. /Ped/Head_bod
  std::vector<std::string> body_system;  // name of the system the body belongs to
  std::vector<SourceLoc> body_loc;
  std::vector<LinkIndex> body_link;
  std::vector<SpatialTransform> body_X_link;  // link frame (joint frame 2) -> body frame
  std::vector<double> body_mass;              // [kg]
  std::vector<Eigen::Vector3d> body_com;      // [m] mass centre in the body frame
  std::vector<Eigen::Matrix3d> body_inertia;  // [kg*m^2] about the mass centre, body axes

  // ---- Joints (njoint): the deck's JOINT.* elements.
  std::vector<std::string> joint_name;  // NAME
  std::vector<std::string> joint_path;  // full path, e.g. /Ped/HipL_jnt
  std::vector<JointType> joint_type;    // the JOINT.* element (JointTypeName: JOINT.SPHE)
  std::vector<SourceLoc> joint_loc;
  std::vector<LinkIndex> joint_first_link;
  std::vector<int> joint_nlinks;
  std::vector<BodyIndex> joint_child_body;
  // The joints' INITIAL.JOINT_POS layout (joint_coordinates.h), filled once after the tree
  // is built (BuildJointDofLayout): the number of degrees of freedom of each joint, and for
  // each link the degree of freedom each of its primitive's coordinates carries (-1: none).
  std::vector<int> joint_ndof;
  std::vector<std::array<int, 6>> link_dof;

  // ---- Coordinates.
  int nq = 0;
  int nv = 0;
  Eigen::VectorXd q0;               // initial positions (nq)
  Eigen::VectorXd v0;               // initial velocities (nv)
  std::vector<bool> joint_locked0;  // initial lock state (njoint)

  // ---- Loads and elements.
  std::vector<AccelerationField> fields;
  // Characteristics in use (CHARACTERISTIC.LOAD / .CONTACT as compiled for their user,
  // e.g. with a restraint's friction load), pooled: components and pairs refer by index.
  std::vector<LoadCharacteristic> characteristics;
  std::vector<Restraint> restraints;
  // Of each restraint (nrestraint), for reports and outputs: NAME, full path, deck location.
  std::vector<std::string> restraint_name, restraint_path;
  std::vector<SourceLoc> restraint_loc;
  std::vector<RestraintComponent> restraint_components;  // (ncomponent) by restraint, in order
  int nhysteresis = 0;                                   // hysteresis states of all characteristics
  std::vector<Sensor> sensors;
  std::vector<Switch> switches;
  std::vector<JointStateChange> joint_state_changes;
  std::vector<Surface> surfaces;
  // GROUP_MB elements: path and member surfaces (indices into surfaces), for the
  // kinematics file (the renderer colours by them).
  std::vector<std::pair<std::string, std::vector<int>>> surface_groups;
  std::vector<PrescribedMotion> prescribed;
  std::vector<Contact> contacts;
  std::vector<ContactPair> contact_pairs;
  // ---- Facet surfaces (FE_MODEL): nodes carried by bodies, shell elements, groups.
  std::vector<FeModel> fe_models;
  std::vector<FeNode> fe_nodes;
  std::vector<double> fe_node_area;       // [m^2] (nnode) its share of its elements' areas
  std::vector<double> fe_node_thickness;  // [m] (nnode) the thickest shell it is a node of
  std::vector<FeElement> fe_elements;
  std::vector<FePart> fe_parts;
  std::vector<FeGroup> fe_groups;
  std::vector<FeContactPair> fe_contact_pairs;

  // ---- Output (docs/file-formats.md).
  std::vector<Sensor> probes;                // signals of OUTPUT_BODY, _BODY_REL, _JOINT_CONSTRAINT
  std::vector<ContactProbe> contact_probes;  // signals of OUTPUT_CONTACT
  std::vector<OutputFileSpec> output_files;
  std::vector<Injury> injuries;  // INJURY.* (PEAK and INJURY files)
  // CONTROL_OUTPUT: PADDING_TIME [s], the length of the reflected end of a signal before it
  // is filtered; FILTER_IGNORE="ON": every signal written and evaluated unfiltered.
  double padding_time = 0.01;
  bool filter_ignore = false;
  std::string run_name;  // the deck's stem

  // ---- Analysis (CONTROL_ANALYSIS.TIME, CONTROL_OUTPUT).
  double time_start = 0.0;      // [s]
  double time_end = 0.0;        // [s]
  double time_step = 1e-5;      // [s]
  bool runge_kutta = false;     // INT_MTH RUNGE_KUTTA (else EULER)
  double output_step = 0.0;     // [s] time histories and JNTPOS (0: every step)
  double animation_step = 0.0;  // [s] kinematics file (0: output_step)

  int nlink() const { return static_cast<int>(link_parent.size()); }
  int nbody() const { return static_cast<int>(body_name.size()); }
  int njoint() const { return static_cast<int>(joint_name.size()); }

  // Appends a link; returns its index. Coordinates are allocated in order.
  LinkIndex AddLink(LinkIndex parent, Primitive p, const SpatialTransform& X_tree,
                    JointIndex joint);
  // Attaches a rigid body (mass, centre and inertia about the centre, in the body frame)
  // to `link`, whose frame is at body_X_link from the body frame.
  BodyIndex AddBody(const std::string& name, LinkIndex link, const SpatialTransform& X_body_link,
                    double mass, const Eigen::Vector3d& com_B, const Eigen::Matrix3d& I_com_B);
  // Identity quaternions and zeros in q0/v0 for everything added so far.
  void ResetInitialState();
  // The positions of the design configuration, in which the deck gives its geometry: every
  // joint coordinate zero (identity rotations).
  Eigen::VectorXd NeutralPositions() const;
};

// What changes during a run.
struct State {
  double time = 0.0;                        // [s]
  Eigen::VectorXd q;                        // (nq)
  Eigen::VectorXd v;                        // (nv)
  std::vector<bool> locked;                 // (njoint)
  std::vector<HysteresisState> hysteresis;  // (nhysteresis) extremes of every characteristic
  std::vector<bool> switch_on;              // (nswitch)
  std::vector<double> switch_armed;  // [s] (nswitch) when a sensor condition first held; NaN if not
  std::vector<int> port_count;       // (nswitch) MULTI_PORT: ports fired so far
  // Energy bookkeeping [J], integrated over the run (docs/theory/dynamics.md, "Energy").
  double work_elements = 0.0;        // power of restraint and contact loads
  double work_dissipated = 0.0;      // damping and friction parts of it (<= 0)
  double work_fields = 0.0;          // power of the time-varying parts of the fields
  double work_prescribed = 0.0;      // power of the loads that drive prescribed motion
  double work_external_gross = 0.0;  // the last two step by step in absolute value: work
                                     //   done on the model from outside, in and out
  // Run checks (run.h): output times at which the energy balance was off by more than
  // kEnergyWarningFraction of the work done; the first is reported.
  int energy_warnings = 0;
  std::vector<double> contact_offset;  // [m] (npairs) INITIAL_TYPE="CORRECT": ignored penetration
  // [-] (nrestraint) factors on the elastic loads of rotational / translational components,
  // set by STATE.JOINT STIF_ROT / STIF_TRA when it unlocks a joint the restraint acts across.
  std::vector<double> restraint_scale_rotational, restraint_scale_translational;
};

State MakeInitialState(const Model& model);

// The body on a joint's parent side (the nearest link above the joint that carries one),
// or -1 for the reference space.
BodyIndex ParentBodyOfJoint(const Model& model, JointIndex joint);

}  // namespace manikin::sim
