// Composite bodies (dynamics.h, AbaWorkspace::merge_locked; docs/theory/dynamics.md,
// "Composite bodies"): links without active freedom merged into their nearest ancestor with
// freedom must give what the link-by-link passes give, to round-off, in the dynamics alone
// (random trees with random locks) and in whole runs of the pedestrian examples, where the
// restraints and contact pairs within a composite are also evaluated once and reused, and
// where fractures split the composites during the run.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <string>

#include "deck_test_util.h"
#include "manikin/sim/compile.h"
#include "manikin/sim/dynamics.h"
#include "manikin/sim/step.h"
#include "sim_test_util.h"

namespace manikin::sim {
namespace {

using testing::Lines;

// The largest difference of two vectors relative to the larger of their largest entry and
// `floor` (so that entries of round-off size are not compared relative to themselves).
template <class A, class B>
double RelativeDifference(const A& a, const B& b, double floor = 1.0) {
  double scale = floor, diff = 0.0;
  for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(a.size()); ++i) {
    scale = std::max({scale, std::abs(a[i]), std::abs(b[i])});
    diff = std::max(diff, std::abs(a[i] - b[i]));
  }
  return diff / scale;
}

double LinkVectorDifference(const std::vector<Vector6d>& a, const std::vector<Vector6d>& b) {
  double d = 0.0;
  EXPECT_EQ(a.size(), b.size());
  double scale = 1.0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i)
    scale = std::max({scale, a[i].cwiseAbs().maxCoeff(), b[i].cwiseAbs().maxCoeff()});
  for (size_t i = 0; i < a.size() && i < b.size(); ++i)
    d = std::max(d, (a[i] - b[i]).cwiseAbs().maxCoeff());
  return d / scale;
}

// Random trees of every primitive with random joints locked, random loads: the merged
// passes give the accelerations, link accelerations and joint wrenches of the link-by-link
// passes. One merged workspace serves all states of a tree, so that a change of the locks,
// or of a locked joint's position under the same locks, must rebuild the composites.
TEST(CompositeTest, RandomTreesWithLocksAgreeWithTheLinkByLinkPasses) {
  std::mt19937 rng(20261220);
  int merged_links = 0;
  for (int tree = 0; tree < 40; ++tree) {
    const Model m = testing::RandomTree(rng, 14);
    AbaWorkspace merged;  // reused over the states below
    State s = testing::RandomState(m, rng);
    for (int trial = 0; trial < 6; ++trial) {
      if (trial % 2 == 0) {
        // New locks (the root free joint stays free about half the time).
        for (int j = 0; j < m.njoint(); ++j) s.locked[j] = rng() % 5 < 2;
      } else {
        // The same locks, new positions (locked joints' included).
        s = [&] {
          State t = testing::RandomState(m, rng);
          t.locked = s.locked;
          return t;
        }();
      }
      Kinematics kin;
      ForwardKinematics(m, s, kin);
      Eigen::VectorXd tau = Eigen::VectorXd::Random(m.nv);
      std::vector<Vector6d> f_ext(m.nlink());
      for (Vector6d& f : f_ext) f = Vector6d::Random() * 10.0;

      AbaWorkspace plain;
      plain.merge_locked = false;
      Eigen::VectorXd qdd_plain, qdd_merged;
      std::vector<Vector6d> a_plain, a_merged, f_plain, f_merged;
      ForwardDynamics(m, s, kin, tau, f_ext, plain, qdd_plain, &a_plain, &f_plain);
      ForwardDynamics(m, s, kin, tau, f_ext, merged, qdd_merged, &a_merged, &f_merged);
      EXPECT_EQ(plain.nmembers, 0);
      merged_links += merged.nmembers;
      EXPECT_LT(RelativeDifference(qdd_plain, qdd_merged), 1e-10) << "tree " << tree;
      EXPECT_LT(LinkVectorDifference(a_plain, a_merged), 1e-10) << "tree " << tree;
      EXPECT_LT(LinkVectorDifference(f_plain, f_merged), 1e-10) << "tree " << tree;
      // Locked and fixed links below a parent are members; their accelerations vanish.
      for (LinkIndex i = 0; i < m.nlink(); ++i) {
        const bool member = m.link_parent[i] != kWorld && merged.nv[i] == 0;
        EXPECT_EQ(static_cast<bool>(merged.member[i]), member);
        if (merged.nv[i] == 0 && PrimitiveNv(m.link_primitive[i]) > 0) {
          EXPECT_EQ(qdd_merged.segment(m.link_v[i], PrimitiveNv(m.link_primitive[i])).norm(), 0.0);
        }
      }
    }
  }
  EXPECT_GT(merged_links, 200);  // the test merges, and often
}

