// The tree pass of the compiler (compile_tree.cc): INITIAL.JOINT_VEL on every joint type with
// turned axes. V4..V6 is the angular velocity of frame 2 relative to frame 1 in frame-1 axes
// (docs/theory/dynamics.md); the compiled velocities carry exactly that where the joint's
// rotations can, and the least-squares part with a warning (file:line, residual) where not.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "deck_test_util.h"
#include "manikin/core/rotation.h"
#include "manikin/sim/dynamics.h"
#include "manikin/sim/joint_coordinates.h"

namespace manikin::sim {
namespace {

using testing::Compiled;
using testing::CompileText;
using testing::Lines;

Eigen::Matrix3d Rx(double a) { return SuccessiveRotation({0, 1, 2}, {a, 0, 0}); }

// Frame 1 of the joint in the reference space (the ORIENT of CRDSYS_OBJECT_1.REF below).
Eigen::Matrix3d R_W1() { return SuccessiveRotation({2, 1, 0}, {0.3, -0.2, 0.5}); }

struct Result {
  Compiled c;
  Eigen::Vector3d w_12_1 = Eigen::Vector3d::Zero();  // [rad/s] frame 2 in frame 1, frame-1 axes
  int vel_line = 0;                                  // line of the INITIAL.JOINT_VEL element
};

// One joint of `type` on the reference space, turned to R1..R3 = 0.4 -0.3 0.2 (those it has),
// given V4..V6 = w; the child's frame 2 is turned on its body too.
Result Compile(const std::string& type, const Eigen::Vector3d& w, bool vel_first = false) {
  const JointTypeInfo& info = *FindJointType(type);
  std::string pos;
  for (std::string_view d : info.dofs) {
    if (d == "R1") pos += " R1=\"0.4\"";
    if (d == "R2") pos += " R2=\"-0.3\"";
    if (d == "R3") pos += " R3=\"0.2\"";
    if (d[0] == 'D') pos += " " + std::string(d) + "=\"0.1\"";
  }
  const std::string head =
      R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="0.1" TIME_STEP="1e-5"/>
<SYSTEM.MODEL NAME="S">
<ORIENTATION.SUCCESSIVE_ROT NAME="J1_ori" AXIS_1="Z" R1="0.3" AXIS_2="Y" R2="-0.2" AXIS_3="X" R3="0.5"/>
<ORIENTATION.SUCCESSIVE_ROT NAME="J2_ori" AXIS_1="Y" R1="0.7"/>
<BODY.RIGID NAME="A" MASS="1" INERTIA="0.1 0.1 0.1 0 0 0"/>
<)" + type +
      R"( NAME="J"><CRDSYS_OBJECT_1.REF ORIENT="J1_ori"/><CRDSYS_OBJECT_2.MB BODY="A" ORIENT="J2_ori"/></)" +
      type + ">\n";
  const std::string jpos = "<INITIAL.JOINT_POS JOINT=\"J\"" + pos + "/>\n";
  const std::string jvel = "<INITIAL.JOINT_VEL JOINT=\"J\" V4=\"" + FormatRoundTrip(w[0]) +
                           "\" V5=\"" + FormatRoundTrip(w[1]) + "\" V6=\"" + FormatRoundTrip(w[2]) +
                           "\"/>\n";
  const std::string body = vel_first ? jvel + jpos : jpos + jvel;
  Result r;
  r.vel_line =
      static_cast<int>(std::count(head.begin(), head.end(), '\n')) + 1 + (vel_first ? 0 : 1);
  r.c = CompileText(head + body + "</SYSTEM.MODEL>\n</MADYMO>\n");
  if (!r.c.model) return r;
  const Model& m = *r.c.model;
  const State s = MakeInitialState(m);
  Kinematics kin;
  ForwardKinematics(m, s, kin);
  // The last link's frame is frame 2; frame 1 is fixed in the reference space.
  const LinkIndex last = m.joint_first_link[0] + m.joint_nlinks[0] - 1;
  const Eigen::Vector3d w_W = kin.X_link_world[last].R() * kin.v_link[last].head<3>();
  r.w_12_1 = R_W1().transpose() * w_W;
  return r;
}

int Warnings(const Compiled& c) { return c.diag.warning_count(); }

// A velocity the joint can carry comes out exactly, without a warning; one it cannot is
// projected onto what it can carry, with a warning that names the element's line and the
// residual. `ok` is in the span of the joint's rotation axes at R1.., `off` is normal to it.
void ExpectCarried(const std::string& type, const Eigen::Vector3d& ok, const Eigen::Vector3d& off,
                   const std::string& residual) {
  SCOPED_TRACE(type);
  const Result a = Compile(type, ok);
  ASSERT_TRUE(a.c.model) << Lines(a.c.diag);
  EXPECT_EQ(Warnings(a.c), 0) << Lines(a.c.diag);
  EXPECT_LT((a.w_12_1 - ok).norm(), 1e-12) << a.w_12_1.transpose();
  if (off.norm() == 0) return;
  const Result b = Compile(type, ok + off);
  ASSERT_TRUE(b.c.model) << Lines(b.c.diag);
  ASSERT_EQ(Warnings(b.c), 1) << Lines(b.c.diag);
  const std::string text = FormatDiagnostic(b.c.diag.items()[0]);
  EXPECT_EQ(text.rfind("deck.xml:" + std::to_string(b.vel_line) + ": warning: INITIAL.JOINT_VEL: " +
                           type + " 'J' cannot carry the angular velocity V4 V5 V6 = (",
                       0),
            0u)
      << text;
  EXPECT_NE(text.find("(residual " + residual + " rad/s)"), std::string::npos) << text;
  EXPECT_LT((b.w_12_1 - ok).norm(), 1e-12) << b.w_12_1.transpose();
}

TEST(CompileTreeTest, JointVelocityOfThreeRotationJointsIsExact) {
  const Eigen::Vector3d w(0.3, -0.7, 1.1);
  for (const char* type : {"JOINT.FREE", "JOINT.SPHE", "JOINT.FREE_ROT_DISP"}) {
    ExpectCarried(type, w, Eigen::Vector3d::Zero(), "");
  }
}

// The universal joints' second axis is y turned by R1 about x: V4..V6 along x and Rx(R1) y
// are carried, the part along Rx(R1) z (normal to both) is not.
TEST(CompileTreeTest, JointVelocityOfUniversalJointsFollowsTheTurnedAxis) {
  const Eigen::Vector3d ok = 0.5 * Eigen::Vector3d::UnitX() + 0.8 * Rx(0.4).col(1);
  const Eigen::Vector3d off = 0.25 * Rx(0.4).col(2);
  for (const char* type : {"JOINT.UNIV", "JOINT.UNIV_TRAN"}) ExpectCarried(type, ok, off, "0.25");
}

TEST(CompileTreeTest, JointVelocityOfOneAxisJointsIsAlongX) {
  for (const char* type : {"JOINT.REVO", "JOINT.CYLI"}) {
    ExpectCarried(type, Eigen::Vector3d(0.9, 0, 0), Eigen::Vector3d(0, 0.3, -0.4), "0.5");
  }
}

TEST(CompileTreeTest, JointVelocityOfJointsWithoutRotationIsZero) {
  for (const char* type : {"JOINT.TRAN", "JOINT.BRAC"}) {
    ExpectCarried(type, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.3, 0, 0.4), "0.5");
  }
}

