#pragma once
// The deck compiler's private context: the Compiler class, whose passes (tree and joints,
// loads and restraints, sensors and switches, contacts, outputs) are defined in
// compile_tree.cc, compile_loads.cc, compile_sensors.cc, compile_contacts.cc and
// compile_outputs.cc, and the small readers of attributes they share. Not installed.

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "manikin/core/assert.h"
#include "manikin/core/check.h"
#include "manikin/core/geometry.h"
#include "manikin/core/number.h"
#include "manikin/core/output_file.h"
#include "manikin/core/rotation.h"
#include "manikin/core/schema.h"
#include "manikin/core/text.h"
#include "manikin/injury/criteria.h"
#include "manikin/injury/filter.h"
#include "manikin/injury/injury.h"
#include "manikin/sim/compile.h"
#include "manikin/sim/dynamics.h"
#include "manikin/sim/joint_coordinates.h"

namespace manikin::sim::compile_detail {

using injury::CfcClassOf;
using injury::CfcCoefficients;
using injury::ResolveTableKey;

// Reads numbers quietly: the checker has reported malformed values already.
inline std::optional<std::vector<double>> Numbers(const DeckIndex& ix, ElementIndex e,
                                                  std::string_view attr, size_t count) {
  const Attribute* a = ix.at(e).node->FindAttribute(attr);
  if (!a) return std::nullopt;
  const EvalResult r = ix.EvaluateList(e, a->value);
  if (!r.ok || (count && r.values.size() != count)) return std::nullopt;
  return r.values;
}

// The value of a numeric attribute, or `fallback` when it is absent: for attributes whose
// schema row has no default (the compiler's meaning of "not given" is stated at the call).
inline double Number(const DeckIndex& ix, ElementIndex e, std::string_view attr, double fallback) {
  const auto v = Numbers(ix, e, attr, 1);
  return v ? (*v)[0] : fallback;
}

// The schema's default of attribute `attr` of element e's kind, as a number. A schema row
// without a numeric default is a broken invariant of the compiler (it asked for one), not
// bad input: a MANIKIN_ASSERT naming the element and attribute (NaN where asserts are off,
// which the run's blow-up check would stop; every compile test reaches every call).
inline double SchemaDefault(const DeckIndex& ix, ElementIndex e, std::string_view attr) {
  const std::string& element = ix.at(e).node->name;
  const ElementSpec* spec = FindElementSpec(element);
  const AttributeSpec* a = spec ? FindAttributeSpec(*spec, attr) : nullptr;
  const std::optional<double> d = a ? ParseNumber(a->default_value) : std::nullopt;
  MANIKIN_ASSERT(d,
                 "the schema gives " + element + " " + std::string(attr) + " no numeric default");
  return d.value_or(std::numeric_limits<double>::quiet_NaN());
}

// The value of a numeric attribute, or the schema's default when it is absent (the one
// place defaults are written is the schema table).
inline double Number(const DeckIndex& ix, ElementIndex e, std::string_view attr) {
  const double fallback = SchemaDefault(ix, e, attr);  // checked even when the value is given
  const auto v = Numbers(ix, e, attr, 1);
  return v ? (*v)[0] : fallback;
}

inline Eigen::Vector3d Vec3(const DeckIndex& ix, ElementIndex e, std::string_view attr) {
  const auto v = Numbers(ix, e, attr, 3);
  return v ? Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]) : Eigen::Vector3d::Zero();
}