// Runs `steps` steps of a model with and without merging, from the same state, comparing
// the states, the sensors, the restraint loads and the contact forces every `every` steps.
struct RunComparison {
  double state = 0.0, sensors = 0.0, restraints = 0.0, contacts = 0.0;
  State merged, plain;
  Data merged_data, plain_data;
};

RunComparison CompareRuns(const Model& m, int steps, int every) {
  RunComparison r;
  r.merged = r.plain = MakeInitialState(m);
  r.plain_data.aba.merge_locked = false;
  for (int k = 0; k < steps; ++k) {
    EXPECT_EQ(Step(m, r.merged, r.merged_data), "");
    EXPECT_EQ(Step(m, r.plain, r.plain_data), "");
    if (k % every != every - 1) continue;
    // The loads of the step's start (the last evaluation of Step).
    const Data &a = r.merged_data, &b = r.plain_data;
    r.state = std::max({r.state, RelativeDifference(r.merged.q, r.plain.q),
                        RelativeDifference(r.merged.v, r.plain.v)});
    r.sensors = std::max(r.sensors, RelativeDifference(a.sensor, b.sensor));
    for (size_t c = 0; c < a.loads.component.size(); ++c) {
      const double la = a.loads.component[c].load.total, lb = b.loads.component[c].load.total;
      r.restraints = std::max(r.restraints, std::abs(la - lb) / std::max({1.0, std::abs(la)}));
    }
    for (size_t c = 0; c < a.loads.contact_force.size(); ++c) {
      r.contacts =
          std::max(r.contacts, (a.loads.contact_force[c] - b.loads.contact_force[c]).norm() /
                                   std::max(1.0, b.loads.contact_force[c].norm()));
    }
    EXPECT_EQ(r.merged.locked, r.plain.locked) << "at t = " << r.merged.time;
  }
  return r;
}

std::optional<Model> Example(const std::string& name) {
  Diagnostics diag;
  std::optional<Model> m =
      CompileDeckFile(std::string(MANIKIN_SOURCE_DIR) + "/models/" + name, {}, diag);
  EXPECT_TRUE(m.has_value()) << Lines(diag);
  return m;
}

// The pedestrian impact's first 20 ms: 13 locked joints (the bone fracture joints) merged,
// the car reaching the legs at about 2 ms, the first fracture (LegLow2LCL_jnt) at 16.48 ms
// splitting a composite. Merged and link by link agree to round-off (the contacts to the
// Newton tolerance of their queries, whose warm starts differ where a pair was skipped).
TEST(CompositeTest, PedestrianImpactMergedEqualsLinkByLink) {
  const std::optional<Model> m = Example("e_ped50el.xml");
  ASSERT_TRUE(m);
  const RunComparison r = CompareRuns(*m, 2000, 50);
  EXPECT_GT(r.merged_data.aba.nmembers, 10);
  // Measured: states 2e-11, sensors 5e-13, restraints 3e-8 (Release; 1.1e-7 in the
  // unoptimised sanitizer build), contacts 5e-9. A stiff restraint's load carries the
  // states' differences times its stiffness.
  EXPECT_LT(r.state, 1e-9);
  EXPECT_LT(r.sensors, 1e-7);
  EXPECT_LT(r.restraints, 1e-6);
  EXPECT_LT(r.contacts, 1e-6);
  // The first fracture happened in both, and split the composites (a second build).
  int released = 0;
  for (int j = 0; j < m->njoint(); ++j) released += m->joint_locked0[j] && !r.merged.locked[j];
  EXPECT_EQ(released, 1);
  EXPECT_GE(r.merged_data.aba.composite_generation, 2);
}