// The projection uses the initial position wherever INITIAL.JOINT_POS stands in the deck.
TEST(CompileTreeTest, JointVelocityBeforeJointPositionUsesThePosition) {
  const Eigen::Vector3d ok = 0.5 * Eigen::Vector3d::UnitX() + 0.8 * Rx(0.4).col(1);
  const Result r = Compile("JOINT.UNIV", ok, /*vel_first=*/true);
  ASSERT_TRUE(r.c.model) << Lines(r.c.diag);
  EXPECT_EQ(Warnings(r.c), 0) << Lines(r.c.diag);
  EXPECT_LT((r.w_12_1 - ok).norm(), 1e-12) << r.w_12_1.transpose();
}

// V1..V3 are the rates of D1..D3; one the joint has no D for is dropped with a warning.
TEST(CompileTreeTest, TranslationRatesFollowTheirDegreesOfFreedom) {
  const Compiled c = CompileText(R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="0.1" TIME_STEP="1e-5"/>
<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="A" MASS="1" INERTIA="0.1 0.1 0.1 0 0 0"/>
<JOINT.UNIV_TRAN NAME="J"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="A"/></JOINT.UNIV_TRAN>
<INITIAL.JOINT_POS JOINT="J" R1="0.4" R2="-0.3" D1="0.2"/>
<INITIAL.JOINT_VEL JOINT="J" V1="1.5" V2="0.5"/>
</SYSTEM.MODEL>
</MADYMO>
)");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  ASSERT_EQ(c.diag.items().size(), 1u) << Lines(c.diag);
  EXPECT_EQ(FormatDiagnostic(c.diag.items()[0]),
            "deck.xml:7: warning: INITIAL.JOINT_VEL: JOINT.UNIV_TRAN 'J' has no D2; V2 = 0.5 m/s "
            "is ignored");
  const Model& m = *c.model;
  std::vector<double> x, xd;
  CalcJointDofs(m, m.q0, m.v0, 0, x, &xd);
  ASSERT_EQ(xd.size(), 3u);
  EXPECT_EQ(xd[0], 0.0);
  EXPECT_EQ(xd[1], 0.0);
  EXPECT_EQ(xd[2], 1.5);
}

}  // namespace
}  // namespace manikin::sim
