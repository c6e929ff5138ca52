// manikin-scale's library (sim/scale.h): the laws against closed forms, the exact inertia
// transform against a point cloud, copies of shared characteristics, DEFINEs, dynamic
// similitude of a scaled spring-mass, the reference model reproduced by unit factors, and
// the errors of the input files.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "deck_test_util.h"
#include "manikin/core/check.h"
#include "manikin/core/deck_index.h"
#include "manikin/core/deck_writer.h"
#include "manikin/scale/scale.h"
#include "manikin/sim/step.h"

namespace manikin::scale {
namespace {

namespace fs = std::filesystem;

class ScaleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("manikin_scale_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }

  // A parameter model of the test deck: bodies A (Pelvis) and B (UpperLeg), all 35
  // reference dimensions 1 (weight 10 kg, stature 2 m, so that ratios read easily).
  std::string Par(const std::string& extra = "", const std::string& parts = "") {
    std::ostringstream o;
    o << "<MANIKIN_PARAMETER_MODEL VERSION=\"1\" USER_FILE=\"t_usr.xml\" SEX=\"M\">\n";
    for (const DimensionDef& d : Dimensions()) {
      const double v = d.key == "weight" ? 10 : d.key == "stature" ? 2 : 1;
      o << "<DIMENSION KEY=\"" << d.key << "\" VALUE=\"" << v << "\" UNIT=\"" << DimensionUnit(d)
        << "\"/>\n";
    }
    for (std::string_view p : PartNames()) {
      const std::string bodies = p == "Pelvis" ? "A" : p == "UpperLeg" ? "B" : "";
      if (parts.find("NAME=\"" + std::string(p) + "\"") != std::string::npos) continue;
      o << "<PART NAME=\"" << p << "\" BODIES=\"" << bodies
        << "\" DEPTH=\"chest_depth\" BREADTH=\"chest_breadth\" LENGTH=\"seated_height\"/>\n";
    }
    o << parts << extra << "</MANIKIN_PARAMETER_MODEL>\n";
    return Write("t.par", o.str());
  }

  // A deck of two bodies: A on a free joint, B on a translational joint along x with a
  // restraint, a Cardan restraint, an ellipsoid, a plane, two sensors with switches.
  void WriteDeck(const std::string& defines = "", const std::string& extra = "") {
    Write("t_inc.xml", R"(<MADYMO_INCLUDE>
<BODY.RIGID NAME="A" MASS="2" CENTRE_OF_GRAVITY="0.1 0.2 0.3" INERTIA="0.05 0.04 0.03 0 0 0"/>
<BODY.RIGID NAME="B" MASS="1" CENTRE_OF_GRAVITY="0 0 -0.1" INERTIA="0.02 0.02 0.01 0 0 0"/>
<JOINT.FREE NAME="Root_jnt"><CRDSYS_OBJECT_1.REF POS="0 0 1"/><CRDSYS_OBJECT_2.MB BODY="A"/></JOINT.FREE>
<JOINT.TRAN NAME="AB_jnt"><CRDSYS_OBJECT_1.MB BODY="A" POS="0.1 0.2 -0.4"/><CRDSYS_OBJECT_2.MB BODY="B"/></JOINT.TRAN>
<FUNCTION.XY NAME="lin_fun"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
-0.01 -100
0.01 100
]]></TABLE></FUNCTION.XY>
<FUNCTION.XY NAME="rot_fun"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
-1 -10
1 10
]]></TABLE></FUNCTION.XY>
<CHARACTERISTIC.LOAD ID="3" NAME="Lin_char" LOAD_FUNC="lin_fun" DAMP_COEF="5" HYS_MODEL="1" HYS_SLOPE="20000" ELAS_LIMIT="0.002"/>
<CHARACTERISTIC.LOAD ID="4" NAME="Rot_char" LOAD_FUNC="rot_fun" DAMP_COEF="0.5"/>
<RESTRAINT.JOINT NAME="AB_res" JOINT="AB_jnt" Q1_CHAR="Lin_char" Q1_FRIC_LOAD="3"/>
<RESTRAINT.CARDAN NAME="AB_card" R1_CHAR="Rot_char" R1_FRIC_TORQUE="0.7">
  <CRDSYS_OBJECT_1.MB BODY="A"/><CRDSYS_OBJECT_2.MB BODY="B"/>
</RESTRAINT.CARDAN>
<CHARACTERISTIC.CONTACT NAME="Skin_chr" LOAD_FUNC="lin_fun"/>
<SURFACE.ELLIPSOID NAME="A_ell" SEMI_AXIS="0.1 0.2 0.3" CHAR="Skin_chr"><CRDSYS_OBJECT_1.MB BODY="A" POS="0.01 0.02 0.03"/></SURFACE.ELLIPSOID>
<SURFACE.PLANE NAME="B_pln" BODY="B" POINT_1="0 0 0" POINT_2="0.1 0 0" POINT_3="0 0.1 0"/>
<SENSOR.JOINT_CONSTRAINT NAME="F_snsr" JOINT="AB_jnt" SIGNAL_TYPE="FORCE" COMP="Y"/>
<SENSOR.JOINT_CONSTRAINT NAME="T_snsr" JOINT="AB_jnt" SIGNAL_TYPE="TORQUE" COMP="Y"/>
<SWITCH.SENSOR NAME="F_swi" SENSOR="F_snsr" LEVEL="#FLevel" TIME_DELAY="0.001"/>
<SWITCH.SENSOR NAME="T_swi" SENSOR="T_snsr" LEVEL="40"/>
)" + extra + "</MADYMO_INCLUDE>\n");
    Write("t_usr.xml",
          R"(<MADYMO><CONTROL_ANALYSIS.TIME TIME_START="0" TIME_END="0.01" TIME_STEP="1e-5"/>
<SYSTEM.MODEL NAME="M">
<DEFINE VAR_NAME="FLevel" VALUE="500"/>
)" + defines + R"(<INCLUDE FILE="t_inc.xml"/>
<INITIAL.JOINT_POS JOINT="Root_jnt" D1="0" D2="0" D3="0.5" R1="0" R2="0" R3="0"/>
<INITIAL.JOINT_POS JOINT="AB_jnt" D1="0.02"/>
</SYSTEM.MODEL></MADYMO>
)");
  }

  std::string Factors(double g, double mass, const std::string& upper_leg = "") {
    std::ostringstream o;
    o << "part,depth,breadth,length,mass\n";
    for (std::string_view p : PartNames()) {
      if (p == "UpperLeg" && !upper_leg.empty())
        o << upper_leg << "\n";
      else
        o << p << "," << g << "," << g << "," << g << "," << mass << "\n";
    }
    return Write("f.csv", o.str());
  }

  std::optional<ScaleResult> ScaleWith(const std::string& par_path, const std::string& factors,
                                       Diagnostics& diag) {
    const auto par = ReadParModel(par_path, diag);
    if (!par) return std::nullopt;
    auto target = ReadFactorFile(factors, diag);
    if (!target || !FillTarget(*par, *target, diag)) return std::nullopt;
    return ScaleModel(*par, *target, {}, diag);
  }

  fs::path dir_;
};

