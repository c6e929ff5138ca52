#pragma once
// The compiled force, sensor and switch elements of a Model (flat data, SI, indices).
// Their theory notes are docs/theory/restraints.md (restraints), docs/theory/contacts.md
// (contacts) and docs/theory/dynamics.md ("Sensors and switches").

#include <Eigen/Dense>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "manikin/core/characteristic.h"
#include "manikin/core/diagnostics.h"
#include "manikin/core/function.h"

namespace manikin::sim {

using LinkIndex = int;
using BodyIndex = int;
using JointIndex = int;
using SensorIndex = int;
using SwitchIndex = int;
constexpr int kWorld = -1;  // the reference space, as a parent or an attachment

// A coordinate system (or a point: its origin) fixed to the link that carries a body, or to
// the reference space (link == kWorld). Stored relative to the link frame so that its pose
// follows from the link kinematics directly.
struct AttachedFrame {
  LinkIndex link = kWorld;
  BodyIndex body = -1;                                 // -1 for the reference space
  Eigen::Matrix3d R_LF = Eigen::Matrix3d::Identity();  // frame axes in link axes
  Eigen::Vector3d p_LoFo_L = Eigen::Vector3d::Zero();  // [m] frame origin in the link frame
};

// ---------------------------------------------------------------------------- Restraints

enum class RestraintKind {
  kCardan,    // RESTRAINT.CARDAN: loads on the x-y-z Cardan angles of frame 2 relative to frame 1
  kJoint,     // RESTRAINT.JOINT: loads on a joint's degrees of freedom Q1..Qn (joint_coordinates.h)
  kSixDof,    // RESTRAINT.SIX_DOF: loads on D1..D3 (in frame-1 axes) and the Cardan angles R1..R3
              //   of a joint's frame 2 relative to its frame 1
  kPoint,     // RESTRAINT.POINT: loads along the axes of frame 1 on the position of point 2
  kFlexTors,  // RESTRAINT.FLEX_TORS: bending (angle between the z axes) and torsion (about z2)
  kKelvin,    // RESTRAINT.KELVIN: a spring-damper along the line between two points
};

// One characteristic in use: the coordinate it reads (deflection) and the one it loads.
// Coordinates per kind: CARDAN 0..2 = R1..R3; JOINT the joint's degrees of freedom in order;
// SIX_DOF 0..2 = D1..D3, 3..5 = R1..R3; POINT 0..2 = D1..D3; FLEX_TORS 0 = bending,
// 1 = torsion; KELVIN 0 = elongation.
// Stored flat in Model::restraint_components, each restraint's components contiguous.
struct RestraintComponent {
  int dof = 0;
  int load = 0;
  int characteristic = 0;   // index into Model::characteristics
  int hysteresis = 0;       // index into State::hysteresis
  bool rotational = false;  // an angle (R1..R3, bending, torsion), else a length
};

// The data the load loop reads; the restraint's name, path and deck location are in
// Model::restraint_name / _path / _loc (for reports), not here.
struct Restraint {
  RestraintKind kind = RestraintKind::kCardan;
  AttachedFrame frame1, frame2;  // coordinate systems, or the two points of KELVIN/POINT
  JointIndex joint = -1;         // JOINT and SIX_DOF
  int first_component = 0;       // into Model::restraint_components
  int ncomponents = 0;
  // SIX_DOF on a joint of one spherical or free primitive: the restraint's frames are the
  // joint's, so its coordinates are the joint's own degrees of freedom (from q and v).
  bool on_ball_joint = false;
  double undeformed_length = 0.0;  // [m] KELVIN
  double ramp_start = 0.0;         // [s] RAMP: load factor 0 before, 1 after ramp_end,
  double ramp_end = 0.0;           // [s]   linear in between (no ramp when equal)
  std::optional<PiecewiseLinear> bending_direction_scale;  // [-] of [rad] FLEX_TORS
};

// ---------------------------------------------------------------------------- Sensors

enum class SensorKind {
  kJointConstraint,  // SENSOR.JOINT_CONSTRAINT: constraint force [N] or torque [N*m] of a joint
  kBody,             // SENSOR.BODY: motion of a frame origin in the reference space
  kBodyRel,          // SENSOR.BODY_REL: relative motion of two points
};

enum class BodySignal { kLinPos, kLinDisp, kLinVel, kLinAcc, kAngPos, kAngVel, kAngAcc };
enum class RelSignal { kDist, kDistVel, kRelPos, kRelVel };

struct Sensor {
  std::string name;
  SourceLoc loc;
  SensorKind kind = SensorKind::kJointConstraint;
  JointIndex joint = -1;
  bool torque = false;      // JOINT_CONSTRAINT: TORQUE rather than FORCE
  bool child_side = false;  // JOINT_CONSTRAINT: SELECT_OBJECT CHILD
  int component = 0;        // 0..2 = X Y Z, 3 = R (resultant), 4 = XY (sqrt(x^2 + y^2))
  BodySignal body_signal = BodySignal::kLinPos;
  RelSignal rel_signal = RelSignal::kDist;
  AttachedFrame frame1, frame2;
  Eigen::Vector3d initial_position_W =
      Eigen::Vector3d::Zero();  // [m] BODY: origin at the start (LIN_DISP)
  // Axes a BODY vector signal is expressed in (OUTPUT_BODY CRDSYS): 0 the reference space,
  // 1 frame 1 (the body's coordinate system), 2 frame 2.
  int axes = 0;
  // OUTPUT_BODY CORRECT_AX="ON": LIN_ACC less the x and y components (reference axes) of
  // the acceleration fields acting on the body, so that a crash pulse given as a field
  // reads as the acceleration an accelerometer in the test would record (seed Tables 5.9
  // and 5.10, note 1); gravity along z is left in.
  bool correct_fields = false;
};

// ---------------------------------------------------------------------------- Surfaces

enum class SurfaceKind { kEllipsoid, kPlane, kCylinder };

// SURFACE.ELLIPSOID / .PLANE / .CYLINDER, fixed to a body's link or the reference space.
struct Surface {
  std::string name;
  std::string path;
  SourceLoc loc;
  SurfaceKind kind = SurfaceKind::kEllipsoid;
  AttachedFrame frame;  // surface frame on the link (planes: identity at the link origin)
  Eigen::Matrix3d R_BS = Eigen::Matrix3d::Identity();   // surface frame in the body frame
  Eigen::Vector3d p_BS = Eigen::Vector3d::Zero();       // [m]
  Eigen::Vector3d semi_axes = Eigen::Vector3d::Zero();  // [m] ellipsoid
  double degree = 2.0;                                  // [-] ellipsoid
  std::array<Eigen::Vector3d, 3> points;                // [m] plane corners, in link coordinates
  std::array<Eigen::Vector3d, 3> points_B;              // [m] plane corners, in body coordinates
  double radius = 0.0;                                  // [m] cylinder
  double length = 0.0;                                  // [m] cylinder
  int characteristic = -1;  // CHAR: index into Model::contact_characteristics, or -1
};

// ---------------------------------------------------------------------------- Facet surfaces

// FE_MODEL meshes of massless contact shells (docs/theory/facets.md): every node is carried
// rigidly by the body of its SUPPORT, so a facet surface moves with the multibody model and
// adds no degree of freedom.
struct FeNode {
  LinkIndex link = -1;                            // the supporting body's link (kWorld: fixed)
  Eigen::Vector3d p_L = Eigen::Vector3d::Zero();  // [m] position in the link frame
};

struct FeElement {
  std::array<int, 4> node = {-1, -1, -1, -1};  // Model::fe_nodes; node[3] = -1 for ELEMENT.TRIAD3
  int part = -1;                               // Model::fe_parts
  int nnodes() const { return node[3] < 0 ? 3 : 4; }
};

struct FePart {
  double thickness = 0.0;  // [m] PROPERTY.SHELL THICK: the contact surface lies at half of it
};

// FE_MODEL: its nodes and elements are the ranges [first, first + n) of the model's tables.
struct FeModel {
  std::string path;  // e.g. /S/Skin_fem, the node set's name in the kinematics file
  int first_node = 0, nnodes = 0;
  int first_element = 0, nelements = 0;
};

// A box of a group's node tree, in the link frame of its section (static: the nodes do not
// move on their link). A leaf holds nodes [first, first + count) of the group's order; an
// inner box its two children at `first` and `first + 1` (count = 0).
struct FeNodeBox {
  Eigen::Vector3f min, max;  // [m] padded outward to hold the double positions
  int first = 0, count = 0;
};

// The nodes of a group carried by one link, with the root of their box tree.
struct FeSection {
  LinkIndex link = -1;
  int root = 0;  // into FeGroup::boxes
};

// GROUP_FE: elements (by PART_LIST or ELEMENT_LIST) and the nodes they hold, ordered by
// section (the link that carries them) and, within one, by the leaves of its box tree.
struct FeGroup {
  std::string name;           // for reports
  std::vector<int> elements;  // Model::fe_elements
  std::vector<int> nodes;     // Model::fe_nodes
  std::vector<FeSection> sections;
  std::vector<FeNodeBox> boxes;
  double max_half_thickness = 0.0;  // [m] of its nodes' shells
};

// ---------------------------------------------------------------------------- Switches

enum class SwitchKind { kTime, kSensor, kLogic, kMultiPort };

// A token of a SWITCH.LOGIC expression in reverse Polish order.
struct LogicToken {
  enum Op { kSwitch, kAnd, kOr, kNot } op = kSwitch;
  SwitchIndex sw = -1;
};

struct Switch {
  std::string name;
  SourceLoc loc;
  SwitchKind kind = SwitchKind::kTime;
  double time = 0.0;               // [s] TIME
  SensorIndex sensor = -1;         // SENSOR
  double level = 0.0;              // SENSOR, in the sensor's unit
  double delay = 0.0;              // [s] SENSOR
  bool greater_equal = true;       // SENSOR: GE (true) or LE
  std::vector<LogicToken> logic;   // LOGIC, reverse Polish
  std::vector<SwitchIndex> ports;  // MULTI_PORT, in sequence order
};

// STATE.JOINT: unlocks joints when a switch turns on.
struct JointStateChange {
  SourceLoc loc;
  SwitchIndex sw = -1;
  std::vector<JointIndex> joints;
  // STIF_ROT / STIF_TRA: from the unlock on, the elastic loads of the rotational /
  // translational components of the restraints acting across each joint are scaled by
  // these (the residual stiffness of a fractured bone); absent: unchanged.
  std::optional<double> stiffness_scale_rotational, stiffness_scale_translational;
};

// ---------------------------------------------------------------------------- Prescribed motion

// MOTION.JOINT_POS / _VEL / _ACC on one scalar coordinate (a revolute or prismatic primitive):
// the coordinate's position, velocity or acceleration follows a function of time.
struct PrescribedMotion {
  SourceLoc loc;
  int link = 0;  // the primitive's link
  int kind = 0;  // 0 position, 1 velocity, 2 acceleration
  PiecewiseLinear function = PiecewiseLinear::Constant(0.0);  // [m | rad](/s)(/s) of time [s]

