// The deck language: every element and attribute Manikin reads (see schema.h).
//
// Element and attribute names follow the public conventions of MADYMO XML decks as seen in
// the reference excerpts (../shared/reference/madymo-xml-examples/) and public decks; where
// no public deck shows an element (SURFACE.CYLINDER, RESTRAINT.KELVIN, MOTION.*,
// SWITCH.TIME, SENSOR.BODY*), the attributes are Manikin's own and say so in their meaning.
// RANGE_OF_MOTION is a Manikin extension. Units are SI.

#include "manikin/core/schema.h"

namespace manikin {

namespace {

using VT = ValueType;

constexpr double kInf = Range::kInf;
constexpr Range kPositive{0, kInf, true, false};
constexpr Range kNonNegative{0, kInf, false, false};
constexpr Range kAtLeastOne{1, kInf, false, false};
constexpr Range kDegree{2, kInf, false, false};
constexpr Range kUnit{0, 1, false, false};

// Builders: one attribute per line in the table below.
AttributeSpec Str(std::string_view n, std::string_view m) { return {.name = n, .meaning = m}; }
AttributeSpec Int(std::string_view n, std::string_view m) {
  return {.name = n, .type = VT::kInteger, .meaning = m};
}
AttributeSpec Real(std::string_view n, std::string_view unit, std::string_view m) {
  return {.name = n, .type = VT::kReal, .unit = unit, .meaning = m};
}
AttributeSpec Reals(std::string_view n, int count, std::string_view unit, std::string_view m) {
  return {.name = n, .type = VT::kReals, .count = count, .unit = unit, .meaning = m};
}
AttributeSpec RealList(std::string_view n, std::string_view unit, std::string_view m) {
  return {.name = n, .type = VT::kRealList, .unit = unit, .meaning = m};
}
AttributeSpec Enum(std::string_view n, std::string_view choices, std::string_view m) {
  return {.name = n, .type = VT::kEnum, .choices = choices, .meaning = m};
}
AttributeSpec Ref(std::string_view n, uint32_t refs, std::string_view m) {
  return {.name = n, .type = VT::kRef, .refs = refs, .meaning = m};
}
AttributeSpec RefList(std::string_view n, uint32_t refs, std::string_view m) {
  return {.name = n, .type = VT::kRefList, .refs = refs, .meaning = m};
}
AttributeSpec File(std::string_view n, std::string_view m) {
  return {.name = n, .type = VT::kFile, .meaning = m};
}
AttributeSpec Logic(std::string_view n, std::string_view m) {
  return {.name = n, .type = VT::kLogic, .meaning = m};
}

AttributeSpec Id() {
  return Int("ID", "Numeric identifier, unique per element family in a system").In(kAtLeastOne);
}
AttributeSpec Name() { return Str("NAME", "Name, unique per element family in its container"); }
AttributeSpec Description() { return Str("DESCRIPTION", "Free text"); }

constexpr std::string_view kOnOff = "ON|OFF";
constexpr std::string_view kFilter = "CFC60|CFC180|CFC600|CFC1000|NONE";
constexpr std::string_view kDof = "D1|D2|D3|R1|R2|R3";
constexpr std::string_view kHys = "NONE|1|2";
constexpr uint32_t kSurfaces = kRefSurface | kRefGroupMb;
constexpr uint32_t kOutputs = kRefOutputBody | kRefOutputBodyRel | kRefOutputJoint |
                              kRefOutputContact | kRefOutputRestraint | kRefOutputSensor |
                              kRefOutputSwitch | kRefOutputJointDof;

// The tables below are aligned by hand for reading; clang-format leaves them as written.
// clang-format off
// Elements that may appear in a system (and in an include file, which is spliced into one).
std::vector<std::string_view> SystemContent() {
  std::vector<std::string_view> v = {
    "COMMENT", "DEFINE", "GROUP_DEFINE", "INCLUDE", "DISABLE",
    "BODY.RIGID", "ORIENTATION.SUCCESSIVE_ROT", "ORIENTATION.MATRIX", "ORIENTATION.VECTOR",
    "CRDSYS_OBJECT.MB", "CRDSYS_OBJECT.REF", "POINT_OBJECT.MB", "POINT_OBJECT.REF",
    "SURFACE.ELLIPSOID", "SURFACE.PLANE", "SURFACE.CYLINDER", "GROUP_MB",
  };
  // The JOINT.* elements of the joint table, then the rest.
  for (const JointTypeInfo& j : JointTypes()) v.push_back(j.element);
  v.insert(v.end(), {
    "INITIAL.JOINT_POS", "INITIAL.JOINT_VEL", "INITIAL.JOINT_STATUS", "INITIAL.MB_VEL", "STATE.JOINT",
    "RANGE_OF_MOTION",
    "RESTRAINT.CARDAN", "RESTRAINT.JOINT", "RESTRAINT.SIX_DOF", "RESTRAINT.POINT",
    "RESTRAINT.FLEX_TORS", "RESTRAINT.KELVIN",
    "CHARACTERISTIC.LOAD", "CHARACTERISTIC.CONTACT", "CHARACTERISTIC.ENCRYPTED",
    "FUNCTION.XY", "FUNCTION.ENCRYPTED", "FUNC_MOD",
    "CONTACT.MB_MB", "CONTACT.MB_FE", "LOAD.SYSTEM_ACC",
    "MOTION.JOINT_POS", "MOTION.JOINT_VEL", "MOTION.JOINT_ACC",
    "SWITCH.TIME", "SWITCH.SENSOR", "SWITCH.LOGIC", "SWITCH.MULTI_PORT",
    "SENSOR.JOINT_CONSTRAINT", "SENSOR.BODY", "SENSOR.BODY_REL", "CONTROL_SYSTEM",
    "OUTPUT_BODY", "OUTPUT_BODY_REL", "OUTPUT_JOINT_CONSTRAINT", "OUTPUT_CONTACT",
    "OUTPUT_RESTRAINT", "OUTPUT_SENSOR", "OUTPUT_SWITCH", "OUTPUT_JOINT_DOF",
    "INJURY.HIC", "INJURY.CONTIGUOUS_3MS", "INJURY.CUMULATIVE_3MS", "INJURY.VC",
    "INJURY.LOAD_CELL", "INJURY.NIJ", "INJURY.NKM", "INJURY.NIC", "INJURY.FNIC", "INJURY.CTI", "INJURY.FFC",
    "BELT", "FE_MODEL", "ROAD.ANALYTIC"});
  return v;
}

// Top level of a user deck: control elements, systems and everything a system may hold
// (environment functions, contacts between systems, outputs).
std::vector<std::string_view> RootContent() {
  std::vector<std::string_view> v = {"TYPEDEFS", "RUNID", "CONTROL_ALLOCATION",
                                     "CONTROL_ANALYSIS.TIME", "CONTROL_OUTPUT",
                                     "SYSTEM.REF_SPACE", "SYSTEM.MODEL"};
  const std::vector<std::string_view> system = SystemContent();
  v.insert(v.end(), system.begin(), system.end());
  return v;
}

// The six-number children that place a coordinate system or point on a body.
std::vector<AttributeSpec> CrdsysMbAttributes() {
  return {Ref("BODY", kRefBody, "Body the coordinate system is fixed to").Required(),
          Reals("POS", 3, "m", "Origin in the body's local coordinate system").Default("0 0 0"),
          Ref("ORIENT", kRefOrientation, "Orientation relative to the body; identity when absent")};
}
std::vector<AttributeSpec> CrdsysRefAttributes() {
  return {Ref("CRDSYS_REF", kRefCrdsys,
              "Coordinate system the object is attached to (e.g. Human_Attachment); the "
              "reference space origin when absent"),
          Reals("POS", 3, "m", "Offset in that coordinate system").Default("0 0 0"),
          Ref("ORIENT", kRefOrientation, "Orientation in that coordinate system")};
}
std::vector<AttributeSpec> PointMbAttributes() {
  return {Ref("BODY", kRefBody, "Body the point is fixed to").Required(),
          Reals("POS", 3, "m", "Position in the body's local coordinate system").Default("0 0 0")};
}
std::vector<AttributeSpec> PointRefAttributes() {
  return {Ref("POINT_REF", kRefPoint, "Point object; the reference space origin when absent"),
          Reals("POS", 3, "m", "Position in the reference space when POINT_REF is absent")};
}

std::vector<AttributeSpec> Named(std::vector<AttributeSpec> rest) {
  std::vector<AttributeSpec> v = {Id(), Name(), Description()};
  v.insert(v.end(), rest.begin(), rest.end());
  return v;
}

ElementSpec Joint(std::string_view name, std::string_view meaning) {
  return {.name = name,
          .meaning = meaning,
          .ref_class = kRefJoint,
          .attributes = Named({}),
          .children = {"CRDSYS_OBJECT_1.MB", "CRDSYS_OBJECT_1.REF", "CRDSYS_OBJECT_2.MB", "COMMENT"},
          .required_children = {"CRDSYS_OBJECT_1.MB|CRDSYS_OBJECT_1.REF", "CRDSYS_OBJECT_2.MB"},
          .group = "Joints"};
}

ElementSpec Output(std::string_view name, std::string_view meaning, uint32_t cls,
                   std::vector<AttributeSpec> rest, std::vector<std::string_view> children = {},
                   std::vector<std::string_view> required = {}) {
  children.push_back("COMMENT");
  return {.name = name, .meaning = meaning, .ref_class = cls, .attributes = Named(rest),
          .children = children, .required_children = required, .group = "Output"};
}

std::vector<ElementSpec> BuildSchema() {
  std::vector<ElementSpec> s;

  // ---------------------------------------------------------------- File structure
  s.push_back({.name = "MADYMO",
               .meaning = "Root of a user deck",
               .attributes = {Str("RELEASE", "Release of the deck language the deck was written for"),
                              Description()},
               .children = RootContent(),
               .group = "File structure"});
  s.push_back({.name = "MADYMO_INCLUDE",
               .meaning = "Root of an include file; its content is spliced into the element "
                          "holding the INCLUDE",
               .attributes = {Str("RELEASE", "Release of the deck language"), Description()},
               .children = RootContent(),
               .group = "File structure"});
  s.push_back({.name = "INCLUDE",
               .meaning = "Reads another file (root MADYMO_INCLUDE) in place, inside the system "
                          "it appears in",
               .attributes = {File("FILE", "Path, relative to the including file or an -I directory")
                                  .Required()},
               .group = "File structure"});
  s.push_back({.name = "TYPEDEFS",
               .meaning = "Vendor type definitions; accepted and not read",
               .children = {"INCLUDE", "COMMENT"},
               .group = "File structure"});
  s.push_back({.name = "RUNID", .meaning = "Free text identifying the run", .content = Content::kText,
               .group = "File structure"});
  s.push_back({.name = "COMMENT", .meaning = "Free text (usually CDATA), ignored", .content = Content::kText,
               .group = "File structure"});
  s.push_back({.name = "DISABLE",
               .meaning = "Switches off everything inside it: the content is kept by the writer "
                          "but neither checked nor used",
               .group = "File structure"});
  s.push_back({.name = "DEFINE",
               .meaning = "A named value, used elsewhere as #VAR_NAME; visible in the system (or "
                          "deck) it is defined in and everything inside",
               .attributes = {Str("VAR_NAME", "Variable name: a letter or '_' followed by letters, "
                                              "digits and '_'").Required(),
                              Str("VALUE", "Value: numbers or expressions (a vector when several), "
                                           "or text substituted into non-numeric attributes").Required(),
                              Enum("REDEFINE", "WARNING|ERROR|IGNORE",
                                   "What a second DEFINE of the same name in one scope is").Default("ERROR"),
                              Description()},
               .group = "File structure"});
  s.push_back({.name = "GROUP_DEFINE",
               .meaning = "A group of DEFINEs; the DEFINEs belong to the enclosing scope",
               .ref_class = kRefDefineGroup,
               .attributes = Named({}),
               .children = {"DEFINE", "COMMENT"},
               .group = "File structure"});

  // ---------------------------------------------------------------- Control
  s.push_back({.name = "CONTROL_ALLOCATION",
               .meaning = "Memory and processor allocation (vendor solver); accepted, not needed",
               .attributes = {Int("NR_PROC", "Number of processors").In(kAtLeastOne),
                              Int("I_SIZE", "Integer memory").In(kNonNegative),
                              Int("R_SIZE", "Real memory").In(kNonNegative),
                              Int("C_SIZE", "Character memory").In(kNonNegative),
                              Enum("REPEATABILITY", kOnOff, "Bit-repeatable results (always on in Manikin)")},
               .group = "Control"});
  s.push_back({.name = "CONTROL_ANALYSIS.TIME",
               .meaning = "Time span, time step and integration method of the analysis",
               .attributes = {Real("TIME_START", "s", "Start time").Default("0"),
                              Real("TIME_END", "s", "End time").Required(),
                              Real("TIME_STEP", "s", "Integration time step").Required().In(kPositive),
                              Enum("INT_MTH", "EULER|RUNGE_KUTTA|RUNGE_KUTTA_VAR|CENTRAL_DIF",
                                   "Integration method; EULER is fixed-step semi-implicit Euler").Default("EULER"),
                              Enum("ANALYSIS_TYPE", "DYNAMIC|KINEMATIC", "Analysis type").Default("DYNAMIC"),
                              Real("CONSTRAINT_TOL", "", "Tolerance of closed-loop constraints").In(kPositive),
                              Reals("RAMP", 2, "s", "Ramp of applied loads: start and end time"),
                              Reals("RACO", 2, "", "Ramp coefficients")},
               .children = {"DEFINE", "GROUP_DEFINE", "COMMENT"},
               .group = "Control"});
  s.push_back({.name = "CONTROL_OUTPUT",
               .meaning = "Output time steps and the output files to write",
               .attributes = {Real("TIME_STEP", "s", "Time step of time-history output").In(kPositive),
                              Real("TIME_STEP_ANI", "s", "Time step of animation output").In(kPositive),
                              Real("SCALE_FACTOR_ANI", "", "Scale factor of animation output").In(kPositive),
                              Real("PADDING_TIME", "s", "Time added before filtering to limit end effects")
                                  .In(kNonNegative),
                              Enum("FILTER_IGNORE", kOnOff, "Write all signals unfiltered").Default("OFF"),
                              Enum("EXTENDED_SAMPLING", kOnOff, "Sample filtered signals at the integration step"),
                              Enum("WRITE_DEBUG", "NONE|ALL|INITIAL", "Debug output").Default("NONE")},
               .children = {"TIME_HISTORY_MB", "TIME_HISTORY_CONTACT", "TIME_HISTORY_FE",
                            "RESULT_ANIMATION", "COMMENT"},
               .group = "Control"});
  const std::string_view kFormats = "CSV|ASCII|BINARY|HDF5";
  s.push_back({.name = "TIME_HISTORY_MB",
               .meaning = "Time-history file of multibody outputs",
               .attributes = {Id(), Name(),
                              RefList("BODY_OUTPUT_LIST", kRefOutputBody, "OUTPUT_BODY signals").All(),
                              RefList("BODY_REL_OUTPUT_LIST", kRefOutputBodyRel, "OUTPUT_BODY_REL signals").All(),
                              RefList("JOINT_CONSTRAINT_OUTPUT_LIST", kRefOutputJoint,
                                      "OUTPUT_JOINT_CONSTRAINT signals").All(),
                              RefList("JOINT_DOF_OUTPUT_LIST", kRefOutputJointDof, "OUTPUT_JOINT_DOF signals").All(),
                              RefList("RESTRAINT_OUTPUT_LIST", kRefOutputRestraint, "OUTPUT_RESTRAINT signals").All(),
                              RefList("SENSOR_OUTPUT_LIST", kRefOutputSensor, "OUTPUT_SENSOR signals").All(),
                              RefList("SWITCH_OUTPUT_LIST", kRefOutputSwitch, "OUTPUT_SWITCH signals").All(),
                              RefList("INJURY_LIST", kRefInjury, "Injury criteria").All(),
                              Str("FILENAME", "Base name of the file"),
                              Enum("WRITE_FORMAT", kFormats, "File format").Default("CSV")},
               .group = "Control"});
  s.push_back({.name = "TIME_HISTORY_CONTACT",
               .meaning = "Time-history file of contact outputs",
               .attributes = {Id(), Name(),
                              RefList("CONTACT_OUTPUT_LIST", kRefOutputContact, "OUTPUT_CONTACT signals").All(),
                              Str("FILENAME", "Base name of the file"),
                              Enum("WRITE_FORMAT", kFormats, "File format").Default("CSV")},
               .group = "Control"});
  s.push_back({.name = "TIME_HISTORY_FE",
               .meaning = "Time-history file of FE model outputs",
               .attributes = {Id(), Name(), Ref("FE_MODEL", kRefFeModel, "FE model").Required(),
                              Str("AIRBAG_OUTPUT_LIST", "Airbag outputs (accepted, not used)")},
               .group = "Control"});
  s.push_back({.name = "RESULT_ANIMATION",
               .meaning = "Kinematics file for the renderer, written at CONTROL_OUTPUT TIME_STEP_ANI",
               .attributes = {Enum("WRITE_FORMAT", "HDF5|KN3", "File format").Default("HDF5"),
                              Str("FILENAME", "Base name of the file")},
               .group = "Control"});

  // ---------------------------------------------------------------- Systems
  s.push_back({.name = "SYSTEM.REF_SPACE",
               .meaning = "The reference (inertial) space: fixed surfaces, coordinate systems and "
                          "functions of the environment",
               .ref_class = kRefSystem,
               .attributes = Named({}),
               .children = SystemContent(),
               .is_system = true,
               .group = "Systems"});
  s.push_back({.name = "SYSTEM.MODEL",
               .meaning = "A multibody system: one or more trees of bodies hanging from the "
                          "reference space or from a body of another system",
               .ref_class = kRefSystem,
               .attributes = Named({}),
               .children = SystemContent(),
               .is_system = true,
               .group = "Systems"});

  // ---------------------------------------------------------------- Bodies and frames
  s.push_back({.name = "BODY.RIGID",
               .meaning = "A rigid body",
               .ref_class = kRefBody,
               .attributes = Named({Real("MASS", "kg", "Mass").Required().In(kPositive),
                                    Reals("CENTRE_OF_GRAVITY", 3, "m",
                                          "Centre of gravity in the body's local coordinate system")
                                        .Default("0 0 0"),
                                    Reals("INERTIA", 6, "kg*m^2",
                                          "Inertia tensor about the centre of gravity: IXX IYY IZZ "
                                          "IXY IYZ IXZ, the last three being the off-diagonal "
                                          "tensor elements, in the ORIENT_INERTIA axes")
                                        .Required(),
                                    Ref("ORIENT_INERTIA", kRefOrientation,
                                        "Axes of INERTIA relative to the body; body axes when absent")}),
               .children = {"COMMENT"},
               .group = "Bodies and frames"});
  const std::string_view kAxis = "X|Y|Z";
  s.push_back({.name = "ORIENTATION.SUCCESSIVE_ROT",
               .meaning = "Orientation as up to three successive rotations about local axes",
               .ref_class = kRefOrientation,
               .attributes = Named({Enum("AXIS_1", kAxis, "Axis of the first rotation").Default("X"),
                                    Real("R1", "rad", "First rotation").Default("0"),
                                    Enum("AXIS_2", kAxis, "Axis of the second rotation").Default("Y"),
                                    Real("R2", "rad", "Second rotation").Default("0"),
                                    Enum("AXIS_3", kAxis, "Axis of the third rotation").Default("Z"),
                                    Real("R3", "rad", "Third rotation").Default("0")}),
               .group = "Bodies and frames"});
  s.push_back({.name = "ORIENTATION.MATRIX",
               .meaning = "Orientation as a 3x3 rotation matrix, row by row",
               .ref_class = kRefOrientation,
               .attributes = Named({Reals("MATRIX", 9, "", "Rotation matrix (orthonormal, det +1)").Required()}),
               .group = "Bodies and frames"});
  s.push_back({.name = "ORIENTATION.VECTOR",
               .meaning = "Orientation from two vectors: VECTOR_1 is the new x axis, VECTOR_2 lies "
                          "in the new x-z plane",
               .ref_class = kRefOrientation,
               .attributes = Named({Reals("VECTOR_1", 3, "", "New x direction").Required(),
                                    Reals("VECTOR_2", 3, "", "A direction in the new x-z plane").Required()}),
               .group = "Bodies and frames"});
  s.push_back({.name = "CRDSYS_OBJECT.MB",
               .meaning = "A named coordinate system fixed to a body (e.g. Human_Attachment)",
               .ref_class = kRefCrdsys,
               .attributes = Named(CrdsysMbAttributes()),
               .group = "Bodies and frames"});
  s.push_back({.name = "CRDSYS_OBJECT.REF",
               .meaning = "A named coordinate system fixed in the reference space",
               .ref_class = kRefCrdsys,
               .attributes = Named({Reals("POS", 3, "m", "Origin in the reference space").Default("0 0 0"),
                                    Ref("ORIENT", kRefOrientation, "Orientation in the reference space")}),
               .group = "Bodies and frames"});
  s.push_back({.name = "POINT_OBJECT.MB",
               .meaning = "A named point fixed to a body",
               .ref_class = kRefPoint,
               .attributes = Named({Ref("BODY", kRefBody, "Body").Required(),
                                    Enum("CRDSYS", "DEFAULT|BODY|CG", "Coordinate system of POS").Default("DEFAULT"),
                                    Reals("POS", 3, "m", "Position").Default("0 0 0")}),
               .group = "Bodies and frames"});
  s.push_back({.name = "POINT_OBJECT.REF",
               .meaning = "A named point fixed in the reference space",
               .ref_class = kRefPoint,
               .attributes = Named({Reals("POS", 3, "m", "Position").Default("0 0 0")}),
               .group = "Bodies and frames"});
  for (const char* n : {"CRDSYS_OBJECT_1.MB", "CRDSYS_OBJECT_2.MB"}) {
    s.push_back({.name = n, .meaning = "A coordinate system on a body, as one side of a two-sided element",
                 .attributes = CrdsysMbAttributes(), .group = "Bodies and frames"});
  }
  for (const char* n : {"CRDSYS_OBJECT_1.REF", "CRDSYS_OBJECT_2.REF"}) {
    s.push_back({.name = n, .meaning = "A coordinate system in the reference space or a named "
                                       "coordinate system, as one side of a two-sided element",
                 .attributes = CrdsysRefAttributes(), .group = "Bodies and frames"});
  }
  for (const char* n : {"POINT_OBJECT_1.MB", "POINT_OBJECT_2.MB"}) {
    s.push_back({.name = n, .meaning = "A point on a body, as one side of a two-sided element",
                 .attributes = PointMbAttributes(), .group = "Bodies and frames"});
  }
  for (const char* n : {"POINT_OBJECT_1.REF", "POINT_OBJECT_2.REF"}) {
    s.push_back({.name = n, .meaning = "A point in the reference space or a named point, as one "
                                       "side of a two-sided element",
                 .attributes = PointRefAttributes(), .group = "Bodies and frames"});
  }

  // ---------------------------------------------------------------- Surfaces
  s.push_back({.name = "SURFACE.ELLIPSOID",
               .meaning = "A hyper-ellipsoid |x/a|^n + |y/b|^n + |z/c|^n = 1 fixed to a body",
               .ref_class = kRefSurface,
               .attributes = Named({Reals("SEMI_AXIS", 3, "m", "Semi-axes a b c").Required().In(kPositive),
                                    Real("DEGREE", "", "Degree n (2 = ellipsoid; larger is boxier)")
                                        .Default("2").In(kDegree),
                                    Ref("CHAR", kRefCharContact, "Contact characteristic of the surface")}),
               .children = {"CRDSYS_OBJECT_1.MB", "COMMENT"},
               .required_children = {"CRDSYS_OBJECT_1.MB"},
               .group = "Surfaces"});
  s.push_back({.name = "SURFACE.PLANE",
               .meaning = "A finite plane (parallelogram spanned by three points), fixed to a body "
                          "or to the reference space",
               .ref_class = kRefSurface,
               .attributes = Named({Ref("BODY", kRefBody, "Body; the reference space when absent"),
                                    Reals("POINT_1", 3, "m", "First corner").Required(),
                                    Reals("POINT_2", 3, "m", "Second corner").Required(),
                                    Reals("POINT_3", 3, "m", "Third corner; the normal is "
                                                             "(P2-P1) x (P3-P1)").Required(),
                                    Ref("CHAR", kRefCharContact, "Contact characteristic of the surface")}),
               .group = "Surfaces"});
  s.push_back({.name = "SURFACE.CYLINDER",
               .meaning = "A cylinder along the local z axis of its coordinate system, centred on "
                          "its origin (Manikin's definition)",
               .ref_class = kRefSurface,
               .attributes = Named({Real("RADIUS", "m", "Radius").Required().In(kPositive),
                                    Real("LENGTH", "m", "Length along z").Required().In(kPositive),
                                    Ref("CHAR", kRefCharContact, "Contact characteristic of the surface")}),
               .children = {"CRDSYS_OBJECT_1.MB", "CRDSYS_OBJECT_1.REF", "COMMENT"},
               .required_children = {"CRDSYS_OBJECT_1.MB|CRDSYS_OBJECT_1.REF"},
               .group = "Surfaces"});
  s.push_back({.name = "GROUP_MB",
               .meaning = "A named group of surfaces for contact definitions",
               .ref_class = kRefGroupMb,
               .attributes = Named({RefList("SURFACE_LIST", kSurfaces, "Surfaces and groups in the group")
                                        .All().Required(),
                                    RefList("SURFACE_LIST_EXCL", kSurfaces, "Surfaces taken out again")}),
               .group = "Surfaces"});
  s.push_back({.name = "ROAD.ANALYTIC",
               .meaning = "A road defined by a plane (accepted; used by the solver as that plane)",
               .attributes = Named({Ref("PLANE_SURFACE", kRefSurface, "The plane").Required(),
                                    Enum("SHAPE_TYPE", "FLAT", "Road shape").Default("FLAT")}),
               .group = "Surfaces"});

  // ---------------------------------------------------------------- Joints
  // One row per joint type of the joint table (joint_types.h).
  for (const JointTypeInfo& j : JointTypes()) s.push_back(Joint(j.element, j.meaning));
  s.push_back({.name = "INITIAL.JOINT_POS",
               .meaning = "Initial joint position: translations D1..D3 and successive rotations "
                          "R1..R3 in the joint's order, or ORIENT (generalised coordinates Q1..Q7 "
                          "are part of the language, refused by the compile step: "
                          "docs/vendor-decks.md)",
               .attributes = {Ref("JOINT", kRefJoint, "Joint").Required(),
                              Real("D1", "m", "Translation 1"), Real("D2", "m", "Translation 2"),
                              Real("D3", "m", "Translation 3"), Real("R1", "rad", "Rotation 1"),
                              Real("R2", "rad", "Rotation 2"), Real("R3", "rad", "Rotation 3"),
                              Ref("ORIENT", kRefOrientation, "Orientation of the rotational part"),
                              Real("Q1", "", "Generalised coordinate 1"), Real("Q2", "", "Generalised coordinate 2"),
                              Real("Q3", "", "Generalised coordinate 3"), Real("Q4", "", "Generalised coordinate 4"),
                              Real("Q5", "", "Generalised coordinate 5"), Real("Q6", "", "Generalised coordinate 6"),
                              Real("Q7", "", "Generalised coordinate 7"), Description()},
               .group = "Joints"});
  s.push_back({.name = "INITIAL.JOINT_VEL",
               .meaning = "Initial joint velocity: V1..V3 the rates of D1..D3; V4..V6 the angular velocity "
                          "of frame 2 relative to frame 1 in frame-1 axes, of which the joint takes the "
                          "part its rotations can carry at the initial position (a warning gives the rest)",
               .attributes = {Ref("JOINT", kRefJoint, "Joint").Required(),
                              Real("V1", "m/s", "Rate of D1"), Real("V2", "m/s", "Rate of D2"),
                              Real("V3", "m/s", "Rate of D3"),
                              Real("V4", "rad/s", "Angular velocity of frame 2 relative to frame 1, frame-1 x"),
                              Real("V5", "rad/s", "Angular velocity of frame 2 relative to frame 1, frame-1 y"),
                              Real("V6", "rad/s", "Angular velocity of frame 2 relative to frame 1, frame-1 z"),
                              Description()},
               .group = "Joints"});
  s.push_back({.name = "INITIAL.MB_VEL",
               .meaning = "Manikin extension: the whole system moves as one rigid body at the start (a car, a "
                          "sled); its joints on the reference space take the velocity",
               .attributes = {Reals("LIN_VEL", 3, "m/s", "Velocity of the point CENTRE, reference axes").Default("0 0 0"),
                              Reals("ANG_VEL", 3, "rad/s", "Angular velocity, reference axes").Default("0 0 0"),
                              Reals("CENTRE", 3, "m", "Point of the reference space LIN_VEL is given for")
                                  .Default("0 0 0"),
                              Description()},
               .group = "Joints"});
  s.push_back({.name = "INITIAL.JOINT_STATUS",
               .meaning = "Initial lock state of a joint",
               .attributes = {Ref("JOINT", kRefJoint, "Joint").Required(),
                              Enum("STATUS", "LOCK|FREE", "LOCK holds all degrees of freedom").Required()},
               .group = "Joints"});
  s.push_back({.name = "STATE.JOINT",
               .meaning = "Unlocks the listed joints when the switch turns on (fracture joints)",
               .attributes = {RefList("JOINT_LIST", kRefJoint, "Joints").Required(),
                              Ref("SWITCH", kRefSwitch, "Switch").Required(),
                              Real("STIF_ROT", "", "Factor on the elastic loads of rotational restraint components across the joints after the switch")
                                  .In(kNonNegative),
                              Real("STIF_TRA", "", "Factor on the elastic loads of translational restraint components across the joints after the switch")
                                  .In(kNonNegative)},
               .group = "Joints"});
  s.push_back({.name = "RANGE_OF_MOTION",
               .meaning = "Manikin extension: the range of motion a model states for one degree of "
                          "freedom of a joint; INITIAL.JOINT_POS outside it is a warning",
               .attributes = {Ref("JOINT", kRefJoint, "Joint").Required(),
                              Enum("DOF", kDof, "Degree of freedom").Required(),
                              Real("MIN", "m|rad", "Lower limit").Required(),
                              Real("MAX", "m|rad", "Upper limit").Required(),
                              Str("SOURCE", "Where the range comes from (table, paper)")},
               .group = "Joints"});

  // ---------------------------------------------------------------- Restraints
  auto fric = [](std::string_view n, std::string_view unit) {
    return Real(n, unit, "Coulomb friction load").In(kNonNegative);
  };
  s.push_back({.name = "RESTRAINT.CARDAN",
               .meaning = "Rotational spring-damper on the cardan angles between two coordinate systems",
               .ref_class = kRefRestraint,
               .attributes = Named({Ref("R1_CHAR", kRefCharLoad, "Characteristic of rotation 1"),
                                    Ref("R2_CHAR", kRefCharLoad, "Characteristic of rotation 2"),
                                    Ref("R3_CHAR", kRefCharLoad, "Characteristic of rotation 3"),
                                    fric("R1_FRIC_TORQUE", "N*m"), fric("R2_FRIC_TORQUE", "N*m"),
                                    fric("R3_FRIC_TORQUE", "N*m"),
                                    Reals("RAMP", 2, "s", "Ramp of the restraint load: start and end time")}),
               .children = {"CRDSYS_OBJECT_1.MB", "CRDSYS_OBJECT_1.REF", "CRDSYS_OBJECT_2.MB", "COMMENT"},
               .required_children = {"CRDSYS_OBJECT_1.MB|CRDSYS_OBJECT_1.REF", "CRDSYS_OBJECT_2.MB"},
               .group = "Restraints"});
  {
    // Q1..Q6 characteristic and friction per joint degree of freedom; the table holds
    // string_views, so the generated names live in a static.
    static const std::vector<std::string> kText = [] {
      std::vector<std::string> v;
      for (int i = 1; i <= 6; ++i) {
        const std::string q = "Q" + std::to_string(i);
        v.insert(v.end(), {q + "_CHAR", "Characteristic of joint degree of freedom " + q,
                           q + "_FRIC_LOAD"});
      }
      return v;
    }();
    std::vector<AttributeSpec> a = {Ref("JOINT", kRefJoint, "Joint").Required()};
    for (size_t i = 0; i < kText.size(); i += 3) {
      a.push_back(Ref(kText[i], kRefCharLoad, kText[i + 1]));
      a.push_back(fric(kText[i + 2], "N|N*m"));
    }
    s.push_back({.name = "RESTRAINT.JOINT",
                 .meaning = "Spring-damper on each degree of freedom of a joint (Qi in the joint's "
                            "order)",
                 .ref_class = kRefRestraint,
                 .attributes = Named(a),
                 .group = "Restraints"});
  }
  s.push_back({.name = "RESTRAINT.SIX_DOF",
               .meaning = "Spring-dampers on the six relative degrees of freedom of a joint",
               .ref_class = kRefRestraint,
               .attributes = Named({Ref("JOINT", kRefJoint, "Joint").Required()}),
               .children = {"COMP_SIX_DOF", "COMMENT"},
               .group = "Restraints"});
  s.push_back({.name = "COMP_SIX_DOF",
               .meaning = "One component of a RESTRAINT.SIX_DOF",
               .attributes = {Enum("DOF_TYPE", kDof, "Degree of freedom the load depends on").Required(),
                              Enum("LOAD_TYPE", kDof, "Load component it produces").Required(),
                              Ref("CHAR", kRefCharLoad, "Characteristic").Required(),
                              fric("FRIC_LOAD", "N|N*m")},
               .group = "Restraints"});
  s.push_back({.name = "RESTRAINT.POINT",
               .meaning = "Translational spring-dampers between a point and a coordinate system, "
                          "per axis of that system",
               .ref_class = kRefRestraint,
               .attributes = Named({Ref("D1_CHAR", kRefCharLoad, "Characteristic along x"),
                                    Ref("D2_CHAR", kRefCharLoad, "Characteristic along y"),
                                    Ref("D3_CHAR", kRefCharLoad, "Characteristic along z"),
                                    Enum("COINCIDE_POINT", "NONE|1_WITH_2|2_WITH_1",
                                         "Move one point onto the other at time zero").Default("NONE")}),
               .children = {"CRDSYS_OBJECT_1.MB", "CRDSYS_OBJECT_1.REF", "POINT_OBJECT_2.MB",
                            "POINT_OBJECT_2.REF", "COMMENT"},
               .required_children = {"CRDSYS_OBJECT_1.MB|CRDSYS_OBJECT_1.REF",
                                     "POINT_OBJECT_2.MB|POINT_OBJECT_2.REF"},
               .group = "Restraints"});
  s.push_back({.name = "RESTRAINT.FLEX_TORS",
               .meaning = "Flexion-torsion restraint: bending and torsion between two coordinate systems",
               .ref_class = kRefRestraint,
               .attributes = Named({Real("DAMP_COEF", "N*m*s/rad", "Damping coefficient").In(kNonNegative),
                                    Real("FRIC_TORQUE", "N*m", "Friction torque").In(kNonNegative),
                                    Ref("BENDING_TORQUE_FUNC", kRefFunction,
                                        "Bending stiffness scale as a function of the bending direction"),
                                    Ref("BENDING_CHAR", kRefCharLoad, "Bending characteristic"),
                                    Ref("TORSION_CHAR", kRefCharLoad, "Torsion characteristic")}),
               .children = {"CRDSYS_OBJECT_1.MB", "CRDSYS_OBJECT_2.MB", "COMMENT"},
               .required_children = {"CRDSYS_OBJECT_1.MB", "CRDSYS_OBJECT_2.MB"},
               .group = "Restraints"});
  s.push_back({.name = "RESTRAINT.KELVIN",
               .meaning = "Spring-damper along the line between two points (Manikin's definition)",
               .ref_class = kRefRestraint,
               .attributes = Named({Ref("CHAR", kRefCharLoad, "Force-elongation characteristic").Required(),
                                    Real("UND_LENGTH", "m", "Undeformed length; the initial distance when absent")
                                        .In(kNonNegative)}),
               .children = {"POINT_OBJECT_1.MB", "POINT_OBJECT_1.REF", "POINT_OBJECT_2.MB",
                            "POINT_OBJECT_2.REF", "COMMENT"},
               .required_children = {"POINT_OBJECT_1.MB|POINT_OBJECT_1.REF",
                                     "POINT_OBJECT_2.MB|POINT_OBJECT_2.REF"},
               .group = "Restraints"});

  // ---------------------------------------------------------------- Characteristics
  auto char_common = [&](bool contact) {
    std::vector<AttributeSpec> a = {
        Ref("LOAD_FUNC", kRefFunction, "Load function"),
        Ref("UNLOAD_FUNC", kRefFunction, "Unload function"),
        Enum("HYS_MODEL", kHys, "Hysteresis model (docs/theory/characteristics.md)").Default("NONE"),
        Real("HYS_SLOPE", "N/m|N*m/rad", "Unloading slope of hysteresis models 1 and 2").In(kNonNegative),
        Real("ELAS_LIMIT", "m|rad", "Elastic limit: no hysteresis below it").In(kNonNegative),
        Real("DAMP_COEF", "N*s/m|N*m*s/rad", "Damping coefficient").In(kNonNegative).Default("0"),
        Ref("DAMP_VEL_FUNC", kRefFunction, "Damping load as a function of velocity"),
        Ref("DAMP_AMP_FUNC", kRefFunction, "Damping amplification as a function of the deflection")};
    if (contact) {
      a.insert(a.begin(), Enum("CONTACT_MODEL", "FORCE|STRESS",
                                   "FORCE: a force [N] of the penetration (per pair, or per FE "
                                   "node); STRESS: a stress [Pa] over each FE node's area "
                                   "(docs/theory/facets.md)")
                              .Default("FORCE"));
    }
    return a;
  };
  s.push_back({.name = "CHARACTERISTIC.LOAD",
               .meaning = "Load-deflection characteristic of a restraint or belt",
               .ref_class = kRefCharLoad,
               .attributes = Named(char_common(false)),
               .children = {"FUNC_USAGE.2D", "COMMENT"},
               .group = "Characteristics and functions"});
  s.push_back({.name = "CHARACTERISTIC.CONTACT",
               .meaning = "Force-penetration characteristic of a surface in contact",
               .ref_class = kRefCharContact,
               .attributes = Named(char_common(true)),
               .children = {"FUNC_USAGE.2D", "COMMENT"},
               .group = "Characteristics and functions"});
  s.push_back({.name = "CHARACTERISTIC.ENCRYPTED",
               .meaning = "Vendor-encrypted characteristic: recognised, never decoded (an error: "
                          "supply an open characteristic)",
               .ref_class = kRefCharLoad | kRefCharContact,
               .attributes = Named({}),
               .content = Content::kText,
               .group = "Characteristics and functions"});
  s.push_back({.name = "FUNCTION.XY",
               .meaning = "A piecewise-linear function y(x) from a table of pairs with increasing x",
               .ref_class = kRefFunction,
               .attributes = Named({}),
               .children = {"TABLE", "COMMENT"},
               .required_children = {"TABLE"},
               .group = "Characteristics and functions"});
  s.push_back({.name = "FUNCTION.ENCRYPTED",
               .meaning = "Vendor-encrypted function: recognised, never decoded (an error)",
               .ref_class = kRefFunction,
               .attributes = Named({}),
               .content = Content::kText,
               .group = "Characteristics and functions"});
  s.push_back({.name = "TABLE",
               .meaning = "A CDATA table: a `| XI YI |` header line, then one row per line",
               .attributes = {Enum("TYPE", "XY_PAIR|COORDINATE.CARTESIAN|ELEMENT.TRIAD3|ELEMENT.QUAD4",
                                   "Table layout").Required()},
               .content = Content::kTable,
               .group = "Characteristics and functions"});
  s.push_back({.name = "FUNC_USAGE.2D",
               .meaning = "How one function is used by the element holding it: scales and offsets",
               .attributes = {Ref("FUNC", kRefFunction, "Function").Required(),
                              Real("X_SCALE", "", "Scale of x").Default("1"),
                              Real("Y_SCALE", "", "Scale of y").Default("1"),
                              Real("X_OFFSET", "", "Offset of x").Default("0"),
                              Real("Y_OFFSET", "", "Offset of y").Default("0"),
                              Enum("INTERPOLATION", "LINEAR|SPLINE", "Interpolation").Default("LINEAR"),
                              Description()},
               .group = "Characteristics and functions"});
  s.push_back({.name = "FUNC_MOD",
               .meaning = "Scales a function everywhere it is used",
               .attributes = {Ref("FUNC", kRefFunction, "Function").Required(),
                              Real("X_SCALE", "", "Scale of x").Default("1"),
                              Real("Y_SCALE", "", "Scale of y").Default("1")},
               .group = "Characteristics and functions"});

  // ---------------------------------------------------------------- Contacts and loads
  std::vector<AttributeSpec> contact = {
      RefList("MASTER_SURFACE", kSurfaces | kRefGroupFe, "Master surfaces or groups").Required(),
      RefList("SLAVE_SURFACE", kSurfaces | kRefGroupFe, "Slave surfaces or groups").Required(),
      Real("FRIC_COEF", "", "Coulomb friction coefficient").In(kNonNegative).Default("0"),
      Ref("FRIC_FUNC", kRefFunction, "Friction coefficient as a function of slip velocity"),
      Real("DAMP_COEF", "N*s/m", "Contact damping coefficient").In(kNonNegative).Default("0"),
      Ref("DAMP_AMP_FUNC", kRefFunction, "Damping amplification as a function of penetration"),
      Enum("INITIAL_TYPE", "NONE|CORRECT", "CORRECT ignores penetration present at time zero")
          .Default("NONE"),
      Enum("EVALUATION_TYPE", "DISCRETE|CONTINUOUS|ORIGINAL", "Contact evaluation").Default("DISCRETE"),
      Str("BOUNDARY_WIDTH", "Width of the contact boundary [m], or INF")};
  s.push_back({.name = "CONTACT.MB_MB",
               .meaning = "Contact between multibody surfaces (ellipsoids, planes, cylinders)",
               .ref_class = kRefContact,
               .attributes = Named(contact),
               .children = {"CONTACT_FORCE.CHAR", "COMMENT"},
               .required_children = {"CONTACT_FORCE.CHAR"},
               .group = "Contacts and loads"});
  s.push_back({.name = "CONTACT.MB_FE",
               .meaning = "Contact between multibody surfaces (ellipsoids, planes) on one side and "
                          "GROUP_FE on the other: each FE node against each surface, node to "
                          "surface (docs/theory/facets.md)",
               .ref_class = kRefContact,
               .attributes = Named(contact),
               .children = {"CONTACT_FORCE.CHAR", "COMMENT"},
               .required_children = {"CONTACT_FORCE.CHAR"},
               .group = "Contacts and loads"});
  s.push_back({.name = "CONTACT_FORCE.CHAR",
               .meaning = "Which characteristics give the contact force",
               .attributes = {Enum("CONTACT_TYPE", "MASTER|SLAVE|COMBINED|USER_MID_POINT",
                                   "MASTER or SLAVE: that side's characteristic; COMBINED: both "
                                   "in series; USER_MID_POINT: USER_CHAR").Required(),
                              Ref("USER_CHAR", kRefCharContact, "Characteristic for USER_MID_POINT"),
                              Ref("FRIC_FUNC", kRefFunction, "Friction function")},
               .group = "Contacts and loads"});
  s.push_back({.name = "LOAD.SYSTEM_ACC",
               .meaning = "Acceleration field (e.g. gravity, crash pulse) applied to whole systems",
               .attributes = Named({RefList("SYSTEM_LIST", kRefSystem, "Systems loaded").All().Required(),
                                    Ref("AX_FUNC", kRefFunction, "x acceleration [m/s^2] against time [s]"),
                                    Ref("AY_FUNC", kRefFunction, "y acceleration [m/s^2] against time [s]"),
                                    Ref("AZ_FUNC", kRefFunction, "z acceleration [m/s^2] against time [s]")}),
               .children = {"FUNC_USAGE.2D", "COMMENT"},
               .group = "Contacts and loads"});
  for (const auto& [n, unit] : {std::pair<const char*, const char*>{"MOTION.JOINT_POS", "m|rad"},
                                {"MOTION.JOINT_VEL", "m/s|rad/s"},
                                {"MOTION.JOINT_ACC", "m/s^2|rad/s^2"}}) {
    (void)unit;
    s.push_back({.name = n,
                 .meaning = "Prescribed joint motion: each given degree of freedom follows a function "
                            "of time (Manikin's definition)",
                 .attributes = Named({Ref("JOINT", kRefJoint, "Joint").Required(),
                                      Ref("D1_FUNC", kRefFunction, "D1 against time"),
                                      Ref("D2_FUNC", kRefFunction, "D2 against time"),
                                      Ref("D3_FUNC", kRefFunction, "D3 against time"),
                                      Ref("R1_FUNC", kRefFunction, "R1 against time"),
                                      Ref("R2_FUNC", kRefFunction, "R2 against time"),
                                      Ref("R3_FUNC", kRefFunction, "R3 against time")}),
                 .children = {"FUNC_USAGE.2D", "COMMENT"},
                 .group = "Contacts and loads"});
  }

  // ---------------------------------------------------------------- Sensors and switches
  s.push_back({.name = "SWITCH.TIME",
               .meaning = "Turns on at a given time",
               .ref_class = kRefSwitch,
               .attributes = Named({Real("TIME", "s", "Time the switch turns on").Required()}),
               .group = "Sensors and switches"});
  s.push_back({.name = "SWITCH.SENSOR",
               .meaning = "Turns on when a sensor signal crosses a level (GE: at or above, LE: at or "
                          "below), after a delay",
               .ref_class = kRefSwitch,
               .attributes = Named({Ref("SENSOR", kRefSensor, "Sensor").Required(),
                                    Real("LEVEL", "", "Level, in the sensor signal's unit").Required(),
                                    Real("TIME_DELAY", "s", "Delay").In(kNonNegative).Default("0"),
                                    Enum("LOGIC_OPERATOR", "GE|LE", "Comparison").Default("GE")}),
               .group = "Sensors and switches"});
  s.push_back({.name = "SWITCH.LOGIC",
               .meaning = "Combination of switches (IDs or names) with AND, OR, NOT and parentheses",
               .ref_class = kRefSwitch,
               .attributes = Named({Logic("LOGIC_EXPRESSION", "Logic expression").Required()}),
               .group = "Sensors and switches"});
  s.push_back({.name = "SWITCH.MULTI_PORT",
               .meaning = "Follows its ports in sequence",
               .ref_class = kRefSwitch,
               .attributes = Named({}),
               .children = {"PORT", "COMMENT"},
               .group = "Sensors and switches"});
  s.push_back({.name = "PORT",
               .meaning = "One port of a SWITCH.MULTI_PORT",
               .attributes = {Int("SEQ_NR", "Sequence number").In(kAtLeastOne).Required(),
                              Ref("SWITCH", kRefSwitch, "Switch").Required()},
               .group = "Sensors and switches"});
  s.push_back({.name = "SENSOR.JOINT_CONSTRAINT",
               .meaning = "A joint constraint load component (the load-cell signal of a joint)",
               .ref_class = kRefSensor,
               .attributes = Named({Ref("JOINT", kRefJoint, "Joint").Required(),
                                    Enum("SIGNAL_TYPE", "FORCE|TORQUE", "Force or torque").Required(),
                                    Enum("SELECT_OBJECT", "PARENT|CHILD", "Side of the joint").Default("PARENT"),
                                    Enum("COMP", "X|Y|Z|R|XY",
                                         "Component (R: resultant; XY: transverse resultant sqrt(x^2+y^2), "
                                         "the shear or bending load across a joint whose z axis runs along a bone; "
                                         "Manikin's)").Required()}),
               .group = "Sensors and switches"});
  const std::string_view kBodySignals = "LIN_POS|LIN_DISP|LIN_VEL|LIN_ACC|ANG_POS|ANG_VEL|ANG_ACC";
  s.push_back({.name = "SENSOR.BODY",
               .meaning = "A body motion component (Manikin's definition)",
               .ref_class = kRefSensor,
               .attributes = Named({Enum("SIGNAL_TYPE", kBodySignals, "Signal").Required(),
                                    Enum("COMP", "X|Y|Z|R", "Component (R: resultant)").Required()}),
               .children = {"CRDSYS_OBJECT_1.MB", "COMMENT"},
               .required_children = {"CRDSYS_OBJECT_1.MB"},
               .group = "Sensors and switches"});
  s.push_back({.name = "SENSOR.BODY_REL",
               .meaning = "Relative motion of two points (Manikin's definition)",
               .ref_class = kRefSensor,
               .attributes = Named({Enum("SIGNAL_TYPE", "DIST|DIST_VEL|REL_POS|REL_VEL", "Signal").Required(),
                                    Enum("COMP", "X|Y|Z|R", "Component (R: resultant)").Default("R")}),
               .children = {"POINT_OBJECT_1.MB", "POINT_OBJECT_1.REF", "POINT_OBJECT_2.MB",
                            "POINT_OBJECT_2.REF", "COMMENT"},
               .required_children = {"POINT_OBJECT_1.MB|POINT_OBJECT_1.REF",
                                     "POINT_OBJECT_2.MB|POINT_OBJECT_2.REF"},
               .group = "Sensors and switches"});

  s.push_back({.name = "CONTROL_SYSTEM",
               .meaning = "The control system of an active model: for now the container of the "
                          "SIGNAL.CONSTANT initial activation levels (the solver does not run controllers yet)",
               .attributes = Named({}),
               .children = {"SIGNAL.CONSTANT", "COMMENT"},
               .group = "Sensors and switches"});
  s.push_back({.name = "SIGNAL.CONSTANT",
               .meaning = "A constant signal of a control system: a controller's initial activation "
                          "level (seed 3.3.6); manikin-jntpos --control writes it from a settling run",
               .attributes = Named({Real("VALUE", "", "The signal's value").Required()}),
               .group = "Sensors and switches"});

  // ---------------------------------------------------------------- Output
  s.push_back(Output("OUTPUT_BODY", "Motion of a body point", kRefOutputBody,
                     {Enum("SIGNAL_TYPE", kBodySignals, "Signal").Required(),
                      Enum("CRDSYS", "REF_SPACE|OBJECT_1|OBJECT_2", "Axes the signal is expressed in")
                          .Default("REF_SPACE"),
                      Enum("FILTER", kFilter, "SAE J211 filter").Default("NONE"),
                      Enum("CORRECT_AX", kOnOff, "LIN_ACC less the x and y components of the acceleration fields").Default("OFF"),
                      Enum("EXTENDED_SAMPLING", kOnOff, "Sample at the integration step").Default("OFF")},
                     {"CRDSYS_OBJECT_1.MB", "CRDSYS_OBJECT_2.MB", "CRDSYS_OBJECT_2.REF"},
                     {"CRDSYS_OBJECT_1.MB"}));
  s.push_back(Output("OUTPUT_BODY_REL", "Relative motion of two points", kRefOutputBodyRel,
                     {Enum("SIGNAL_TYPE", "REL_POS|REL_VEL|REL_ACC|DIST|DIST_VEL", "Signal").Required(),
                      Enum("FILTER", kFilter, "SAE J211 filter").Default("NONE"),
                      Enum("EXTENDED_SAMPLING", kOnOff, "Sample at the integration step").Default("OFF")},
                     {"POINT_OBJECT_1.MB", "POINT_OBJECT_1.REF", "POINT_OBJECT_2.MB", "POINT_OBJECT_2.REF"},
                     {"POINT_OBJECT_1.MB|POINT_OBJECT_1.REF", "POINT_OBJECT_2.MB|POINT_OBJECT_2.REF"}));
  s.push_back(Output("OUTPUT_JOINT_CONSTRAINT", "Constraint loads of a joint (load cell)", kRefOutputJoint,
                     {Ref("JOINT", kRefJoint, "Joint").Required(),
                      Enum("SIGNAL_TYPE", "FORCE|TORQUE", "Force or torque").Required(),
                      Enum("FILTER", kFilter, "SAE J211 filter").Default("NONE"),
                      Enum("EXTENDED_SAMPLING", kOnOff, "Sample at the integration step").Default("OFF")}));
  s.push_back(Output("OUTPUT_CONTACT", "Contact forces", kRefOutputContact,
                     {RefList("CONTACT_LIST", kRefContact, "Contacts").Required(),
                      Enum("FILTER", kFilter, "SAE J211 filter").Default("NONE"),
                      Enum("CRDSYS", "REF_SPACE|BODY", "Axes").Default("REF_SPACE"),
                      Enum("SUM", kOnOff, "Sum the listed contacts").Default("OFF"),
                      Ref("BODY", kRefBody, "Body whose axes CRDSYS=BODY uses")}));
  s.push_back(Output("OUTPUT_RESTRAINT", "Restraint loads and deflections", kRefOutputRestraint,
                     {RefList("RESTRAINT_LIST", kRefRestraint, "Restraints").Required(),
                      Enum("EXTENDED", kOnOff, "Also elastic and damping parts").Default("OFF"),
                      Enum("FILTER", kFilter, "SAE J211 filter").Default("NONE")}));
  s.push_back(Output("OUTPUT_SENSOR", "A sensor signal", kRefOutputSensor,
                     {Ref("SENSOR", kRefSensor, "Sensor").Required(),
                      Enum("FILTER", kFilter, "SAE J211 filter").Default("NONE")}));
  s.push_back(Output("OUTPUT_SWITCH", "Switch states", kRefOutputSwitch,
                     {RefList("SWITCH_LIST", kRefSwitch, "Switches").Required()}));
  s.push_back(Output("OUTPUT_JOINT_DOF", "Joint degrees of freedom", kRefOutputJointDof,
                     {Enum("SIGNAL_TYPE", "POS|VEL|ACC", "Signal").Default("POS"),
                      RefList("JOINT_LIST", kRefJoint, "Joints").All().Required(),
                      Enum("FILTER", kFilter, "SAE J211 filter").Default("NONE")}));

  // ---------------------------------------------------------------- Injury criteria
  auto injury = [&](std::string_view n, std::string_view meaning, std::vector<AttributeSpec> a) {
    s.push_back({.name = n, .meaning = meaning, .ref_class = kRefInjury, .attributes = Named(a),
                 .group = "Injury criteria"});
  };
  injury("INJURY.HIC", "Head injury criterion over a time window",
         {Ref("OUTPUT_ACC", kRefOutputBody, "Linear acceleration output of the head CG").Required(),
          Real("TIME_WINDOW", "s", "Maximum window (0.015 for HIC15, 0.036 for HIC36)")
              .In(kPositive).Default("0.036")});
  injury("INJURY.CONTIGUOUS_3MS", "Highest level exceeded continuously for 3 ms",
         {Ref("OUTPUT_ACC", kRefOutputBody, "Linear acceleration output").Required()});
  injury("INJURY.CUMULATIVE_3MS", "Highest level exceeded for 3 ms in total",
         {Ref("OUTPUT_ACC", kRefOutputBody, "Linear acceleration output").Required()});
  injury("INJURY.VC", "Viscous criterion V(t)*C(t)",
         {Ref("OUTPUT_DISP", kRefOutputBodyRel,
              "Output between the two points whose approach is the deflection (any SIGNAL_TYPE; "
              "its points and FILTER are used)").Required(),
          Real("CHEST_DEPTH", "m", "Chest depth for the compression C").Required().In(kPositive),
          Real("SCALE_FACTOR", "", "Scale factor").In(kPositive).Default("1"),
          Real("DEFORM_CONST", "", "Factor on CHEST_DEPTH in C = D / (DEFORM_CONST CHEST_DEPTH)")
              .In(kPositive).Default("1")});
  injury("INJURY.LOAD_CELL", "A load-cell signal component from a joint constraint output",
         {Ref("OUTPUT_LOAD", kRefOutputJoint, "Joint constraint output").Required(),
          Enum("SELECT_OBJECT", "PARENT|CHILD", "Side of the joint").Default("CHILD"),
          Enum("COMP", "X|Y|Z|R", "Component (R: resultant)").Required()});
  // Neck and femur criteria from a load-cell joint: the loads the child exerts on the parent
  // (SELECT_OBJECT="PARENT"), so that with the joint's z axis from parent to child a
  // positive z force is tension and a positive y moment flexion (docs/theory/injury.md).
  const AttributeSpec force = Ref("OUTPUT_FORCE", kRefOutputJoint, "Joint constraint output, SIGNAL_TYPE FORCE").Required();
  const AttributeSpec torque = Ref("OUTPUT_TORQUE", kRefOutputJoint, "Joint constraint output, SIGNAL_TYPE TORQUE").Required();
  const AttributeSpec side = Enum("SELECT_OBJECT", "PARENT|CHILD", "Side of the joint whose loads are read").Default("PARENT");
  injury("INJURY.NIJ", "Neck injury predictor Nij for one load case",
         {force, torque, side,
          Enum("LOAD_CASE", "NTE|NTF|NCE|NCF", "Tension/compression with extension/flexion").Required(),
          Str("INTERCEPTS", "Row of the Nij intercept table (injury/data/nij_intercepts.csv)").Default("hybrid3_50m"),
          Real("CONDYLE_OFFSET", "m", "Height of the occipital condyles above the load cell").Default("0")});
  injury("INJURY.NKM", "Neck criterion Nkm (rear impact) for one load case",
         {force, torque, side,
          Enum("LOAD_CASE", "NFA|NEA|NFP|NEP", "Flexion/extension with anterior/posterior shear").Required(),
          Str("INTERCEPTS", "Row of the Nkm intercept table (injury/data/nkm_intercepts.csv)").Default("human_50m"),
          Real("CONDYLE_OFFSET", "m", "Height of the occipital condyles above the load cell").Default("0")});
  injury("INJURY.NIC", "Neck injury criterion NIC for rear impacts",
         {Ref("OUTPUT_ACC_T1", kRefOutputBody, "Linear acceleration output of T1 (its X component)").Required(),
          Ref("OUTPUT_ACC_HEAD", kRefOutputBody, "Linear acceleration output of the head (its X component)")
              .Required(),
          Real("TIME_END", "s", "End of the evaluation (head restraint contact; default: the whole run)")
              .In(kPositive),
          Real("LENGTH", "m", "Length in NIC = LENGTH a_rel + v_rel^2").In(kPositive).Default("0.2")});
  injury("INJURY.FNIC", "Neck tension, shear or extension bending against an R94 limit",
         {force, torque, side,
          Enum("COMPONENT", "TENSION|SHEAR|BENDING", "Neck load").Required(),
          Str("LIMIT_CURVE", "Limit curve of injury/data/limit_curves.csv (default: R94's tension, shear or "
                             "extension-moment limit)"),
          Real("CONDYLE_OFFSET", "m", "Height of the occipital condyles above the load cell").Default("0")});
  injury("INJURY.CTI", "Combined thoracic index",
         {Ref("OUTPUT_ACC", kRefOutputBody, "Linear acceleration output of the spine (resultant, 3 ms clip)")
              .Required(),
          Ref("OUTPUT_DISP", kRefOutputBodyRel, "Output between the points whose approach is the deflection")
              .Required(),
          Str("INTERCEPTS", "Row of the CTI intercept table (injury/data/cti_intercepts.csv)").Default("hybrid3_50m")});
  injury("INJURY.FFC", "Femur force criterion: peak axial compression",
         {force, side,
          Str("LIMIT_CURVE", "Time-at-level curve of injury/data/limit_curves.csv").Default("r94_femur_compression")});

  // ---------------------------------------------------------------- Belts
  s.push_back({.name = "BELT",
               .meaning = "A multibody belt: segments between points, tied at belt tyings",
               .ref_class = kRefBelt,
               .attributes = Named({}),
               .children = {"BELT_SEGMENT", "BELT_TYING", "COMMENT"},
               .group = "Belts"});
  s.push_back({.name = "BELT_SEGMENT",
               .meaning = "A belt segment between two points",
               .attributes = {Id(),
                              Ref("POINT_REF_1", kRefPoint, "First point").Required(),
                              Ref("POINT_REF_2", kRefPoint, "Second point").Required(),
                              Ref("CHAR", kRefCharLoad, "Force-strain characteristic"),
                              Real("INITIAL_ELONGATION", "", "Initial strain").Default("0")},
               .group = "Belts"});
  s.push_back({.name = "BELT_TYING",
               .meaning = "A point through which belt material may slip from one segment to the next",
               .attributes = {Id(), Ref("POINT_REF_1", kRefPoint, "Point").Required()},
               .group = "Belts"});

  // ---------------------------------------------------------------- FE models
  s.push_back({.name = "FE_MODEL",
               .meaning = "A finite element model: nodes, elements, parts; its nodes are "
                          "given in the design configuration (every joint coordinate zero) "
                          "and each is carried by the body of its SUPPORT (docs/theory/facets.md)",
               .ref_class = kRefFeModel,
               .attributes = Named({}),
               .children = {"CONTROL_FE_MODEL", "CONTROL_FE_TIME_STEP", "TABLE", "COORDINATE.CARTESIAN",
                            "ELEMENT.TRIAD3", "ELEMENT.QUAD4", "PART", "PROPERTY.SHELL",
                            "MATERIAL.NULL", "MATERIAL.ISOLIN", "CHARACTERISTIC.CONTACT", "FUNCTION.XY",
                            "SUPPORT", "GROUP_FE", "COMMENT", "DISABLE"},
               .group = "FE models"});
  s.push_back({.name = "CONTROL_FE_MODEL",
               .meaning = "FE model control",
               .attributes = {Real("ALPHA_COEF", "", "Mass-proportional damping").In(kNonNegative),
                              Enum("MASS_LUMP_MTH", "GEOMETRICAL|ARITHMETIC", "Mass lumping")},
               .group = "FE models"});
  s.push_back({.name = "CONTROL_FE_TIME_STEP",
               .meaning = "FE time step control",
               .attributes = {Real("MIN_STEP", "s", "Smallest time step").In(kPositive),
                              Real("MAX_STEP", "s", "Largest time step").In(kPositive),
                              Real("REDUCTION_FACTOR", "", "Safety factor on the critical step").In(kUnit),
                              Int("CRITICAL_ELEMENTS", "Number of critical elements reported").In(kNonNegative),
                              Enum("TIME_INT_MTH", "NORMAL|SUBCYCLING", "Time integration"),
                              Int("NR_OF_CYCLES", "Cycles").In(kNonNegative)},
               .group = "FE models"});
  for (const char* n : {"COORDINATE.CARTESIAN", "ELEMENT.TRIAD3", "ELEMENT.QUAD4"}) {
    s.push_back({.name = n, .meaning = "FE table written directly as the element's CDATA "
                                       "(same rows as TABLE TYPE of the same name)",
                 .content = Content::kTable, .group = "FE models"});
  }
  s.push_back({.name = "PART",
               .meaning = "A set of elements with one material and property",
               .ref_class = kRefPart,
               .attributes = Named({Ref("MATERIAL", kRefMaterial, "Material").Required(),
                                    Ref("PROPERTY", kRefProperty, "Property").Required()}),
               .group = "FE models"});
  s.push_back({.name = "PROPERTY.SHELL",
               .meaning = "Shell element property",
               .ref_class = kRefProperty,
               .attributes = Named({Real("THICK", "m", "Thickness: contact starts half of it off the mid-surface")
                                        .Required()
                                        .In(kPositive)}),
               .group = "FE models"});
  s.push_back({.name = "MATERIAL.NULL",
               .meaning = "Material without stiffness (contact surfaces only)",
               .ref_class = kRefMaterial,
               .attributes = Named({Ref("CONTACT_CHAR", kRefCharContact,
                                        "The FE side's contact characteristic (CONTACT_TYPE of "
                                        "that side)")}),
               .group = "FE models"});
  s.push_back({.name = "MATERIAL.ISOLIN",
               .meaning = "Isotropic linear elastic material",
               .ref_class = kRefMaterial,
               .attributes = Named({Real("DENSITY", "kg/m^3", "Density").Required().In(kPositive),
                                    Real("YOUNGS_MODULUS", "Pa", "Young's modulus").Required().In(kPositive),
                                    Real("POISSON_RATIO", "", "Poisson's ratio").Required()
                                        .In({-1, 0.5, true, true}),
                                    Ref("CONTACT_CHAR", kRefCharContact, "Contact characteristic")}),
               .group = "FE models"});
  s.push_back({.name = "SUPPORT",
               .meaning = "Ties FE nodes rigidly to a body (each node to exactly one)",
               .attributes = Named({Ref("BODY", kRefBody, "Body").Required(),
                                    RealList("NODE_LIST", "", "Node IDs").Required()}),
               .group = "FE models"});
  s.push_back({.name = "GROUP_FE",
               .meaning = "A named group of FE parts or elements for contact definitions",
               .ref_class = kRefGroupFe,
               .attributes = Named({RefList("PART_LIST", kRefPart, "Parts").All(),
                                    RealList("ELEMENT_LIST", "", "Element IDs")}),
               .group = "FE models"});
  return s;
}
// clang-format on

}  // namespace

const std::vector<ElementSpec>& Schema() {
  static const std::vector<ElementSpec> kSchema = BuildSchema();
  return kSchema;
}

const TableSpec* FindTableSpec(std::string_view type) {
  static const std::vector<TableSpec> kTables = {
      {"XY_PAIR", {false, false}, "XI YI"},
      {"COORDINATE.CARTESIAN", {true, false, false, false}, "ID XI YI ZI"},
      {"ELEMENT.TRIAD3", {true, true, true, true, true}, "ID PART N1 N2 N3"},
      {"ELEMENT.QUAD4", {true, true, true, true, true, true}, "ID PART N1 N2 N3 N4"},
  };
  for (const TableSpec& t : kTables) {
    if (t.type == type) return &t;
  }
  return nullptr;
}

}  // namespace manikin