// The first element named `tag` with NAME `name` in a document.
const Node* Find(const Node& n, std::string_view tag, std::string_view name) {
  for (const Node& c : n.children) {
    if (c.kind == NodeKind::kElement && c.name == tag && c.Value("NAME") == name) return &c;
    if (const Node* f = Find(c, tag, name)) return f;
  }
  return nullptr;
}
std::vector<double> Numbers(std::string_view s) {
  std::vector<double> v;
  std::istringstream in{std::string(s)};
  for (double x; in >> x;) v.push_back(x);
  return v;
}
std::vector<double> TableOf(const Node& fn) {
  std::vector<double> v;
  for (const Node& t : fn.children) {
    if (t.name != "TABLE") continue;
    std::istringstream in(t.Text());
    for (std::string line; std::getline(in, line);) {
      if (line.find('|') != std::string::npos) continue;
      for (double x : Numbers(line)) v.push_back(x);
    }
  }
  return v;
}

TEST_F(ScaleTest, UniformFactorsFollowTheClosedForms) {
  WriteDeck();
  const double l = 1.3, mu = l * l * l;  // equal density: tau = sqrt(mu / l) = l
  Diagnostics diag;
  auto r = ScaleWith(Par(), Factors(l, mu), diag);
  ASSERT_TRUE(r) << sim::testing::Lines(diag);
  const Node& inc = r->deck.documents[1].node;
  const Node& usr = r->deck.documents[0].node;
  const Node* a = Find(inc, "BODY.RIGID", "A");
  EXPECT_NEAR(std::stod(std::string(a->Value("MASS"))), 2 * mu, 1e-9);
  const auto cg = Numbers(a->Value("CENTRE_OF_GRAVITY"));
  EXPECT_NEAR(cg[2], 0.3 * l, 1e-9);
  const auto in = Numbers(a->Value("INERTIA"));
  EXPECT_NEAR(in[0], 0.05 * std::pow(l, 5), 1e-9);  // kg m^2: mu l^2
  const auto e = Numbers(Find(inc, "SURFACE.ELLIPSOID", "A_ell")->Value("SEMI_AXIS"));
  EXPECT_NEAR(e[1], 0.2 * l, 1e-9);
  const auto p2 = Numbers(Find(inc, "SURFACE.PLANE", "B_pln")->Value("POINT_2"));
  EXPECT_NEAR(p2[0], 0.1 * l, 1e-9);
  // Loads: force l^2, moment l^3, deflection l, angle 1; N/m l; N s/m l tau = l^2;
  // N m s/rad l^3 tau = l^4.
  const auto lin = TableOf(*Find(inc, "FUNCTION.XY", "lin_fun"));
  EXPECT_NEAR(lin[2], 0.01 * l, 1e-12);
  EXPECT_NEAR(lin[3], 100 * l * l, 1e-9);
  const auto rot = TableOf(*Find(inc, "FUNCTION.XY", "rot_fun"));
  EXPECT_NEAR(rot[2], 1, 1e-12);
  EXPECT_NEAR(rot[3], 10 * l * l * l, 1e-9);
  const Node* lc = Find(inc, "CHARACTERISTIC.LOAD", "Lin_char");
  EXPECT_NEAR(std::stod(std::string(lc->Value("DAMP_COEF"))), 5 * l * l, 1e-9);
  EXPECT_NEAR(std::stod(std::string(lc->Value("HYS_SLOPE"))), 20000 * l, 1e-6);
  EXPECT_NEAR(std::stod(std::string(lc->Value("ELAS_LIMIT"))), 0.002 * l, 1e-12);
  EXPECT_NEAR(
      std::stod(std::string(Find(inc, "CHARACTERISTIC.LOAD", "Rot_char")->Value("DAMP_COEF"))),
      0.5 * std::pow(l, 4), 1e-9);
  EXPECT_NEAR(std::stod(std::string(Find(inc, "RESTRAINT.JOINT", "AB_res")->Value("Q1_FRIC_LOAD"))),
              3 * l * l, 1e-9);
  EXPECT_NEAR(
      std::stod(std::string(Find(inc, "RESTRAINT.CARDAN", "AB_card")->Value("R1_FRIC_TORQUE"))),
      0.7 * l * l * l, 1e-9);
  // Levels: force and torque of the joint's part, the DEFINE scaled once, delays by tau.
  EXPECT_NEAR(std::stod(std::string(Find(inc, "SWITCH.SENSOR", "T_swi")->Value("LEVEL"))),
              40 * l * l * l, 1e-9);
  EXPECT_EQ(Find(inc, "SWITCH.SENSOR", "F_swi")->Value("LEVEL"), "#FLevel");
  ASSERT_EQ(r->defines.size(), 1u);
  EXPECT_NEAR(r->defines[0].written, 500 * l * l, 1e-9);
  EXPECT_NEAR(std::stod(std::string(Find(inc, "SWITCH.SENSOR", "F_swi")->Value("TIME_DELAY"))),
              0.001 * l, 1e-12);
  // Joint positions: the translation of AB (B's part) scaled, the free root's D3 too (no GROUND).
  bool seen = false;
  for (const Node& c : usr.FirstElement()->children) {
    for (const Node& x : c.children) {
      if (x.name == "INITIAL.JOINT_POS" && x.Value("JOINT") == "AB_jnt") {
        EXPECT_NEAR(std::stod(std::string(x.Value("D1"))), 0.02 * l, 1e-12);
        seen = true;
      }
    }
  }
  EXPECT_TRUE(seen);
  // The scaled pair passes the checker.
  Diagnostics check;
  CheckDeck(r->deck, check);
  EXPECT_EQ(check.error_count() + check.warning_count(), 0) << sim::testing::Lines(check);
}