  // The coordinate's acceleration at time t (piecewise-linear positions have none between
  // their breakpoints; velocities their slope; accelerations their value).
  double Acceleration(double t) const {
    return kind == 0 ? 0.0 : kind == 1 ? function.Slope(t) : function.Evaluate(t);
  }
};

// ---------------------------------------------------------------------------- Contacts

// CONTACT.MB_MB: every master-slave surface pair that can touch. Pairs are ordered for the
// geometry query: A is the ellipsoid of an ellipsoid-plane or ellipsoid-cylinder pair, the
// master of an ellipsoid pair.
struct Contact {
  std::string name;
  std::string path;
  SourceLoc loc;
  double friction_coefficient = 0.0;                     // [-] FRIC_COEF
  std::optional<PiecewiseLinear> friction_function;      // [-] of slip speed [m/s] (FRIC_FUNC)
  double damping_coefficient = 0.0;                      // [N*s/m] DAMP_COEF of the contact
  std::optional<PiecewiseLinear> damping_amplification;  // [-] of penetration [m] (DAMP_AMP_FUNC)
  bool correct_initial = false;                          // INITIAL_TYPE="CORRECT"
  double boundary_width = 0.0;  // [m] of planes (BOUNDARY_WIDTH, INF allowed)
  int first_pair = 0;           // into Model::contact_pairs
  int npairs = 0;
  int first_fe_pair = 0;  // CONTACT.MB_FE: into Model::fe_contact_pairs
  int nfe_pairs = 0;
};

// One candidate pair (the hot data of the contact loop: indices only; the tables are pooled
// in Model::characteristics, names and deck locations are the contact's and surfaces').
struct ContactPair {
  int contact = 0;
  int surface_a = 0, surface_b = 0;  // Model::surfaces
  bool a_is_master = true;
  // The deck's master and slave surface (the pair itself is ordered for its query).
  int master() const { return a_is_master ? surface_a : surface_b; }
  int slave() const { return a_is_master ? surface_b : surface_a; }
  int characteristic = 0;  // Model::characteristics: force [N] of penetration [m], per CONTACT_TYPE
  int hysteresis = 0;      // index into State::hysteresis
};

// A CONTACT.MB_FE pair: the nodes of an FE group against one multibody surface, node to
// surface (docs/theory/facets.md): a node deeper than half its shell's thickness in the
// surface is pushed out along the surface's normal.
struct FeContactPair {
  int contact = 0;
  int surface = 0;  // Model::surfaces: an ellipsoid or a plane
  int group = 0;    // Model::fe_groups
  bool surface_is_master = true;
  // CONTACT_MODEL="STRESS": the characteristic gives a stress [Pa] of the penetration [m] and
  // a node carries it over its share of the area; "FORCE": a force [N] per node.
  bool stress = false;
  int characteristic = 0;    // Model::characteristics
  int first_hysteresis = 0;  // one state per node of the group, in the group's order
};

}  // namespace manikin::sim