// The settling run: every joint but the pedestrian's free root locked, so the pedestrian is
// one composite body; its 43 restraints act within it and are evaluated once, and its
// self-contact pairs apart are not tested again. 30 ms of standing, and RK4 for 5 ms.
TEST(CompositeTest, SettlingMergedEqualsLinkByLink) {
  std::optional<Model> m = Example("e_ped50el_settle.xml");
  ASSERT_TRUE(m);
  const RunComparison r = CompareRuns(*m, 3000, 100);
  // The model stands symmetric: its lateral motion and loads are zero in exact arithmetic
  // and grow from round-off in either run (an unstable sway, to 1e-4 N in 30 ms, with
  // opposite signs in the two runs). Measured (Release): states 1.4e-10, sensors 1.0e-5,
  // restraints 4e-8, contacts 9e-9; compared with tenfold room.
  EXPECT_LT(r.state, 1e-8);
  EXPECT_LT(r.sensors, 1e-4);
  EXPECT_LT(r.restraints, 1e-6);
  EXPECT_LT(r.contacts, 1e-6);
  // The restraints within the composite hold a reused evaluation of these composites.
  const Data& d = r.merged_data;
  int frozen = 0;
  for (const FrozenRestraint& f : d.loads.frozen)
    frozen += f.generation == d.aba.composite_generation;
  EXPECT_GT(frozen, 30);
  int apart = 0;
  for (int g : d.contact_cache.apart_in_composite) apart += g == d.aba.composite_generation;
  EXPECT_GT(apart, 50);

  m->runge_kutta = true;
  const RunComparison rk = CompareRuns(*m, 500, 50);
  EXPECT_LT(rk.state, 1e-9);
  EXPECT_LT(rk.sensors, 1e-4);
  EXPECT_LT(rk.restraints, 1e-6);
}

// The start of the two-body decks below, to be continued inside the SYSTEM.MODEL: a free
// root body A and a body B on a locked JOINT.<kind> `joint` 0.2 m below it, over `end` s at
// a step of 1e-4 s.
std::string TwoBodyDeck(const std::string& end, const std::string& kind, const std::string& joint) {
  return R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END=")" +
         end + R"(" TIME_STEP="1e-4"/>
<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="A" MASS="2" CENTRE_OF_GRAVITY="0 0 -0.1" INERTIA="0.02 0.02 0.01 0 0 0"/>
<BODY.RIGID NAME="B" MASS="1" CENTRE_OF_GRAVITY="0.1 0 0" INERTIA="0.01 0.01 0.005 0 0 0"/>
<JOINT.FREE NAME="Root_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="A"/></JOINT.FREE>
<JOINT.)" +
         kind + R"( NAME=")" + joint +
         R"("><CRDSYS_OBJECT_1.MB BODY="A" POS="0 0 -0.2"/><CRDSYS_OBJECT_2.MB BODY="B"/></JOINT.)" +
         kind + R"(>
<INITIAL.JOINT_STATUS JOINT=")" +
         joint + R"(" STATUS="LOCK"/>)";
}

// A restraint within a composite with a RAMP, and one across a joint that a switch
// releases: reused only while its ramp factor and the composites stay as they were, so
// that the loads follow the ramp and the release as without merging.
TEST(CompositeTest, FrozenRestraintsFollowTheirRampAndTheRelease) {
  const auto c = testing::CompileText(TwoBodyDeck("0.05", "SPHE", "Fract_jnt") + R"(
<INITIAL.JOINT_POS JOINT="Fract_jnt" R1="0.2" R2="-0.1"/>
<INITIAL.JOINT_VEL JOINT="Root_jnt" V1="0.5" V4="1" V5="2"/>
<CHARACTERISTIC.LOAD NAME="C" LOAD_FUNC="f" DAMP_COEF="0.5"/>
<FUNCTION.XY NAME="f"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
-1 -100
1 100
]]></TABLE></FUNCTION.XY>
<RESTRAINT.CARDAN NAME="Ramped_res" R1_CHAR="C" R2_CHAR="C" R3_CHAR="C" RAMP="0.01 0.02">
  <CRDSYS_OBJECT_1.MB BODY="A" POS="0 0 -0.2"/><CRDSYS_OBJECT_2.MB BODY="B"/>