// A material factor e on the moduli: forces e l^2, tau = l / sqrt(e), damping sqrt(e) l^2.
TEST_F(ScaleTest, AModulusRatioScalesForcesAndTime) {
  WriteDeck();
  const double l = 1.3, e = 0.6;
  Diagnostics diag;
  const auto par = ReadParModel(Par(), diag);
  ASSERT_TRUE(par) << sim::testing::Lines(diag);
  auto target = ReadFactorFile(Factors(l, l * l * l), diag);
  ASSERT_TRUE(target);
  target->modulus_ratio = e;
  auto r = ScaleModel(*par, *target, {}, diag);
  ASSERT_TRUE(r) << sim::testing::Lines(diag);
  const Node& inc = r->deck.documents[1].node;
  EXPECT_NEAR(TableOf(*Find(inc, "FUNCTION.XY", "lin_fun"))[3], 100 * e * l * l, 1e-9);
  EXPECT_NEAR(TableOf(*Find(inc, "FUNCTION.XY", "lin_fun"))[2], 0.01 * l, 1e-12);
  EXPECT_NEAR(
      std::stod(std::string(Find(inc, "CHARACTERISTIC.LOAD", "Lin_char")->Value("DAMP_COEF"))),
      5 * std::sqrt(e) * l * l, 1e-8);
  EXPECT_NEAR(std::stod(std::string(Find(inc, "SWITCH.SENSOR", "F_swi")->Value("TIME_DELAY"))),
              0.001 * l / std::sqrt(e), 1e-11);
  EXPECT_NEAR(r->defines[0].written, 500 * e * l * l, 1e-9);
}

// J = integral r r^T dm maps as J' = mu S J S under x' = S x: the scaled inertia equals that
// of the scaled point cloud, for a body whose inertia axes are turned (off-diagonal terms).
TEST_F(ScaleTest, InertiaIsTheExactAffineTransform) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const double m = 3.0;
  std::vector<Eigen::Vector3d> pts(400);
  for (auto& p : pts) p = Eigen::Vector3d(0.3 * u(rng), 0.1 * u(rng) + 0.05 * u(rng), 0.2 * u(rng));
  const Eigen::Matrix3d rot =
      Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  for (auto& p : pts) p = rot * p;
  auto inertia = [&](const std::vector<Eigen::Vector3d>& q, double mass) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : q) c += p / q.size();
    Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
    for (const auto& p : q) {
      const Eigen::Vector3d r = p - c;
      I += mass / q.size() * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
    }
    return I;
  };
  const Eigen::Matrix3d I0 = inertia(pts, m);
  auto six = [](const Eigen::Matrix3d& I) {
    std::ostringstream o;
    o.precision(17);
    o << I(0, 0) << " " << I(1, 1) << " " << I(2, 2) << " " << I(0, 1) << " " << I(1, 2) << " "
      << I(0, 2);
    return o.str();
  };
  WriteDeck("", "");
  std::string inc;
  {
    std::ifstream f(dir_ / "t_inc.xml");
    inc.assign(std::istreambuf_iterator<char>(f), {});
  }
  inc.replace(inc.find("INERTIA=\"0.02 0.02 0.01 0 0 0\""), 30, "INERTIA=\"" + six(I0) + "\"");
  Write("t_inc.xml", inc);
  const Eigen::Vector3d s(1.2, 0.7, 1.5);
  const double mu = 0.9;
  Diagnostics diag;
  auto r = ScaleWith(Par(),
                     Factors(1, 1,
                             "UpperLeg," + std::to_string(s[0]) + "," + std::to_string(s[1]) + "," +
                                 std::to_string(s[2]) + "," + std::to_string(mu)),
                     diag);
  ASSERT_TRUE(r) << sim::testing::Lines(diag);
  std::vector<Eigen::Vector3d> scaled = pts;
  for (auto& p : scaled) p = s.asDiagonal() * p;
  const Eigen::Matrix3d want = inertia(scaled, m * mu);
  const auto got = Numbers(Find(r->deck.documents[1].node, "BODY.RIGID", "B")->Value("INERTIA"));
  const double w[6] = {want(0, 0), want(1, 1), want(2, 2), want(0, 1), want(1, 2), want(0, 2)};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(got[i], w[i], 1e-8 * want.trace()) << i;
}

