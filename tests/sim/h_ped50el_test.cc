// The mid-size male pedestrian (models/h_ped50el_usr.xml) against seed Table 5.1, measured
// on the assembled model through the solver's own compile path: weight (within 0.1 %),
// standing height and shoulder breadth in the reference posture, seated height and knee
// height in a seated posture (hips and knees at 90 degrees), each within 1 %. The
// measurement definitions are in models/h_ped50el/README.md.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "manikin/core/geometry.h"
#include "manikin/sim/compile.h"
#include "manikin/sim/forces.h"
#include "manikin/sim/step.h"

namespace manikin::sim {
namespace {

// The user file's text with every rotation of its INITIAL.JOINT_POS elements set to zero:
// the erect reference posture the anthropometry is defined in (the delivered file stands
// with the arms a little out from the body).
std::string ReferencePostureDeck() {
  std::ifstream in(std::string(MANIKIN_SOURCE_DIR) + "/models/h_ped50el_usr.xml");
  std::stringstream text;
  text << in.rdbuf();
  std::string deck = text.str();
  static const std::regex rotation(R"((R[123])="[^"]*")");
  for (size_t at = deck.find("<INITIAL.JOINT_POS"); at != std::string::npos;
       at = deck.find("<INITIAL.JOINT_POS", at + 1)) {
    const size_t end = deck.find("/>", at);
    const std::string element = std::regex_replace(deck.substr(at, end - at), rotation, "$1=\"0\"");
    deck.replace(at, end - at, element);
  }
  return deck;
}

class PedestrianTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Diagnostics diag;
    const std::string path = ::testing::TempDir() + "/h_ped50el_reference.xml";
    std::ofstream(path) << ReferencePostureDeck();
    ReadOptions options;
    options.include_dirs = {std::string(MANIKIN_SOURCE_DIR) + "/models"};
    model_ = CompileDeckFile(path, options, diag);
    ASSERT_TRUE(model_.has_value()) << "the model does not compile";
  }

  int Surface(const std::string& name) const {
    for (size_t i = 0; i < model_->surfaces.size(); ++i) {
      if (model_->surfaces[i].name == name) return static_cast<int>(i);
    }
    ADD_FAILURE() << "no surface " << name;
    return -1;
  }
  JointIndex Joint(const std::string& name) const {
    const auto it = std::find(model_->joint_name.begin(), model_->joint_name.end(), name);
    EXPECT_NE(it, model_->joint_name.end()) << name;
    return static_cast<JointIndex>(it - model_->joint_name.begin());
  }
  // Sets the rotation of a spherical or free joint to `angle` about the model's y axis
  // (pitch down), whatever the orientation of the joint's frames.
  void Pitch(State& s, const std::string& joint, double angle) const {
    const LinkIndex l = model_->joint_first_link[Joint(joint)];
    Kinematics kin;
    ForwardKinematics(*model_, MakeInitialState(*model_), kin);
    const LinkIndex parent = model_->link_parent[l];
    // The joint's input frame in the model frame, in the reference posture.
    const Eigen::Matrix3d R_WJ = (model_->link_X_tree[l] * kin.X_link_world[parent]).R();
    const Eigen::Vector3d axis = R_WJ.transpose() * Eigen::Vector3d::UnitY();
    const Eigen::Quaterniond r(Eigen::AngleAxisd(angle, axis));
    double* q =
        s.q.data() + model_->link_q[l] + (model_->link_primitive[l] == Primitive::kFree ? 3 : 0);
    q[0] = r.w(), q[1] = r.x(), q[2] = r.y(), q[3] = r.z();
  }
  // The farthest extent of the named ellipsoids along direction d [m].
  double Extent(const State& s, std::initializer_list<const char*> names,
                const Eigen::Vector3d& d) const {
    Kinematics kin;
    ForwardKinematics(*model_, s, kin);
    double best = -INFINITY;
    for (const char* name : names) {
      const sim::Surface& sf = model_->surfaces[Surface(name)];
      const FrameMotion fm = CalcFrameMotion(kin, sf.frame);
      Ellipsoid e;
      e.center = fm.p_WoFo_W;
      e.R = fm.R_WF;
      e.semi_axes = sf.semi_axes;
      e.degree = sf.degree;
      best = std::max(best, d.dot(e.center) + CalcEllipsoidSupportValue(e, d));
    }
    return best;
  }