// The last part of a deck path: "/Ped/Human_jnt" -> "Human_jnt".
inline std::string LastName(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

inline ElementIndex Ref(const DeckIndex& ix, ElementIndex e, std::string_view attr, uint32_t cls) {
  const Attribute* a = ix.at(e).node->FindAttribute(attr);
  if (!a) return kNoElement;
  return ix.Resolve(e, ix.SubstituteText(e, a->value, nullptr), cls).element;
}

// A choice or keyword attribute, its DEFINE references substituted, blanks trimmed (the
// checker validates the substituted text, so the compiler must read the same).
inline std::string Choice(const DeckIndex& ix, ElementIndex e, std::string_view attr) {
  const Attribute* a = ix.at(e).node->FindAttribute(attr);
  if (!a) return "";
  return std::string(Trim(ix.SubstituteText(e, a->value, nullptr)));
}

inline Axis AxisOf(std::string_view s, Axis fallback) {
  if (s == "X") return 0;
  if (s == "Y") return 1;
  if (s == "Z") return 2;
  return fallback;
}

// A frame on a body (or in the reference space): the body and the frame's pose in it.
struct Frame {
  ElementIndex body = kNoElement;  // BODY.RIGID, or kNoElement for the reference space
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

struct FeScratch;  // compile_fe.cc

class Compiler {
 public:
  Compiler(const DeckIndex& ix, Diagnostics& diag) : ix_(ix), diag_(diag) {}

  std::optional<Model> Run();

 private:
  struct JointInfo {
    ElementIndex element;
    Frame parent;  // J1 on the parent body
    Frame child;   // J2 on the child body
  };

  // The frame of a CRDSYS_OBJECT_1/2.MB or .REF child of `owner`.
  std::optional<Frame> FrameOf(ElementIndex owner, std::string_view mb, std::string_view ref);

  void CollectJoints();

  void BuildTree();

  void AddJoint(const JointInfo& j);

  // INITIAL.JOINT_POS / _VEL / _STATUS into q0, v0 and the lock flags.
  void InitialState();

  // INITIAL.MB_VEL: the system starts as one rigid body with the twist (ANG_VEL, LIN_VEL
  // at CENTRE). Joints inside the system keep their relative velocities; each joint that
  // hangs the system from the reference space takes the twist, solved from the Jacobian
  // of its child link (least squares: a joint without the needed freedom gets the part
  // along its axes, with a warning).
  void SystemVelocities();

  void JointPosition(ElementIndex e, JointIndex j);

  // V1..V3: rates of D1..D3; V4..V6: angular velocity of the child joint frame relative to
  // the parent one, in the parent joint frame, projected in least squares onto what the
  // joint's rotations can carry at its initial position (a warning names the element and
  // the residual when they cannot carry all of it, or a V1..V3 the joint has no D for).
  void JointVelocity(ElementIndex e, JointIndex j);

  // A function element as used by `user`: the FUNCTION.XY, scaled by every FUNC_MOD that
  // names it and then by the user's own FUNC_USAGE.2D child for it (if any).
  std::optional<PiecewiseLinear> UsedFunction(ElementIndex user, ElementIndex function);

  // LOAD.SYSTEM_ACC: an acceleration field on the listed systems (or ALL).
  void Fields();

  // MOTION.JOINT_POS / _VEL / _ACC: each given D or R function drives the scalar primitive
  // that carries that degree of freedom; the initial state follows the functions.
  void Motions();

  void Control();

  // A deck frame (body element + pose in the body) as a frame on the body's link.
  std::optional<AttachedFrame> Attach(ElementIndex user, const Frame& f);

  std::optional<AttachedFrame> AttachedCrdsys(ElementIndex owner, std::string_view mb,
                                              std::string_view ref);

  // A POINT_OBJECT_n.MB / .REF child of `owner` as a point (frame origin).
  std::optional<AttachedFrame> AttachedPoint(ElementIndex owner, int n);

  // CHARACTERISTIC.LOAD / .CONTACT as data; nullopt (with a diagnostic) when unusable.
  std::optional<LoadCharacteristic> Characteristic(ElementIndex user, ElementIndex c);

  // Adds a component that reads coordinate `dof` and loads `load`, with its own hysteresis.
  void AddComponent(Restraint& r, ElementIndex user, ElementIndex ch_element, int dof, int load,
                    double friction = 0.0, double extra_damping = 0.0);

  void Restraints();

  static int DofIndex(std::string_view dof);

  // Joint frame 1 (on the parent) or 2 (the last link's frame, on the child) of joint j.
  AttachedFrame JointFrame(JointIndex j, bool child);

  // Pose of an attached frame at the initial state.
  std::pair<Eigen::Matrix3d, Eigen::Vector3d> InitialPose(const AttachedFrame& f);

  // COINCIDE_POINT: moves point 2 onto the origin of frame 1 (2_WITH_1) or frame 1's origin
  // onto point 2 (1_WITH_2) at time zero, by changing where it sits on its link.
  void Coincide(Restraint& r, bool two_with_one);

  // COMP: 0..2 = X Y Z, 3 = R, 4 = XY (SENSOR.JOINT_CONSTRAINT only, by the schema).
  static int Component(std::string_view c);

  void Sensors();

  void Switches();

  // LOGIC_EXPRESSION: switch IDs or names with AND, OR, NOT and parentheses, NOT binding
  // tightest and AND before OR; compiled to reverse Polish order (shunting yard).
  void CompileLogic(ElementIndex e, Switch& sw);

  void JointStateChanges();

  void Surfaces();

  void SurfaceGroups();

  // The surfaces a MASTER_SURFACE / SLAVE_SURFACE list names, groups expanded.
  std::vector<int> SurfaceList(ElementIndex e, std::string_view attr, int depth = 0);

  // The characteristic CHAR of a surface, compiled once.
  // The characteristic of a surface's CHAR; `missing` when it has none (no diagnostic:
  // ReportSurfacesWithoutChar reports them by contact and side).
  std::optional<LoadCharacteristic> SurfaceCharacteristic(ElementIndex user, int surface,
                                                          bool& missing);
  void ReportSurfacesWithoutChar(ElementIndex e, std::string_view side, const std::string& type,
                                 const std::vector<int>& missing);
  // The index in Model::characteristics of `ch`: an equal one among `pooled` (the ones this
  // contact added), or `ch` appended (and added to `pooled`).
  int PooledCharacteristic(std::vector<int>& pooled, LoadCharacteristic ch);

  // Springs in series: the penetration at force F is the sum of both sides' deflections,
  // exact for piecewise-linear increasing load functions at their breakpoints.
  std::optional<LoadCharacteristic> Series(ElementIndex user, const LoadCharacteristic& a,
                                           const LoadCharacteristic& b);

  // FE_MODEL: nodes (each on the body of its SUPPORT, from its design position), shell
  // elements, parts and GROUP_FE (compile_fe.cc).
  void FeModels();
  void FeNodes(FeScratch& x);     // COORDINATE.CARTESIAN
  void FeParts(FeScratch& x);     // PART with its PROPERTY.SHELL and material
  void FeElements(FeScratch& x);  // ELEMENT.TRIAD3 / QUAD4
  // SUPPORT: each node on one body, at its design position in the body's link frame; the
  // nodes and their areas into the model.
  void FeSupports(FeScratch& x, const Kinematics& design);
  void FeGroups();  // GROUP_FE

  // The GROUP_FE a MASTER_SURFACE / SLAVE_SURFACE list names (Model::fe_groups).
  std::vector<int> FeGroupList(ElementIndex e, std::string_view attr);

  // CONTACT.MB_FE `e`: a pair of each multibody surface of one side with each FE group of
  // the other, with the characteristic its CONTACT_TYPE takes; false (with a diagnostic)
  // when the contact cannot be compiled.
  bool FeContactPairs(ElementIndex e, ElementIndex force_char, const std::string& type);

  void Contacts();

  // The TIME_HISTORY_* lists: every OUTPUT_* they name (or ALL of a kind) becomes channels.
  void Outputs();

  // INJURY.* elements: the signals each reads, recorded for it, and its parameters.
  void Injuries();

  // The distance between the two points of OUTPUT_BODY_REL `o` (whatever its SIGNAL_TYPE),
  // with the output's FILTER: the deflection of VC and CTI.
  std::vector<Channel> DistanceChannel(ElementIndex o);

  // The channels of output element `o`, each with the family of the file it belongs in,
  // its FILTER and its sampling; adds the probes they read to the model.
  std::vector<std::pair<std::string, Channel>> OutputChannels(ElementIndex o);

  // The FILTER and sampling of output `o` on one of its channels. A filter that cannot be
  // designed at the output step (its design frequency above the Nyquist frequency) moves
  // the channel to the integration step, said once per filter class.
  void SetFilter(ElementIndex o, Channel& c);

  double OutputStep() const {
    return model_.output_step > 0 ? model_.output_step : model_.time_step;
  }

  // Whether class `cfc` can be designed at sample interval dt (J211's design frequency below
  // the Nyquist frequency).
  static bool FilterFits(int cfc, double dt);

  // Receives each channel an output element makes, with the family of its file.
  using AddChannel = std::function<void(const std::string& family, Channel c)>;
  void OutputChannelsOf(ElementIndex o, const AddChannel& add);
  void AddProbes(ElementIndex o, const std::string& name, Sensor sn, const std::string& family,
                 const char* unit, bool vector, const AddChannel& add);
  void BodyOutputChannels(ElementIndex o, const std::string& name, const AddChannel& add);
  void ContactOutputChannels(ElementIndex o, const std::string& name, const AddChannel& add);
  void RestraintOutputChannels(ElementIndex o, const AddChannel& add);

  std::string RestraintDofName(const Restraint& r, int dof) const;

  static const char* SensorUnit(const Sensor& sn);

  static std::string Stem(const std::string& path);

  const DeckIndex& ix_;
  Diagnostics& diag_;
  Model model_;
  std::vector<ElementIndex> bodies_;
  std::vector<JointInfo> joints_;
  std::map<ElementIndex, int> joint_of_child_;
  std::map<ElementIndex, BodyIndex> body_index_;
  std::vector<ElementIndex> body_element_;  // BodyIndex -> BODY.RIGID
  std::map<ElementIndex, JointIndex> joint_index_;
  std::map<ElementIndex, int> restraint_index_;
  std::map<ElementIndex, SensorIndex> sensor_index_;
  std::map<ElementIndex, SwitchIndex> switch_index_;
  std::set<ElementIndex> warned_unload_;
  std::set<ElementIndex> prescribed_joints_;
  std::map<std::tuple<ElementIndex, bool, int>, std::vector<Channel>>
      injury_inputs_;              // (output, distance, child)
  bool extended_all_ = false;      // CONTROL_OUTPUT EXTENDED_SAMPLING="ON"
  std::set<int> warned_extended_;  // filter classes moved to the integration step (said once)
  std::map<ElementIndex, int> surface_index_;
  std::vector<ElementIndex> surface_element_;
  std::map<ElementIndex, int> contact_index_;
  std::map<ElementIndex, int> part_index_;      // PART -> Model::fe_parts
  std::vector<ElementIndex> fe_part_element_;   // Model::fe_parts -> PART
  std::map<ElementIndex, int> fe_group_index_;  // GROUP_FE -> Model::fe_groups
  // FE_MODEL -> its index in Model::fe_models and its element IDs -> Model::fe_elements
  struct FeModelIds {
    int model = 0;
    std::map<int, int> element_of;
  };
  std::map<ElementIndex, FeModelIds> fe_model_of_;
  std::optional<Kinematics> initial_kin_;
};

}  // namespace manikin::sim::compile_detail