// An ellipsoid turned against its body, scaled by different factors per direction, is the
// exact image of the original: every scaled surface point lies on the new ellipsoid.
TEST_F(ScaleTest, ATurnedEllipsoidGetsExactNewAxes) {
  WriteDeck("",
            R"(<ORIENTATION.SUCCESSIVE_ROT NAME="Tilt_ori" AXIS_1="Z" R1="0.5" AXIS_2="X" R2="0.3"/>
<SURFACE.ELLIPSOID NAME="B_ell" SEMI_AXIS="0.05 0.1 0.2"><CRDSYS_OBJECT_1.MB BODY="B" POS="0.01 0 -0.1" ORIENT="Tilt_ori"/></SURFACE.ELLIPSOID>
)");
  const Eigen::Vector3d s(1.5, 0.8, 1.2);
  Diagnostics diag;
  auto r = ScaleWith(Par(), Factors(1, 1, "UpperLeg,1.5,0.8,1.2,1"), diag);
  ASSERT_TRUE(r) << sim::testing::Lines(diag);
  // Read the scaled deck back and compile it: the new ellipsoid in B's frame.
  Diagnostics d;
  const DeckIndex index(r->deck, d);
  auto model = sim::CompileDeck(index, d);
  ASSERT_TRUE(model) << sim::testing::Lines(d);
  const auto it = std::find_if(model->surfaces.begin(), model->surfaces.end(),
                               [](const auto& x) { return x.name == "B_ell"; });
  ASSERT_NE(it, model->surfaces.end());
  const Eigen::Matrix3d R0 = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                             Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d a0(0.05, 0.1, 0.2), c0(0.01, 0, -0.1);
  for (int i = 0; i < 50; ++i) {
    const double u = 0.7 * i, v = 0.3 + 0.05 * i;
    const Eigen::Vector3d local(a0[0] * std::cos(u) * std::sin(v),
                                a0[1] * std::sin(u) * std::sin(v), a0[2] * std::cos(v));
    const Eigen::Vector3d q =
        s.asDiagonal() * (c0 + R0 * local);  // the scaled image of a surface point
    const Eigen::Vector3d m = it->R_BS.transpose() * (q - it->p_BS);
    const double f = (m.array() / it->semi_axes.array()).square().sum();
    EXPECT_NEAR(f, 1.0, 1e-7) << i;
  }
  Diagnostics check;
  CheckDeck(r->deck, check);
  EXPECT_EQ(check.error_count() + check.warning_count(), 0) << sim::testing::Lines(check);
}

TEST_F(ScaleTest, ACharacteristicOfTwoPartsIsCopiedForOne) {
  // Lin_char also serves a restraint of A's part (Pelvis) on the root joint.
  WriteDeck("", R"(<RESTRAINT.JOINT NAME="Root_res" JOINT="Root_jnt" Q1_CHAR="Lin_char"/>
)");
  Diagnostics diag;
  auto r = ScaleWith(Par("<JOINT_PART JOINT=\"Root_jnt\" PART=\"Pelvis\"/>\n"),
                     Factors(1, 1, "UpperLeg,2,2,2,8"), diag);
  ASSERT_TRUE(r) << sim::testing::Lines(diag);
  const Node& inc = r->deck.documents[1].node;
  // The first use in deck order (AB_res, UpperLeg, factor 2) keeps the original; Root_res
  // (Pelvis, factor 1) gets a copy named after its part.
  const std::string ab(Find(inc, "RESTRAINT.JOINT", "AB_res")->Value("Q1_CHAR"));
  const std::string root(Find(inc, "RESTRAINT.JOINT", "Root_res")->Value("Q1_CHAR"));
  EXPECT_EQ(ab, "Lin_char");
  EXPECT_EQ(root, "Lin_char_Pelvis");
  const Node* c_ab = Find(inc, "CHARACTERISTIC.LOAD", ab);
  const Node* c_root = Find(inc, "CHARACTERISTIC.LOAD", root);
  ASSERT_TRUE(c_ab && c_root);
  EXPECT_NEAR(std::stod(std::string(c_ab->Value("DAMP_COEF"))), 5 * 2 * 2, 1e-9);
  EXPECT_NEAR(std::stod(std::string(c_root->Value("DAMP_COEF"))), 5, 1e-12);
  EXPECT_EQ(c_ab->Value("ID"), "3");
  EXPECT_EQ(c_root->Value("ID"), "5");  // the next free ID of the element type
  // The function follows: one table per set of factors; the contact (Pelvis) shares the
  // unscaled one.
  const std::string fn_ab(c_ab->Value("LOAD_FUNC")), fn_root(c_root->Value("LOAD_FUNC"));
  EXPECT_NE(fn_ab, fn_root);
  EXPECT_EQ(Find(inc, "CHARACTERISTIC.CONTACT", "Skin_chr")->Value("LOAD_FUNC"), fn_root);
  EXPECT_NEAR(TableOf(*Find(inc, "FUNCTION.XY", fn_ab))[3], 400, 1e-9);
  EXPECT_NEAR(TableOf(*Find(inc, "FUNCTION.XY", fn_root))[3], 100, 1e-12);
  Diagnostics check;
  CheckDeck(r->deck, check);
  EXPECT_EQ(check.error_count() + check.warning_count(), 0) << sim::testing::Lines(check);
}

TEST_F(ScaleTest, ADefineWithTwoLawsIsRefused) {
  // FLevel is a force level of AB's part and now also the translation of the root.
  WriteDeck();
  std::string usr;
  {
    std::ifstream f(dir_ / "t_usr.xml");
    usr.assign(std::istreambuf_iterator<char>(f), {});
  }
  usr.replace(usr.find("D3=\"0.5\""), 8, "D3=\"#FLevel\"");
  Write("t_usr.xml", usr);
  Diagnostics diag;
  EXPECT_FALSE(ScaleWith(Par(), Factors(1.5, 2), diag));
  EXPECT_NE(sim::testing::Lines(diag).find("DEFINE 'FLevel' is used where it scales by"),
            std::string::npos)
      << sim::testing::Lines(diag);
}