  std::optional<Model> model_;
};

const Eigen::Vector3d kUp(0, 0, 1), kDown(0, 0, -1), kLeft(0, 1, 0), kRight(0, -1, 0);

TEST_F(PedestrianTest, WeightIsTable51) {
  double mass = 0.0;
  for (double m : model_->body_mass) mass += m;
  EXPECT_EQ(model_->nbody(), 52);
  EXPECT_NEAR(mass, 75.7, 0.001 * 75.7);
}

TEST_F(PedestrianTest, StandingHeightAndShoulderBreadthAreTable51) {
  const State s = MakeInitialState(*model_);
  // Barefoot standing height: vertex to the sole of the foot (heel and toes).
  const double top = Extent(s, {"Head_ell"}, kUp);
  const double sole = -Extent(s, {"HeelL_ell", "ToesL_ell", "HeelR_ell", "ToesR_ell"}, kDown);
  EXPECT_NEAR(top - sole, 1.74, 0.01 * 1.74);
  // The shoes stand on the floor (z = 0).
  EXPECT_NEAR(-Extent(s, {"ShoeL_ell", "ShoeR_ell"}, kDown), 0.0, 1e-9);
  // Shoulder (bideltoid) breadth: across the upper arms.
  const double breadth = Extent(s, {"ArmUpL_ell"}, kLeft) + Extent(s, {"ArmUpR_ell"}, kRight);
  EXPECT_NEAR(breadth, 0.47, 0.01 * 0.47);
}

TEST_F(PedestrianTest, SeatedHeightAndKneeHeightAreTable51) {
  State s = MakeInitialState(*model_);
  for (const char* side : {"L", "R"}) {
    Pitch(s, std::string("Hip") + side + "_jnt", -M_PI / 2);  // thighs forward
    Pitch(s, std::string("Knee") + side + "_jnt", M_PI / 2);  // shanks down again
  }
  // Seated height: vertex above the seat, the lowest point of the buttocks and thighs.
  const double top = Extent(s, {"Head_ell"}, kUp);
  const double seat =
      -Extent(s,
              {"PelvisLateral_ell", "HipL_ell", "HipR_ell", "LegUp1L_ell", "LegUp1R_ell",
               "LegUp2L_ell", "LegUp2R_ell", "LegUp3L_ell", "LegUp3R_ell"},
              kDown);
  EXPECT_NEAR(top - seat, 0.92, 0.01 * 0.92);
  // Knee height: sole of the foot to the top of the knee.
  const double knee_top = Extent(s, {"LegUp3L_ell", "LegLow1L_ell"}, kUp);
  const double sole = -Extent(s, {"HeelL_ell", "ToesL_ell"}, kDown);
  EXPECT_NEAR(knee_top - sole, 0.54, 0.01 * 0.54);
}

// The fracture wiring end to end, on the model held rigid (every joint locked, so that an
// acceleration field loads every joint with the weight of what hangs below it): at
// 3000 m/s^2 the shear and bending moment at all eight fracture joints pass Table 5.3,
// their sensors' switches, logic and multi-port switches fire and the user file's
// STATE.JOINTs release exactly those eight; at 50 m/s^2 none is released. The default
// trigger, the transverse resultant (FractTorqueComp = FractForceComp = XY), breaks the
// bones whether the field is lateral (y) or frontal (x); the vendor's lateral-only trigger
// (X and Y) breaks them in the lateral field and not in the frontal one.
TEST_F(PedestrianTest, FractureJointsReleaseWhenTheirLoadsPassTable53) {
  std::ifstream in(std::string(MANIKIN_SOURCE_DIR) + "/models/h_ped50el_usr.xml");
  std::stringstream text;
  text << in.rdbuf();
  struct Case {
    const char* axis;
    const char* field;
    bool lateral_only;
    int released;
  };
  for (const Case& c :
       {Case{"AY", "50", false, 0}, Case{"AY", "3000", false, 8}, Case{"AX", "50", false, 0},
        Case{"AX", "3000", false, 8}, Case{"AY", "3000", true, 8}, Case{"AX", "3000", true, 0}}) {
    const std::string what =
        std::string(c.axis) + " " + c.field + (c.lateral_only ? " lateral-only" : "");
    std::string deck = text.str();
    if (c.lateral_only) {
      for (const auto& [name, comp] :
           {std::pair{"FractTorqueComp", "X"}, std::pair{"FractForceComp", "Y"}}) {
        const std::string define = std::string("VAR_NAME=\"") + name + "\"\n         VALUE=\"XY\"";
        const size_t at = deck.find(define);
        ASSERT_NE(at, std::string::npos) << name;
        deck.replace(at, define.size(),
                     std::string("VAR_NAME=\"") + name + "\"\n         VALUE=\"" + comp + "\"");
      }
    }
    deck.insert(deck.rfind("</MADYMO>"),
                std::string(R"(<FUNCTION.XY NAME="Field_fun"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 )") + c.field + "\n1 " +
                    c.field + R"(
]]></TABLE></FUNCTION.XY>
<LOAD.SYSTEM_ACC NAME="Field" SYSTEM_LIST="ALL" )" +
                    c.axis + R"(_FUNC="Field_fun"/>
)");
    const std::string path = ::testing::TempDir() + "/h_ped50el_fracture.xml";
    std::ofstream(path) << deck;
    Diagnostics diag;
    ReadOptions options;
    options.include_dirs = {std::string(MANIKIN_SOURCE_DIR) + "/models"};
    const std::optional<Model> m = CompileDeckFile(path, options, diag);
    ASSERT_TRUE(m.has_value()) << what;
    State s = MakeInitialState(*m);
    s.locked.assign(m->njoint(), true);
    Data d;
    BeginStep(*m, s, d);  // evaluates the sensors and switches at t = 0
    int released = 0;
    for (JointIndex j = 0; j < m->njoint(); ++j) {
      if (s.locked[j]) continue;
      ++released;
      const std::string& name = m->joint_name[j];
      EXPECT_TRUE(name == "LegUp3LCL_jnt" || name == "LegUp3LCR_jnt" ||
                  (name.starts_with("LegLow") && name.find("LC") != std::string::npos))
          << name << " (" << what << ")";
    }
    EXPECT_EQ(released, c.released) << what;
  }
}