</RESTRAINT.CARDAN>
<RESTRAINT.KELVIN NAME="Kv" CHAR="C" UND_LENGTH="0.1">
  <POINT_OBJECT_1.MB BODY="A" POS="0 0.1 0"/><POINT_OBJECT_2.MB BODY="B" POS="0.2 0 0"/>
</RESTRAINT.KELVIN>
<SWITCH.TIME ID="1" NAME="Break_swi" TIME="0.03"/>
<STATE.JOINT JOINT_LIST="Fract_jnt" SWITCH="Break_swi"/>
</SYSTEM.MODEL>
)" + testing::GravityElements() + "</MADYMO>\n");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const RunComparison r = CompareRuns(*c.model, 500, 1);
  EXPECT_LT(r.state, 1e-10);
  EXPECT_LT(r.restraints, 1e-10);
  EXPECT_LT(r.sensors, 1e-10);
  EXPECT_FALSE(r.merged.locked[1]);
  // The ramp reached its end, and the Kelvin spring carries load.
  const Data& d = r.merged_data;
  EXPECT_GT(std::abs(d.loads.component[0].load.total), 1.0);
  EXPECT_GT(std::abs(d.loads.component[3].load.total), 0.1);
}

// The step forms the joint wrenches of composite roots on demand (JointWrench) and fills
// Data::f_joint only for members and the links right below them: every link's wrench is
// the one ForwardDynamics gives with every wrench filled, bit for bit, in the impact (13
// locked joints) and in the settling run (all but one).
TEST(CompositeTest, JointWrenchesOnDemandEqualEveryWrench) {
  for (const char* deck : {"e_ped50el.xml", "e_ped50el_settle.xml"}) {
    const std::optional<Model> m = Example(deck);
    ASSERT_TRUE(m);
    State s = MakeInitialState(*m);
    Data d;
    for (int k = 0; k < 300; ++k) ASSERT_EQ(Step(*m, s, d), "");
    CalcDynamics(*m, s, d);
    AbaWorkspace ws = d.aba;
    Eigen::VectorXd qdd;
    std::vector<Vector6d> every;
    ForwardDynamics(*m, s, d.kin, d.loads.tau, d.f_total, ws, qdd, nullptr, &every, true);
    ASSERT_EQ(static_cast<int>(every.size()), m->nlink());
    int members = 0;
    for (LinkIndex i = 0; i < m->nlink(); ++i) {
      members += d.aba.member[i];
      EXPECT_EQ(JointWrench(*m, d, i), every[i]) << deck << " link " << i;
    }
    EXPECT_GT(members, 10) << deck;
  }
}

// A locked joint given an initial velocity starts at rest: the state has zero velocities
// there, and its damped RESTRAINT.JOINT reads a zero rate (no damping load) both merged
// and link by link.
TEST(CompositeTest, ALockedJointWithAnInitialVelocityStartsAtRest) {
  const auto c = testing::CompileText(TwoBodyDeck("0.01", "REVO", "Hinge_jnt") + R"(
<INITIAL.JOINT_POS JOINT="Hinge_jnt" R1="0.3"/>
<INITIAL.JOINT_VEL JOINT="Hinge_jnt" V4="5"/>
<CHARACTERISTIC.LOAD NAME="C" LOAD_FUNC="f" DAMP_COEF="2"/>
<FUNCTION.XY NAME="f"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
-1 -100
1 100
]]></TABLE></FUNCTION.XY>
<RESTRAINT.JOINT NAME="Hinge_res" JOINT="Hinge_jnt" Q1_CHAR="C"/>
</SYSTEM.MODEL>
</MADYMO>
)");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const Model& m = *c.model;
  ASSERT_NE(m.v0.norm(), 0.0);  // the deck gives the locked joint a velocity
  const State s = MakeInitialState(m);
  EXPECT_EQ(s.v.norm(), 0.0);
  for (const bool merge : {true, false}) {
    Data d;
    d.aba.merge_locked = merge;
    CalcDynamics(m, s, d);
    const ComponentResult& r = d.loads.component[0];
    EXPECT_NEAR(r.deflection, 0.3, 1e-12);
    EXPECT_EQ(r.rate, 0.0);
    EXPECT_EQ(r.load.damping, 0.0);
    EXPECT_NEAR(r.load.elastic, 30.0, 1e-9);
  }
}

}  // namespace
}  // namespace manikin::sim