// A switch of the user file is not a physical quantity: a text DEFINE naming a sensor's
// component (the pedestrian's FractTorqueComp) is carried as written, while the level its
// switch compares with scales by the moment law; the scaled deck compiles with the sensor
// reading the transverse resultant.
TEST_F(ScaleTest, ASwitchDefineIsCarriedUnscaled) {
  WriteDeck(
      R"(<DEFINE VAR_NAME="TrigComp" VALUE="XY"/>
<DEFINE VAR_NAME="TLevel" VALUE="40"/>
)",
      R"(<SENSOR.JOINT_CONSTRAINT NAME="Trig_snsr" JOINT="AB_jnt" SIGNAL_TYPE="TORQUE" COMP="#TrigComp"/>
<SWITCH.SENSOR NAME="Trig_swi" SENSOR="Trig_snsr" LEVEL="#TLevel"/>
)");
  const double l = 1.3, mu = l * l * l;
  Diagnostics diag;
  auto r = ScaleWith(Par(), Factors(l, mu), diag);
  ASSERT_TRUE(r) << sim::testing::Lines(diag);
  const Node& usr = r->deck.documents[0].node;
  const Node* comp = nullptr;
  const Node* level = nullptr;
  for (const Node& c : usr.FirstElement()->children) {
    for (const Node& x : c.children) {
      if (x.name == "DEFINE" && x.Value("VAR_NAME") == "TrigComp") comp = &x;
      if (x.name == "DEFINE" && x.Value("VAR_NAME") == "TLevel") level = &x;
    }
  }
  ASSERT_TRUE(comp && level);
  EXPECT_EQ(comp->Value("VALUE"), "XY");
  EXPECT_NEAR(std::stod(std::string(level->Value("VALUE"))), 40 * l * l * l, 1e-9);
  for (const DefineChange& c : r->defines) EXPECT_NE(c.name, "TrigComp");
  EXPECT_EQ(Find(r->deck.documents[1].node, "SENSOR.JOINT_CONSTRAINT", "Trig_snsr")->Value("COMP"),
            "#TrigComp");
  Diagnostics check;
  const DeckIndex index(r->deck, check);
  CheckDeck(r->deck, check);
  const auto model = sim::CompileDeck(index, check);
  ASSERT_TRUE(model) << sim::testing::Lines(check);
  EXPECT_EQ(check.error_count() + check.warning_count(), 0) << sim::testing::Lines(check);
  const auto it = std::find_if(model->sensors.begin(), model->sensors.end(),
                               [](const sim::Sensor& s) { return s.name == "Trig_snsr"; });
  ASSERT_NE(it, model->sensors.end());
  EXPECT_EQ(it->component, 4);  // XY
}

// A spring-mass scaled by l with equal density (tau = l) moves as x'(l t) = l x(t); with the
// time step scaled by tau too, semi-implicit Euler reproduces it to round-off.
TEST_F(ScaleTest, AScaledSpringMassIsDynamicallySimilar) {
  WriteDeck();
  const double l = 2.0;
  Diagnostics diag;
  auto r = ScaleWith(Par(), Factors(l, l * l * l), diag);
  ASSERT_TRUE(r) << sim::testing::Lines(diag);
  auto simulate = [](const Deck& deck, double t_end, double dt) {
    Diagnostics d;
    const DeckIndex index(deck, d);
    auto model = sim::CompileDeck(index, d);
    EXPECT_TRUE(model) << sim::testing::Lines(d);
    model->time_step = dt;
    // Hold the root still: lock it, and take AB's translation.
    sim::State s = sim::MakeInitialState(*model);
    s.locked[0] = true;
    sim::Data data;
    while (s.time < t_end - 1e-12) EXPECT_EQ(sim::Step(*model, s, data), "");
    return s.q[s.q.size() - 1];
  };
  Diagnostics rd;
  const Deck ref = ReadDeck((dir_ / "t_usr.xml").string(), {}, rd);
  const double x1 = simulate(ref, 0.004, 1e-5);
  const double x2 = simulate(r->deck, 0.004 * l, 1e-5 * l);
  EXPECT_NEAR(x2, l * x1, 1e-9 * std::abs(x1)) << x1 << " " << x2;
  EXPECT_GT(std::abs(x1 - 0.02), 1e-4);  // it moved
}

// Unit factors give back the reference pedestrian byte for byte (but for the header and
// the include's name).
TEST(ScaleModelTest, UnitFactorsReproduceThePedestrian) {
  const std::string src = MANIKIN_SOURCE_DIR;
  Diagnostics diag;
  auto par = ReadParModel(src + "/models/h_ped50el.par", diag);
  ASSERT_TRUE(par) << sim::testing::Lines(diag);
  Target t;
  t.mode = Target::Mode::kFactors;
  t.factors.resize(PartNames().size());
  auto r = ScaleModel(*par, t, {"x_usr.xml", "h_ped50el_inc.xml", false}, diag);
  ASSERT_TRUE(r) << sim::testing::Lines(diag);
  auto strip = [](std::string s) {
    const size_t a = s.find("<!--"), b = s.find("-->");
    return s.erase(a, b + 3 - a);
  };
  std::ifstream f(src + "/models/h_ped50el_inc.xml");
  const std::string want((std::istreambuf_iterator<char>(f)), {});
  EXPECT_EQ(strip(WriteDocumentToString(r->deck.documents[1])), strip(want));
  // Table 5.1 as the .par measures it on the model.
  const auto m = MeasureDeck(*par, r->deck, diag);
  EXPECT_NEAR(m.at("stature"), 1.74, 1e-6);
  EXPECT_NEAR(m.at("seated_height"), 0.92, 0.005);
  EXPECT_NEAR(m.at("shoulder_breadth"), 0.47, 0.005);
  EXPECT_NEAR(m.at("knee_height_sitting"), 0.54, 0.005);
  EXPECT_NEAR(m.at("weight"), 75.7, 1e-6);
}

TEST_F(ScaleTest, ParErrorsNameTheFileAndLine) {
  WriteDeck();
  Diagnostics diag;
  EXPECT_FALSE(ReadParModel(Par("",
                                "<PART NAME=\"Tail\" BODIES=\"A\" DEPTH=\"chest_depth\" "
                                "BREADTH=\"chest_depth\" LENGTH=\"stature\"/>\n"),
                            diag));
  EXPECT_NE(sim::testing::Lines(diag).find("PART NAME 'Tail' is not one of the 14 parts"),
            std::string::npos);
  // A body of the deck in no part, and a part naming a body the deck lacks.
  Diagnostics d2;
  const std::string p = Par("",
                            "<PART NAME=\"Pelvis\" BODIES=\"A Z\" DEPTH=\"chest_depth\" "
                            "BREADTH=\"chest_breadth\" LENGTH=\"seated_height\"/>\n"
                            "<PART NAME=\"UpperLeg\" BODIES=\"\" DEPTH=\"chest_depth\" "
                            "BREADTH=\"chest_breadth\" LENGTH=\"seated_height\"/>\n");
  EXPECT_FALSE(ScaleWith(p, Factors(1, 1), d2));
  const std::string l2 = sim::testing::Lines(d2);
  EXPECT_NE(l2.find("lists body 'Z', which the deck"), std::string::npos) << l2;
  EXPECT_NE(l2.find("body 'B' of"), std::string::npos) << l2;
  EXPECT_NE(l2.find("is in no PART"), std::string::npos) << l2;
}