// Table 5.7's positioning joints turn the way the table says: a positive R1, R2 or R3 in
// the user file's INITIAL.JOINT_POS turns the child body, relative to its parent, about
// the model's +x (roll right), +y (pitch down), +z (yaw left) or their opposites.
TEST_F(PedestrianTest, PositioningJointsTurnAsTable57Says) {
  std::stringstream text;
  text << ReferencePostureDeck();
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(),
                        Z = Eigen::Vector3d::UnitZ();
  const std::vector<std::pair<std::string, std::vector<Eigen::Vector3d>>> table = {
      {"Human_jnt", {X, Y, Z}},
      {"LumbarLow-LumbarUp_jnt", {-Z, Y, X}},
      {"LumbarUp-TorsoUp_jnt", {X, Y, Z}},
      {"TorsoUp-NeckLow_jnt", {Y}},
      {"NeckLow-NeckUp_jnt", {X, Y, Z}},
      {"NeckUp-Head_jnt", {X, Y, Z}},
      {"HipL_jnt", {X, Y, Z}},
      {"KneeL_jnt", {Y, -X, Z}},
      {"AnkleL_jnt", {Z, X, Y}},
      {"ShoulderL_jnt", {Y, X}},
      {"ElbowL_jnt", {Z, Y}},
      {"WristL_jnt", {Z, X}},
      {"HipR_jnt", {X, Y, Z}},
      {"KneeR_jnt", {Y, -X, Z}},
      {"AnkleR_jnt", {Z, X, Y}},
      {"ShoulderR_jnt", {Y, X}},
      {"ElbowR_jnt", {Z, Y}},
      {"WristR_jnt", {Z, X}}};
  ReadOptions options;
  options.include_dirs = {std::string(MANIKIN_SOURCE_DIR) + "/models"};
  const std::string path = ::testing::TempDir() + "/h_ped50el_positioning.xml";
  for (const auto& [joint, axes] : table) {
    for (size_t k = 0; k < axes.size(); ++k) {
      std::string deck = text.str();
      const size_t at = deck.find("JOINT=\"" + joint + "\"", deck.find("<INITIAL.JOINT_POS"));
      ASSERT_NE(at, std::string::npos) << joint;
      const std::string dof = "R" + std::to_string(k + 1) + "=\"0\"";
      const size_t d = deck.find(dof, at);
      ASSERT_NE(d, std::string::npos) << joint << " " << dof;
      deck.replace(d, dof.size(), "R" + std::to_string(k + 1) + "=\"0.1\"");
      std::ofstream(path) << deck;
      Diagnostics diag;
      const std::optional<Model> m = CompileDeckFile(path, options, diag);
      ASSERT_TRUE(m.has_value()) << joint;
      Kinematics kin;
      ForwardKinematics(*m, MakeInitialState(*m), kin);
      const JointIndex j = static_cast<JointIndex>(
          std::find(m->joint_name.begin(), m->joint_name.end(), joint) - m->joint_name.begin());
      const BodyIndex child = m->joint_child_body[j];
      LinkIndex pl = m->link_parent[m->joint_first_link[j]];
      while (pl != kWorld && m->link_body[pl] < 0) pl = m->link_parent[pl];
      auto world = [&](BodyIndex b) {
        return (m->body_X_link[b] * kin.X_link_world[m->body_link[b]]).R();
      };
      const Eigen::Matrix3d R_parent =
          pl == kWorld ? Eigen::Matrix3d::Identity() : world(m->link_body[pl]);
      const Eigen::AngleAxisd turn(R_parent.transpose() * world(child));
      EXPECT_NEAR(turn.angle(), 0.1, 1e-9) << joint << " R" << k + 1;
      EXPECT_LT((turn.axis() - axes[k]).norm(), 1e-9)
          << joint << " R" << k + 1 << " turns about " << turn.axis().transpose();
    }
  }
}

