// The model summary of manikin-check --summary against closed forms: masses, centres of
// gravity in the initial posture, principal moments of a tensor with products of inertia,
// totals per system, joints and degrees of freedom, contact pairs.

#include "manikin/sim/summary.h"

#include <gtest/gtest.h>

#include "deck_test_util.h"

namespace manikin::sim {
namespace {

using testing::Compiled;
using testing::CompileText;
using testing::Lines;

TEST(SummaryTest, MassesCentresInertiasAndCounts) {
  // A: 2 kg at (1, 0, 0) with its centre 0.1 m up the body's z; B: 6 kg on a revolute joint
  // at (0, 0, 1), turned 90 deg about x so that its centre offset (0, 0.5, 0) points along
  // +z. B's inertia [[2, .5, 0], [.5, 2, 0], [0, 0, 1]] has the principal moments 1, 1.5, 2.5.
  const Compiled c = CompileText(R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="0.1" TIME_STEP="1e-4"/>
<SYSTEM.MODEL ID="1" NAME="S">
<BODY.RIGID NAME="A" MASS="2" INERTIA="1 1 1 0 0 0" CENTRE_OF_GRAVITY="0 0 0.1"/>
<JOINT.FREE NAME="Aj"><CRDSYS_OBJECT_1.REF POS="1 0 0"/><CRDSYS_OBJECT_2.MB BODY="A"/></JOINT.FREE>
<SURFACE.ELLIPSOID NAME="A_ell" SEMI_AXIS="0.1 0.1 0.1" CHAR="Soft"><CRDSYS_OBJECT_1.MB BODY="A"/></SURFACE.ELLIPSOID>
<SURFACE.ELLIPSOID NAME="A2_ell" SEMI_AXIS="0.1 0.1 0.1" CHAR="Soft"><CRDSYS_OBJECT_1.MB BODY="A"/></SURFACE.ELLIPSOID>
<CHARACTERISTIC.CONTACT NAME="Soft" LOAD_FUNC="k_fun"/>
<FUNCTION.XY NAME="k_fun"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 0
1 1000
]]></TABLE></FUNCTION.XY>
<SURFACE.PLANE NAME="Floor_pln" POINT_1="-1 -1 0" POINT_2="1 -1 0" POINT_3="-1 1 0"/>
<CONTACT.MB_MB NAME="A-Floor" MASTER_SURFACE="A_ell A2_ell" SLAVE_SURFACE="Floor_pln"><CONTACT_FORCE.CHAR CONTACT_TYPE="MASTER"/></CONTACT.MB_MB>
</SYSTEM.MODEL>
<SYSTEM.MODEL ID="2" NAME="T">
<BODY.RIGID NAME="B" MASS="6" INERTIA="2 2 1 0.5 0 0" CENTRE_OF_GRAVITY="0 0.5 0"/>
<JOINT.REVO NAME="Bj"><CRDSYS_OBJECT_1.REF POS="0 0 1"/><CRDSYS_OBJECT_2.MB BODY="B"/></JOINT.REVO>
<INITIAL.JOINT_POS JOINT="Bj" R1="pi/2"/>
<INITIAL.JOINT_STATUS JOINT="Bj" STATUS="LOCK"/>
</SYSTEM.MODEL>
</MADYMO>
)",
                                 "summary.xml");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const ModelSummary s = CalcModelSummary(*c.model);
  ASSERT_EQ(s.bodies.size(), 2u);
  EXPECT_EQ(s.bodies[0].name, "A");
  EXPECT_EQ(s.bodies[0].system, "S");
  EXPECT_DOUBLE_EQ(s.bodies[0].mass, 2.0);
  EXPECT_NEAR((s.bodies[0].cog_W - Eigen::Vector3d(1, 0, 0.1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s.bodies[1].cog_W - Eigen::Vector3d(0, 0, 1.5)).norm(), 0.0, 1e-12)
      << s.bodies[1].cog_W.transpose();
  EXPECT_NEAR(s.bodies[1].principal[0], 1.0, 1e-12);
  EXPECT_NEAR(s.bodies[1].principal[1], 1.5, 1e-12);
  EXPECT_NEAR(s.bodies[1].principal[2], 2.5, 1e-12);
  ASSERT_EQ(s.systems.size(), 2u);
  EXPECT_EQ(s.systems[1].name, "T");
  EXPECT_DOUBLE_EQ(s.total.mass, 8.0);
  // (2 (1, 0, 0.1) + 6 (0, 0, 1.5)) / 8
  EXPECT_NEAR((s.total.cog_W - Eigen::Vector3d(0.25, 0, 1.15)).norm(), 0.0, 1e-12);
  EXPECT_EQ(s.total.njoint, 2);
  EXPECT_EQ(s.total.ndof, 7);
  EXPECT_EQ(s.nlocked, 1);
  EXPECT_EQ(s.systems[0].ndof, 6);
  EXPECT_EQ(s.systems[1].ndof, 1);
  ASSERT_EQ(s.contacts.size(), 1u);
  EXPECT_EQ(s.contacts[0].npairs, 2);
  const std::string text = FormatModelSummary(s);
  EXPECT_NE(text.find("  T           1      1     1      6.000   0.0000   0.0000   1.5000\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("joints: 2 with 7 degrees of freedom, 1 locked at the start: JOINT.FREE 1, "
                      "JOINT.REVO 1\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("contacts: 1 with 2 candidate surface pairs\n  A-Floor     2 pairs\n"),
            std::string::npos)
      << text;
}

}  // namespace
}  // namespace manikin::sim