TEST_F(ScaleTest, TargetAndFactorErrorsNameTheFileLineAndValue) {
  Diagnostics d;
  EXPECT_FALSE(ReadFactorFile(Write("f.csv", "part,depth,breadth,length,mass\nHead,1,0,1,1\n"), d));
  EXPECT_NE(
      sim::testing::Lines(d).find("f.csv:2: error: part 'Head': factor '0' must be a number > 0"),
      std::string::npos)
      << sim::testing::Lines(d);
  Diagnostics d2;
  EXPECT_FALSE(ReadFactorFile(Write("g.csv", "part,depth,breadth,length,mass\nHead,1,1,1\n"), d2));
  EXPECT_NE(sim::testing::Lines(d2).find("g.csv:2: error: part 'Head' needs 4 factors"),
            std::string::npos);
  EXPECT_NE(sim::testing::Lines(d2).find("part 'Neck' has no factors"), std::string::npos);
  Diagnostics d3;
  EXPECT_FALSE(ReadTargetFile(Write("t.csv", "dimension,value,unit\nstature,5.7,ft\n"), d3));
  EXPECT_NE(
      sim::testing::Lines(d3).find("t.csv:2: error: 'stature': unit 'ft' is not m, cm, mm or in"),
      std::string::npos)
      << sim::testing::Lines(d3);
  Diagnostics d4;
  EXPECT_FALSE(ReadTargetFile(Write("u.csv", "dim,value\n"), d4));
  EXPECT_NE(sim::testing::Lines(d4).find("u.csv:1: error: the header is 'dim,value'"),
            std::string::npos);
  // Plausibility: a stature of 174 m (cm written as m) and a chest breadth in mm as m.
  WriteDeck();
  Diagnostics d5;
  auto par = ReadParModel(Par(), d5);
  ASSERT_TRUE(par) << sim::testing::Lines(d5);
  auto t =
      ReadTargetFile(Write("v.csv", "dimension,value,unit\nstature,174,m\nweight,70,kg\n"), d5);
  ASSERT_TRUE(t);
  EXPECT_FALSE(FillTarget(*par, *t, d5));
  EXPECT_NE(sim::testing::Lines(d5).find(
                "v.csv:2: error: stature 174 m is outside plausible human statures"),
            std::string::npos);
  Diagnostics d6;
  auto t6 = ReadTargetFile(
      Write("w.csv", "dimension,value,unit\nstature,1.8,m\nweight,70,kg\nchest_breadth,300,m\n"),
      d6);
  ASSERT_TRUE(t6);
  EXPECT_FALSE(FillTarget(*par, *t6, d6));
  EXPECT_NE(
      sim::testing::Lines(d6).find("w.csv:4: error: 'chest_breadth' = 300 m is not plausible"),
      std::string::npos)
      << sim::testing::Lines(d6);
  Diagnostics d7;
  auto t7 = ReadTargetFile(Write("x.csv", "dimension,value,unit\nseated_height,0.9,m\n"), d7);
  ASSERT_TRUE(t7);
  EXPECT_FALSE(FillTarget(*par, *t7, d7));
  EXPECT_NE(sim::testing::Lines(d7).find("needs at least 'stature' and 'weight'"),
            std::string::npos);
}

// Errors met while scaling name the file and line of the value: a table row that is not a
// number (found by the deck reader, before anything is scaled), and a target DEFINE the
// model does not use.
TEST_F(ScaleTest, ScalingErrorsNameTheirLine) {
  WriteDeck();
  std::string inc;
  {
    std::ifstream f(dir_ / "t_inc.xml");
    inc.assign(std::istreambuf_iterator<char>(f), {});
  }
  inc.replace(inc.find("0.01 100"), 8, "0.01 lots");  // line 9 of t_inc.xml
  Write("t_inc.xml", inc);
  Diagnostics d;
  EXPECT_FALSE(ScaleWith(Par(), Factors(1.2, 1.728), d));
  EXPECT_NE(sim::testing::Lines(d).find(
                "t_inc.xml:9: error: column YI needs a finite number, got 'lots'"),
            std::string::npos)
      << sim::testing::Lines(d);

  WriteDeck();
  Diagnostics d2;
  const auto par = ReadParModel(Par(), d2);
  ASSERT_TRUE(par);
  auto t = ReadTargetFile(Write("d.csv",
                                "dimension,value,unit\nstature,1.8,m\nweight,70,kg\n"
                                "define,NoSuchLevel,300,N\n"),
                          d2);
  ASSERT_TRUE(t && FillTarget(*par, *t, d2)) << sim::testing::Lines(d2);
  EXPECT_FALSE(ScaleModel(*par, *t, {}, d2));
  EXPECT_NE(sim::testing::Lines(d2).find(
                "d.csv:4: error: the target sets DEFINE 'NoSuchLevel' (300), which the model "
                "does not use"),
            std::string::npos)
      << sim::testing::Lines(d2);
}

