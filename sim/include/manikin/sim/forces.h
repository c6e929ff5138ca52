#pragma once
// Loads of the force elements as link wrenches (docs/theory/restraints.md):
// frame kinematics, wrench application and the restraint loads.

#include <Eigen/Dense>
#include <array>
#include <vector>

#include "manikin/core/characteristic.h"
#include "manikin/core/geometry.h"
#include "manikin/sim/dynamics.h"
#include "manikin/sim/model.h"

namespace manikin::sim {

// Pose and velocity of an attached frame in the reference space.
struct FrameMotion {
  Eigen::Matrix3d R_WF = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_WoFo_W = Eigen::Vector3d::Zero();  // [m]
  Eigen::Vector3d w_WF_W = Eigen::Vector3d::Zero();    // [rad/s] angular velocity
  Eigen::Vector3d v_WFo_W = Eigen::Vector3d::Zero();   // [m/s] velocity of the origin
};
FrameMotion CalcFrameMotion(const Kinematics& kin, const AttachedFrame& frame);

// Adds a force F_W [N] acting at the point p_W [m] (both in the reference space) on `link`
// to its external spatial force (link coordinates). Nothing for the reference space.
void ApplyForce(const Kinematics& kin, LinkIndex link, const Eigen::Vector3d& p_W,
                const Eigen::Vector3d& F_W, std::vector<Vector6d>& f_ext);
// Adds a couple tau_W [N*m] (reference-space axes) on `link`.
void ApplyTorque(const Kinematics& kin, LinkIndex link, const Eigen::Vector3d& tau_W,
                 std::vector<Vector6d>& f_ext);

// What one restraint component did in the last evaluation (OUTPUT_RESTRAINT).
struct ComponentResult {
  double deflection = 0.0;  // [m | rad]
  double rate = 0.0;        // [m/s | rad/s]
  CharacteristicLoad load;  // carried load by part, after the ramp factor [N | N*m]
};

// A restraint acting within one composite body (dynamics.h, AbaWorkspace): its two frames
// (or its locked joint) cannot move, so its coordinates, loads and states stay what the
// evaluation that found it so computed. Its wrenches (link coordinates), generalised
// forces and power are kept here and added again, until the composites are rebuilt (a joint
// is released) or the restraint's ramp or stiffness factors change.
struct FrozenRestraint {
  int generation = -1;  // AbaWorkspace::composite_generation it holds for; -1: none
  double ramp = 1.0, scale_rotational = 1.0, scale_translational = 1.0;  // [-] as computed
  Vector6d f1 = Vector6d::Zero(), f2 = Vector6d::Zero();  // on frame 1's and frame 2's links
  std::array<double, 6> tau{};                            // on the joint's coordinates
  int tau_first = 0, tau_count = 0;                       // (JOINT) their velocity indices
  double dissipation = 0.0;                               // [W]
  bool guarded = false;                                   // the Cardan map was guarded
};

// Everything the element loads produce in one evaluation.
struct ElementLoads {
  std::vector<Vector6d> f_ext;              // (nlink) external spatial forces, link coordinates
  Eigen::VectorXd tau;                      // (nv) generalised forces (joint restraints)
  std::vector<HysteresisState> hysteresis;  // (nhysteresis) the states after this evaluation
  // (ncomponent) per restraint component, as Model::restraint_components: the components
  // of restraint r are [first_component, first_component + ncomponents).
  std::vector<ComponentResult> component;
  double dissipation_power = 0.0;   // [W] damping + friction power (<= 0 when resisting)
  std::vector<int> gimbal_guarded;  // restraints whose Cardan map hit the singularity
  // Contacts.
  std::vector<double>
      contact_offset;  // (npairs) INITIAL_TYPE="CORRECT" offsets after this evaluation
  std::vector<Eigen::Vector3d>
      contact_force;  // [N] (ncontact) summed force on the slave surfaces, reference axes
  std::vector<double>
      contact_penetration;  // [m] (ncontact) deepest penetration of the contact's pairs
  // [W] (npairs) power of each pair's forces on the two bodies, F_B . (v_B - v_A) at the
  // contact point: > 0 when the pair gives energy to the bodies, < 0 when it takes it.
  std::vector<double> contact_pair_power;
  int active_pairs = 0;     // pairs touching in this evaluation
  int active_fe_nodes = 0;  // CONTACT.MB_FE nodes touching in this evaluation
  int deep_pair = -1;       // a pair penetrating deeper than its ellipsoid allows, or -1
  // Workspace of CalcRestraintLoads (at most six entries): one restraint's coordinates
  // [m | rad], their rates [m/s | rad/s] and the generalised loads [N | N*m].
  std::vector<double> restraint_x, restraint_xd, restraint_Q;
  // Where each restraint component's table searches ended (ncomponent), and each FLEX_TORS
  // bending direction function's (nrestraint): kept from evaluation to evaluation so that
  // the lookups at slowly moving deflections are O(1). They never change a value.
  std::vector<CharacteristicSegments> restraint_segments;
  std::vector<uint32_t> restraint_direction_segment;
  std::vector<FrozenRestraint> frozen;  // (nrestraint) restraints within one composite
};

// A surface placed in the reference space for this evaluation (the member of its kind).
struct PlacedSurface {
  Ellipsoid ellipsoid;
  FinitePlane plane;
  Cylinder cylinder;
};

// Contact workspace kept from step to step: warm starts, the broad-phase structures and the
// conservative advancement of separated pairs (docs/theory/contacts.md, "Skipping separated
// pairs").
struct ContactCache {
  // Off: every pair is tested in every evaluation (the reference the skipping is tested
  // against); on, a pair known to be apart by a gap is not tested again until its two
  // surfaces could have moved by that gap, which gives the same loads.
  bool skip_separated = true;
  // On: an ellipsoid pair solved in the last two evaluations starts its Newton solve from
  // the solution extrapolated along its motion (one iteration instead of two at the models'
  // step); off: from the last solution. Both converge to the same answer.
  bool extrapolate_warm_start = true;
  std::vector<EllipsoidPairCache> warm;       // (npairs) the last solution
  std::vector<EllipsoidPairCache> warm_prev;  // (npairs) the one before
  std::vector<double> warm_time;              // [s] (npairs) the time of the last solution
  std::vector<double> warm_prev_time;         // [s] (npairs) of the one before
  long iterations = 0;  // geometry-query iterations summed over the evaluations (diagnostic)
  std::vector<std::vector<int>> pairs_of;  // surface -> pairs it is side A or B of
  std::vector<int> surfaces;               // surfaces in any pair
  std::vector<AlignedBox> boxes;           // (nsurface) of the last evaluation that placed it
  std::vector<double> boundary_width;      // [m] (nsurface) widest plane boundary
  std::vector<double> bounding_radius;     // [m] (nsurface) about the centre (planes: 0)
  // [m] (nsurface) the farthest point of the surface from its link's origin (infinite for a
  // plane on a body; 0 for the reference space, which does not move).
  std::vector<double> reach;
  // [m] (nsurface) a bound of how far any point of the surface has moved, summed over the
  // evaluations since the cache was built (infinite once a plane on a body turned).
  std::vector<double> travel;
  // [m] (npairs) the pair is tested again once travel[a] + travel[b] reaches this.
  std::vector<double> due_travel;
  // (npairs) a pair found apart with both surfaces on one composite body (dynamics.h):
  // the AbaWorkspace::composite_generation it was found in, so that it is not tested again
  // while those composites last (its surfaces cannot move against each other); -1: none.
  std::vector<int> apart_in_composite;
  std::vector<int> links;                // links carrying a surface of a pair
  std::vector<SpatialTransform> X_prev;  // (nlink) link poses of the last evaluation
  std::vector<double> moved_origin;      // [m] (nlink) this evaluation's origin displacement
  std::vector<double> moved_turn;        // [-] (nlink) |R - R_prev| (spectral norm)
  bool have_prev = false;                // X_prev holds an evaluation
  std::vector<int> placed_stamp;         // (nsurface) stamp of the evaluation that placed it
  std::vector<int> touched_stamp;        // (npairs) stamp of the last evaluation it touched in
  std::vector<int> correct_pairs;        // pairs of INITIAL_TYPE="CORRECT" contacts
  int stamp = 0;
  // Reused buffers of one evaluation (no allocation per step).
  std::vector<PlacedSurface> placed;
  std::vector<int> due;         // pairs tested in this evaluation
  std::vector<int> candidates;  // of those, the pairs whose boxes overlap
  std::vector<int> powered;     // pairs whose contact_pair_power the last evaluation set
};

// Adds the loads of every restraint at `state` to `loads` (f_ext, tau), evaluating the
// characteristics against state.hysteresis and storing the updated states in
// loads.hysteresis (the caller commits them after an accepted step). With `composites`
// (up to date for `state`, UpdateComposites), a restraint within one composite body is
// evaluated once and then reused (FrozenRestraint): the same loads to round-off, since its
// deflections do not change and its rates are zero.
void CalcRestraintLoads(const Model& model, const State& state, const Kinematics& kin,
                        ElementLoads& loads, const AbaWorkspace* composites = nullptr);

// Adds the loads of every contact pair that touches (CONTACT.MB_MB; docs/theory/contacts.md):
// a broad phase over the pairs' bounding boxes, the pair's geometry
// query, the characteristic on the penetration, damping and regularised Coulomb friction.
// With `composites` (up to date for `state`), a pair apart within one composite body is
// not tested again until the composites change.
void CalcContactLoads(const Model& model, const State& state, const Kinematics& kin,
                      ElementLoads& loads, ContactCache& cache,
                      const AbaWorkspace* composites = nullptr);

// Where a contact pair stands, for the initial-contact report (docs/theory/contacts.md,
// "Initial distances").
enum class PairProximity {
  kApart,     // separated; `distance` is exact (> 0, or 0 at first touch)
  kTouching,  // the pair pushes: `distance` = -penetration
  kBehind,    // an ellipsoid over a plane with its centre on the plane's material side: the
              //   plane does not push now and pushes it out the far side once the centre
              //   crosses (a reversed normal); `distance` = -(depth below the plane)
  kOutside,   // an ellipsoid beside a plane, beyond its boundary: `distance` is a lower bound
  kFar,       // beyond the geometry query's quick reject: `distance` is a lower bound
};

// One contact pair's signed distance and its penetration as a fraction of the thinner
// surface. The thickness of a surface is an ellipsoid's smallest semi-axis or a cylinder's
// radius; a plane has none, so the other surface decides.
struct PairDistance {
  int pair = 0;  // Model::contact_pairs
  PairProximity proximity = PairProximity::kApart;
  double distance = 0.0;   // [m] > 0 apart, < 0 overlapping (minus the depth)
  double thickness = 0.0;  // [m] of the thinner surface
  int thinner = -1;        // Model::surfaces: the surface that sets `thickness`
  double fraction = 0.0;   // [-] depth / thickness (0 when apart)
};

// Every contact pair at the positions of `kin`, in pair order, through the pair's own
// geometry query (ellipsoid pairs cold-started): a few microseconds a pair, for reports at
// the start of a run, not for the step.
std::vector<PairDistance> CalcContactPairDistances(const Model& model, const Kinematics& kin);

// The force law of one contact point (docs/theory/contacts.md, "Contact force"), for MB
// pairs and FE nodes alike: at penetration `pen` [m] along the unit normal n (the force on
// side B pushes along n) with the velocity v_rel = v_B - v_A there, the characteristic ch
// through its hysteresis state h (updated), the contact's DAMP_COEF and DAMP_AMP_FUNC, and
// Coulomb friction regularised over 10 mm/s. `area` scales the characteristic's loads and
// the damping: 1 for a force characteristic, a node's area for a STRESS one.
struct ContactPointForce {
  Eigen::Vector3d F = Eigen::Vector3d::Zero();  // [N] on side B, reference axes
  double Fn = 0.0;                              // [N] normal part (>= 0)
  double elastic = 0.0;                         // [N] elastic part of the normal load
  double dissipation = 0.0;                     // [W] damping and friction power (<= 0)
};
ContactPointForce CalcContactPointForce(const Contact& ct, const LoadCharacteristic& ch,
                                        HysteresisState& h, double pen, const Eigen::Vector3d& n,
                                        const Eigen::Vector3d& v_rel, double area = 1.0);

// A surface in the reference space at the link poses of `kin`.
PlacedSurface PlaceSurface(const Kinematics& kin, const Surface& s);

// CONTACT.MB_FE loads (docs/theory/facets.md): each node of a pair's FE group deeper than
// half its shell's thickness in the pair's multibody surface is pushed out along the
// surface's normal, by the characteristic's force, or its stress times the node's area;
// with damping, friction and hysteresis as for MB contacts (one state per node). Adds to
// the sums CalcContactLoads set (f_ext, contact force and penetration per contact,
// dissipated power); call it after CalcContactLoads.
void CalcFeContactLoads(const Model& model, const State& state, const Kinematics& kin,
                        ElementLoads& loads);

// Velocity [m/s] of the point of `link` at p_W (reference space), in reference axes.
Eigen::Vector3d CalcPointVelocity(const Kinematics& kin, LinkIndex link,
                                  const Eigen::Vector3d& p_W);

}  // namespace manikin::sim