// The model included twice (seed §5.1: "can be used more than once in a deck"): a second
// system with its own ID, name and attachment 1.5 m further along x. Every body of the
// second copy is the first's, moved by 1.5 m, with the same mass; after 20 ms in gravity
// both copies have moved alike, and each copy's fracture switches act on its own joints.
TEST_F(PedestrianTest, TheModelCanBeIncludedTwice) {
  std::string deck = ReferencePostureDeck();
  const size_t from = deck.find("   <SYSTEM.MODEL");
  const size_t to = deck.find("</SYSTEM.MODEL>") + std::string("</SYSTEM.MODEL>\n").size();
  std::string second = deck.substr(from, to - from);
  auto swap = [&](const std::string& a, const std::string& b) {
    const size_t at = second.find(a);
    ASSERT_NE(at, std::string::npos) << a;
    second.replace(at, a.size(), b);
  };
  swap("ID=\"1\"", "ID=\"2\"");
  swap("NAME=\"Pedestrian_50th\"", "NAME=\"Pedestrian_2\"");
  swap("POS=\"0 0 0.02\"", "POS=\"1.5 0 0.02\"");
  deck.insert(to, second);
  deck.insert(deck.rfind("</MADYMO>"),
              R"(<LOAD.SYSTEM_ACC NAME="g" SYSTEM_LIST="ALL" AZ_FUNC="g_fun"/>
<FUNCTION.XY NAME="g_fun"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 -9.81
1 -9.81
]]></TABLE></FUNCTION.XY>
)");
  const std::string path = ::testing::TempDir() + "/h_ped50el_twice.xml";
  std::ofstream(path) << deck;
  ReadOptions options;
  options.include_dirs = {std::string(MANIKIN_SOURCE_DIR) + "/models"};
  Diagnostics diag;
  const std::optional<Model> m = CompileDeckFile(path, options, diag);
  ASSERT_TRUE(m.has_value()) << "two copies do not compile";
  ASSERT_EQ(m->nbody(), 2 * model_->nbody());
  State s = MakeInitialState(*m);
  Kinematics kin;
  auto pose = [&](BodyIndex b) { return m->body_X_link[b] * kin.X_link_world[m->body_link[b]]; };
  ForwardKinematics(*m, s, kin);
  const double z0 = pose(0).r.z();
  Data d;
  for (int k = 0; k < 2000; ++k) ASSERT_EQ(Step(*m, s, d), "") << "step " << k;
  ForwardKinematics(*m, s, kin);
  int pairs = 0;
  for (BodyIndex b = 0; b < m->nbody(); ++b) {
    if (m->body_system[b] != "Pedestrian_50th") continue;
    const auto it =
        std::find_if(m->body_name.begin(), m->body_name.end(), [&](const std::string& n) {
          return n == m->body_name[b] && m->body_system[&n - m->body_name.data()] == "Pedestrian_2";
        });
    ASSERT_NE(it, m->body_name.end()) << m->body_name[b];
    const BodyIndex c = static_cast<BodyIndex>(it - m->body_name.begin());
    EXPECT_DOUBLE_EQ(m->body_mass[b], m->body_mass[c]) << m->body_name[b];
    EXPECT_LT((pose(c).r - pose(b).r - Eigen::Vector3d(1.5, 0, 0)).norm(), 1e-9) << m->body_name[b];
    EXPECT_LT((pose(c).R() - pose(b).R()).norm(), 1e-9) << m->body_name[b];
    ++pairs;
  }
  EXPECT_EQ(pairs, model_->nbody());
  EXPECT_LT(pose(0).r.z(), z0 - 1e-3) << "the copies did not move in gravity";
  EXPECT_EQ(m->joint_state_changes.size(), 2 * model_->joint_state_changes.size());
}

}  // namespace
}  // namespace manikin::sim