// Each malformed element of a .par is named with its line (the test .par: line 1 the root,
// 2..36 the dimensions, 37..50 the parts, then `extra`).
TEST_F(ScaleTest, EveryParErrorNamesItsLine) {
  WriteDeck();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"<DIMENSION KEY=\"girth\" VALUE=\"1\" UNIT=\"m\"/>\n",
       "t.par:51: error: DIMENSION KEY 'girth' is not one of the 35"},
      {"<DIMENSION KEY=\"stature\" VALUE=\"tall\" UNIT=\"m\"/>\n",
       "t.par:51: error: DIMENSION 'stature': VALUE 'tall' UNIT 'm' is not a positive value"},
      {"<DIMENSION KEY=\"stature\" VALUE=\"2\" UNIT=\"m\"/>\n",
       "t.par:51: error: DIMENSION 'stature' is given twice"},
      {"<PART NAME=\"Head\" BODIES=\"\" DEPTH=\"chest_depth\" BREADTH=\"chest_breadth\" "
       "LENGTH=\"seated_height\"/>\n",
       "t.par:51: error: PART 'Head' is given twice"},
      {"<POSTURE NAME=\"Sit\"><JOINT_POSITION JOINT=\"AB_jnt\" D1=\"0\"/></POSTURE>\n",
       "t.par:51: error: <JOINT_POSITION> in a POSTURE: only JOINT_POS is allowed"},
      {"<JOINT_PART JOINT=\"AB_jnt\" PART=\"Tail\"/>\n",
       "t.par:51: error: JOINT_PART PART 'Tail' is not a part"},
      {"<GROUND JOINT=\"Root_jnt\" DOF=\"R3\" SURFACES=\"B_pln\"/>\n",
       "t.par:51: error: GROUND DOF 'R3' is not D1, D2 or D3"},
      {"<GROUND JOINT=\"Root_jnt\" DOF=\"D3\" SURFACES=\"\"/>\n",
       "t.par:51: error: GROUND has no SURFACES"},
      {"<MEASURE DIMENSION=\"reach\" TYPE=\"HEIGHT\" TOP=\"A_ell\" BOTTOM=\"B_pln\"/>\n",
       "t.par:51: error: MEASURE DIMENSION 'reach' is not a dimension key"},
      {"<MEASURE DIMENSION=\"stature\" TYPE=\"WIDTH\" SURFACES=\"A_ell\"/>\n",
       "t.par:51: error: MEASURE TYPE 'WIDTH' is not HEIGHT, LENGTH_X, BREADTH, DEPTH or MASS"},
      {"<MEASURE DIMENSION=\"stature\" TYPE=\"HEIGHT\" TOP=\"A_ell\"/>\n",
       "t.par:51: error: MEASURE HEIGHT needs TOP and BOTTOM surfaces"},
      {"<MEASURE DIMENSION=\"chest_breadth\" TYPE=\"BREADTH\"/>\n",
       "t.par:51: error: MEASURE BREADTH needs SURFACES"},
      {"<MEASURE DIMENSION=\"stature\" TYPE=\"HEIGHT\" TOP=\"A_ell\" BOTTOM=\"B_pln\" "
       "POSTURE=\"Sit\"/>\n",
       "t.par:51: error: MEASURE POSTURE 'Sit' is not a POSTURE of this file"},
      {"<MEASURE DIMENSION=\"stature\" TYPE=\"HEIGHT\" TOP=\"A_ell\" BOTTOM=\"B_pln\" "
       "ADJUST=\"Pelvis.height\"/>\n",
       "t.par:51: error: MEASURE ADJUST 'Pelvis.height' is not PART.depth|breadth|length"},
      {"<SEAT NAME=\"x\"/>\n", "t.par:51: error: <SEAT> is not part of a parameter model"},
  };
  for (const auto& [extra, want] : cases) {
    Diagnostics d;
    EXPECT_FALSE(ReadParModel(Par(extra), d)) << want;
    EXPECT_NE(sim::testing::Lines(d).find(want), std::string::npos) << want << "\n"
                                                                    << sim::testing::Lines(d);
  }
  // The root's attributes, a missing part and a missing dimension: the root's line.
  std::string root;
  {
    std::ifstream f(Par());
    root.assign(std::istreambuf_iterator<char>(f), {});
  }
  const std::string attrs = "VERSION=\"1\" USER_FILE=\"t_usr.xml\" SEX=\"M\"";
  root.replace(root.find(attrs), attrs.size(), "VERSION=\"2\" SEX=\"X\"");
  root.erase(root.find("<PART NAME=\"Neck\""), root.find('\n', root.find("<PART NAME=\"Neck\"")) +
                                                   1 - root.find("<PART NAME=\"Neck\""));
  root.erase(root.find("<DIMENSION KEY=\"head_length\""),
             root.find('\n', root.find("<DIMENSION KEY=\"head_length\"")) + 1 -
                 root.find("<DIMENSION KEY=\"head_length\""));
  Diagnostics d;
  EXPECT_FALSE(ReadParModel(Write("r.par", root), d));
  const std::string l = sim::testing::Lines(d);
  for (const char* want :
       {"r.par:1: error: VERSION '2' is not 1", "r.par:1: error: USER_FILE is missing",
        "r.par:1: error: SEX 'X' is not M or F", "r.par:1: error: PART 'Neck' is missing",
        "r.par:1: error: DIMENSION 'head_length' (#7) is missing"}) {
    EXPECT_NE(l.find(want), std::string::npos) << want << "\n" << l;
  }
  // A root element that is not a parameter model.
  Diagnostics d2;
  EXPECT_FALSE(ReadParModel(Write("m.par", "<MADYMO/>\n"), d2));
  EXPECT_NE(sim::testing::Lines(d2).find(
                "m.par:1: error: root element is <MADYMO>, expected <MANIKIN_PARAMETER_MODEL>"),
            std::string::npos)
      << sim::testing::Lines(d2);
}

// The other rows of a target file: name, sex, age and define, each named with its line.
TEST_F(ScaleTest, TargetRowErrorsNameTheirLine) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"name\n", "r.csv:2: error: 'name' needs the model's system name"},
      {"sex,W\n", "r.csv:2: error: 'sex' needs M or F"},
      {"age,140\n", "r.csv:2: error: 'age' needs an age in years (0 .. 120)"},
      {"define,Lvl,300\n", "r.csv:2: error: a 'define' row is 'define,NAME,value,unit[,source]'"},
      {"define,Lvl,300,lbf\n",
       "r.csv:2: error: define 'Lvl': unit 'lbf' is not N, kN, N*m, kN*m, m, mm, kg or s"},
      {"define,Lvl,high,N\n", "r.csv:2: error: define 'Lvl': value 'high' is not a number"},
      {"girth,1,m\n", "r.csv:2: error: 'girth' is not one of the 35 dimension keys"},
      {"stature,tall,m\n", "r.csv:2: error: 'stature': value 'tall' is not a number"},
      {"stature,1.8,m\nstature,1.7,m\n", "r.csv:3: error: 'stature' is given twice"},
      {"stature,\"1.8,m\n", "r.csv:2: error: "},
  };
  for (const auto& [rows, want] : cases) {
    Diagnostics d;
    EXPECT_FALSE(ReadTargetFile(Write("r.csv", "dimension,value,unit\n" + rows), d)) << want;
    EXPECT_NE(sim::testing::Lines(d).find(want), std::string::npos) << want << "\n"
                                                                    << sim::testing::Lines(d);
  }
  Diagnostics d;
  EXPECT_FALSE(ReadTargetFile((dir_ / "none.csv").string(), d));
  EXPECT_NE(sim::testing::Lines(d).find("none.csv: error: cannot open the file"), std::string::npos)
      << sim::testing::Lines(d);
  Diagnostics d2;
  EXPECT_FALSE(ReadFactorFile(
      Write("h.csv", "part,depth,breadth,length,mass\nTail,1,1,1,1\nHead,1,20,1,1\n"), d2));
  EXPECT_NE(sim::testing::Lines(d2).find("h.csv:2: error: 'Tail' is not a body part"),
            std::string::npos)
      << sim::testing::Lines(d2);
  EXPECT_NE(sim::testing::Lines(d2).find(
                "h.csv:3: error: part 'Head': factor 20 is outside the plausible range 0.1 .. 10"),
            std::string::npos)
      << sim::testing::Lines(d2);
}

// A cylinder whose axes are a permutation of its body's scales exactly by the permuted
// factors; turned otherwise with different factors per direction, it is refused.
TEST_F(ScaleTest, ACylinderScalesAlongItsOwnAxesOrIsRefused) {
  const std::string quarter =
      R"(<ORIENTATION.SUCCESSIVE_ROT NAME="Quarter_ori" AXIS_1="X" R1="1.5707963267948966"/>
<SURFACE.CYLINDER NAME="B_cyl" RADIUS="0.05" LENGTH="0.3"><CRDSYS_OBJECT_1.MB BODY="B" ORIENT="Quarter_ori"/></SURFACE.CYLINDER>
)";
  WriteDeck("", quarter);
  Diagnostics diag;
  auto r = ScaleWith(Par(), Factors(1, 1, "UpperLeg,1.5,0.8,1.2,1"), diag);
  ASSERT_TRUE(r) << sim::testing::Lines(diag);
  // Surface axes x, y, z lie along body x, z, -y: radius sqrt(1.5 x 1.2), length x 0.8.
  const Node* cyl = Find(r->deck.documents[1].node, "SURFACE.CYLINDER", "B_cyl");
  ASSERT_TRUE(cyl);
  EXPECT_NEAR(std::stod(std::string(cyl->Value("RADIUS"))), 0.05 * std::sqrt(1.5 * 1.2), 1e-9);
  EXPECT_NEAR(std::stod(std::string(cyl->Value("LENGTH"))), 0.3 * 0.8, 1e-9);
  std::string turned = quarter;
  turned.replace(turned.find("1.5707963267948966"), 18, "0.4");
  WriteDeck("", turned);
  Diagnostics d2;
  EXPECT_FALSE(ScaleWith(Par(), Factors(1, 1, "UpperLeg,1.5,0.8,1.2,1"), d2));
  EXPECT_NE(
      sim::testing::Lines(d2).find("SURFACE.CYLINDER 'B_cyl' is turned against its body's axes"),
      std::string::npos)
      << sim::testing::Lines(d2);
}

TEST(ScaleRegressionTest, PredictsFromTheTableAndWarnsOutsideItsData) {
  Diagnostics d;
  auto t = RegressionTarget({"M", 1.74, 75.7, std::nullopt}, d);
  ASSERT_TRUE(t);
  EXPECT_EQ(d.warning_count(), 0);
  // regression_adult.csv, male seated height: 0.216689 + 0.393277 H + 0.0001277 W.
  EXPECT_NEAR(t->values.at("seated_height"), 0.216689 + 0.393277 * 1.74 + 0.00012770 * 75.7, 1e-9);
  EXPECT_EQ(t->origin.at("seated_height"), TargetOrigin::kRegression);
  EXPECT_GT(t->residual_sd.at("seated_height"), 0.01);
  Diagnostics d2;
  ASSERT_TRUE(RegressionTarget({"F", 1.95, 60, std::nullopt}, d2));
  EXPECT_NE(sim::testing::Lines(d2).find("outside the data the regression was fitted on"),
            std::string::npos);
  // Below 17 years: the child table (regression_child.csv, boys' seated height:
  // 0.179689 + 0.38376405 H + 0.00118071 W - 0.0022957 age), a warning, and only the
  // dimensions the child data cover.
  Diagnostics d3;
  auto c = RegressionTarget({"M", 1.1, 20, 6.0}, d3);
  ASSERT_TRUE(c);
  EXPECT_NE(sim::testing::Lines(d3).find("Child targets from a regression are less reliable"),
            std::string::npos);
  EXPECT_NEAR(c->values.at("seated_height"),
              0.179689 + 0.38376405 * 1.1 + 0.00118071 * 20 - 0.0022957 * 6, 1e-7);
  EXPECT_EQ(c->values.count("chest_depth"), 0u);
  Diagnostics d3b;
  ASSERT_TRUE(RegressionTarget({"F", 1.0, 15, 1.0}, d3b));
  EXPECT_NE(sim::testing::Lines(d3b).find("lies outside the child data"), std::string::npos)
      << sim::testing::Lines(d3b);
  Diagnostics d4;
  EXPECT_FALSE(RegressionTarget({"M", 3.0, 80, std::nullopt}, d4));
  EXPECT_FALSE(RegressionTarget({"X", 1.7, 80, std::nullopt}, d4));
}

}  // namespace
}  // namespace manikin::scale
