// Facet surfaces: FE_MODEL meshes supported on bodies and CONTACT.MB_FE (docs/theory/facets.md),
// tested by closed forms (the rest penetration of a box under gravity, node areas that sum to
// the mesh's area), by the energy balance, and by the compiler's errors for bad meshes.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>

#include "deck_test_util.h"
#include "manikin/core/geometry.h"
#include "manikin/core/kinematics_file.h"
#include "manikin/sim/dynamics.h"
#include "manikin/sim/forces.h"
#include "manikin/sim/run.h"
#include "manikin/sim/step.h"

namespace manikin::sim {
namespace {

using testing::CompileText;
using testing::Lines;
using testing::Settle;

// A square facet mesh of side `side` [m] in the plane z = z0 (design coordinates), n x n
// quadrilaterals, as an FE_MODEL supported on `body`, with a STRESS (or FORCE) contact
// characteristic k [Pa/m or N/m] on its null material and shell thickness `thick`.
std::string SquareMesh(const std::string& body, double side, int n, double z0, double thick) {
  std::ostringstream o;
  o.precision(17);
  o << "<FE_MODEL NAME=\"Skin_fem\">\n<COORDINATE.CARTESIAN><![CDATA[\n| ID XI YI ZI |\n";
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      o << 1 + i + j * (n + 1) << " " << -0.5 * side + side * i / n << " "
        << -0.5 * side + side * j / n << " " << z0 << "\n";
    }
  }
  o << "]]></COORDINATE.CARTESIAN>\n<ELEMENT.QUAD4><![CDATA[\n| ID PART N1 N2 N3 N4 |\n";
  std::string nodes;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = 1 + i + j * (n + 1);
      o << 1 + i + j * n << " 1 " << a << " " << a + 1 << " " << a + n + 2 << " " << a + n + 1
        << "\n";
    }
  }
  for (int k = 1; k <= (n + 1) * (n + 1); ++k) nodes += (k > 1 ? " " : "") + std::to_string(k);
  o << "]]></ELEMENT.QUAD4>\n"
    << "<PART ID=\"1\" NAME=\"Skin_prt\" MATERIAL=\"Skin_mat\" PROPERTY=\"Skin_prp\"/>\n"
    << "<MATERIAL.NULL NAME=\"Skin_mat\" CONTACT_CHAR=\"Skin_chr\"/>\n"
    << "<PROPERTY.SHELL NAME=\"Skin_prp\" THICK=\"" << thick << "\"/>\n"
    << "<SUPPORT NAME=\"Skin_sup\" BODY=\"" << body << "\" NODE_LIST=\"" << nodes << "\"/>\n"
    << "<GROUP_FE NAME=\"Skin_gfe\" PART_LIST=\"Skin_prt\"/>\n</FE_MODEL>\n";
  return o.str();
}

// A box of mass `mass` on a free joint at height z_start, its bottom a facet square of side
// 0.2 m (10 x 10 quads, 2 mm shells, 5 cm below the body origin) with a linear stress
// characteristic k [Pa/m], against `floor` (a plane or a large sphere) with contact damping.
std::string BoxDeck(double mass, double k, double z_start, const std::string& floor,
                    const std::string& model = "STRESS", const std::string& damp = "5e4") {
  std::ostringstream o;
  o.precision(17);
  o << "<MADYMO RELEASE=\"R7.6\">\n<CONTROL_ANALYSIS.TIME TIME_END=\"0.6\" TIME_STEP=\"1e-5\"/>\n"
    << "<SYSTEM.MODEL NAME=\"S\">\n"
    << "<BODY.RIGID NAME=\"Box_bod\" MASS=\"" << mass << "\" INERTIA=\"0.05 0.05 0.05 0 0 0\"/>\n"
    << "<JOINT.FREE NAME=\"Box_jnt\"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY=\"Box_bod\"/>"
       "</JOINT.FREE>\n"
    << "<INITIAL.JOINT_POS JOINT=\"Box_jnt\" D3=\"" << z_start << "\"/>\n"
    << SquareMesh("Box_bod", 0.2, 10, -0.05, 0.002) << floor
    << "<CHARACTERISTIC.CONTACT NAME=\"Skin_chr\" CONTACT_MODEL=\"" << model
    << "\" LOAD_FUNC=\"Skin_fun\"/>\n"
    << testing::LinearFunction("Skin_fun", k)
    << "<CONTACT.MB_FE NAME=\"Floor_cnt\" MASTER_SURFACE=\"Floor_srf\" "
       "SLAVE_SURFACE=\"/S/Skin_fem/Skin_gfe\" "
       "DAMP_COEF=\""
    << damp << "\"><CONTACT_FORCE.CHAR CONTACT_TYPE=\"SLAVE\"/></CONTACT.MB_FE>\n"
    << "</SYSTEM.MODEL>\n"
    << testing::GravityElements() << "</MADYMO>\n";
  return o.str();
}

const std::string kFloorPlane =
    "<SURFACE.PLANE NAME=\"Floor_srf\" POINT_1=\"-1 -1 0\" POINT_2=\"1 -1 0\" POINT_3=\"-1 1 "
    "0\"/>\n";

// Runs `m` to `end` through RunSimulation into a fresh folder of the temporary directory
// and returns its path ("" with a test failure when the run does not complete).
std::string RunInScratchDir(const Model& m, const std::string& name, double end) {
  const std::string dir = (std::filesystem::temp_directory_path() / name).string();
  std::filesystem::remove_all(dir);
  RunOptions opt;
  opt.run_dir = dir;
  opt.end_time = end;
  std::ostringstream log;
  const bool completed = RunSimulation(m, opt, log).completed;
  EXPECT_TRUE(completed) << log.str();
  return completed ? dir : std::string();
}

TEST(FacetTest, MeshCompilesWithNodeAreasSummingToItsArea) {
  const auto c = CompileText(BoxDeck(10, 1e7, 0.1, kFloorPlane));
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const Model& m = *c.model;
  ASSERT_EQ(m.fe_models.size(), 1u);
  EXPECT_EQ(m.fe_nodes.size(), 121u);
  EXPECT_EQ(m.fe_elements.size(), 100u);
  double area = 0.0;
  for (double a : m.fe_node_area) area += a;
  EXPECT_NEAR(area, 0.04, 1e-15);
  EXPECT_NEAR(m.fe_node_area[0], 0.0004 / 4, 1e-18);  // a corner: one quad's quarter
  EXPECT_NEAR(m.fe_node_area[60], 0.0004, 1e-18);     // the centre: four quarters
  ASSERT_EQ(m.fe_groups.size(), 1u);
  EXPECT_EQ(m.fe_groups[0].nodes.size(), 121u);
  ASSERT_EQ(m.fe_contact_pairs.size(), 1u);
  EXPECT_TRUE(m.fe_contact_pairs[0].stress);
  // Nodes are given in design coordinates (the joint at zero) and ride on the body: at the
  // start (D3 = 0.1) the centre node is at z = 0.1 - 0.05.
  const State s = MakeInitialState(m);
  Kinematics kin;
  ForwardKinematics(m, s, kin);
  const FeNode& n = m.fe_nodes[60];
  const SpatialTransform& X = kin.X_link_world[n.link];
  const Eigen::Vector3d x = X.r + X.E.transpose() * n.p_L;
  EXPECT_NEAR(x.z(), 0.05, 1e-15);
  EXPECT_NEAR(x.x(), 0.0, 1e-15);
}

// At rest on a plane, the stress k pen over the mesh's area A carries the weight:
// pen = m g / (k A), measured from the shells' mid-surface offset by half their thickness.
TEST(FacetTest, BoxRestsOnPlaneAtWeightOverStiffnessTimesArea) {
  const double mass = 10.0, k = 1e7, g = 9.81, A = 0.04;
  const auto c = CompileText(BoxDeck(mass, k, 0.051, kFloorPlane));
  ASSERT_TRUE(c.model) << Lines(c.diag);
  State s = MakeInitialState(*c.model);
  const Data d = Settle(*c.model, s, 0.3);
  const double want = mass * g / (k * A);  // 0.245 mm
  EXPECT_NEAR(d.loads.contact_penetration[0], want, 0.005 * want);
  EXPECT_EQ(d.loads.active_fe_nodes, 121);
  // The contact carries the weight: the force on the slave (the mesh) is m g upwards.
  EXPECT_NEAR(d.loads.contact_force[0].z(), mass * g, 0.005 * mass * g);
  // The box's origin: 5 cm above its shells' mid-surface, which is half a shell above the
  // floor less the penetration.
  EXPECT_NEAR(s.q[2], 0.05 + 0.001 - want, 0.005 * want);
}

// FORCE: the characteristic gives the force per node (not per area): 121 nodes share the
// weight, pen = m g / (121 k).
TEST(FacetTest, ForceModelLoadsEachNode) {
  const double mass = 10.0, k = 1e6, g = 9.81;
  const auto c = CompileText(BoxDeck(mass, k, 0.051, kFloorPlane, "FORCE", "200"));
  ASSERT_TRUE(c.model) << Lines(c.diag);
  State s = MakeInitialState(*c.model);
  const Data d = Settle(*c.model, s, 0.3);
  const double want = mass * g / (121 * k);
  EXPECT_NEAR(d.loads.contact_penetration[0], want, 0.005 * want);
}

// The same box on a sphere of radius 20 m (degree 2): the nodes near the top see the sphere
// as the plane, and the rest penetration is m g / (k A) within the curvature's effect
// (the edge nodes sit (0.1^2 + 0.1^2) / (2 R) = 0.5 mm higher: they carry none).
TEST(FacetTest, BoxRestsOnLargeSphere) {
  const double mass = 10.0, k = 1e7, g = 9.81;
  const std::string sphere =
      "<BODY.RIGID NAME=\"Ground_bod\" MASS=\"1\" INERTIA=\"1 1 1 0 0 0\"/>\n"
      "<JOINT.BRAC NAME=\"Ground_jnt\"><CRDSYS_OBJECT_1.REF POS=\"0 0 -20\"/>"
      "<CRDSYS_OBJECT_2.MB BODY=\"Ground_bod\"/></JOINT.BRAC>\n"
      "<SURFACE.ELLIPSOID NAME=\"Floor_srf\" SEMI_AXIS=\"20 20 20\"><CRDSYS_OBJECT_1.MB "
      "BODY=\"Ground_bod\"/></SURFACE.ELLIPSOID>\n";
  const auto c = CompileText(BoxDeck(mass, k, 0.051, sphere));
  ASSERT_TRUE(c.model) << Lines(c.diag);
  State s = MakeInitialState(*c.model);
  const Data d = Settle(*c.model, s, 0.3);
  // Equilibrium: sum over touching nodes of k (pen0 - r_i^2 / (2 R)) A_i = m g, solved for
  // the central penetration pen0 on the mesh's nodes.
  const Model& m = *c.model;
  auto weight_carried = [&](double pen0) {
    double f = 0.0;
    for (size_t i = 0; i < m.fe_nodes.size(); ++i) {
      const Eigen::Vector3d p = m.fe_nodes[i].p_L;
      const double pen = pen0 - (p.x() * p.x() + p.y() * p.y()) / (2 * 20.0);
      if (pen > 0) f += k * pen * m.fe_node_area[i];
    }
    return f;
  };
  double lo = 0.0, hi = 0.01;
  for (int i = 0; i < 100; ++i)
    (weight_carried(0.5 * (lo + hi)) < mass * g ? lo : hi) = 0.5 * (lo + hi);
  EXPECT_NEAR(d.loads.contact_penetration[0], lo, 0.005 * lo);
  EXPECT_NEAR(d.loads.contact_force[0].z(), mass * g, 0.005 * mass * g);
}

// The energy balance with facet contact and damping: the box dropped 5 cm onto the plane
// comes to rest; the work of the contact's loads equals the change of the kinetic and
// potential energy, and that change less the elastic energy left in the contact
// (k pen^2 A / 2, linear stress) is what the damping took.
TEST(FacetTest, EnergyBalanceOfADroppedBox) {
  const double mass = 10.0, k = 1e7, A = 0.04;
  const auto c = CompileText(BoxDeck(mass, k, 0.101, kFloorPlane));
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const Model& m = *c.model;
  State s = MakeInitialState(m);
  Data d;
  CalcDynamics(m, s, d);
  const Energy e0 = CalcEnergy(m, d);
  d = Settle(m, s, 0.4);
  const Energy e1 = CalcEnergy(m, d);
  const double change = (e1.kinetic + e1.potential) - (e0.kinetic + e0.potential);
  const double scale = mass * 9.81 * 0.05;  // the drop's energy, 4.9 J
  EXPECT_LT(e1.kinetic, 1e-6 * scale);      // at rest
  EXPECT_NEAR(change, s.work_elements, 2e-3 * scale);
  const double pen = d.loads.contact_penetration[0];
  EXPECT_NEAR(change + 0.5 * k * pen * pen * A, s.work_dissipated, 2e-3 * scale);
  EXPECT_LT(s.work_dissipated, -0.9 * scale);
}

// The compile-time stability check sums a group's node stiffnesses: k A against the box's
// 10 kg at 1e-5 s (limit 4 m / dt^2 = 4e11 N/m).
TEST(FacetTest, StiffFacetContactIsWarnedAbout) {
  Diagnostics diag;
  const auto ok = CompileText(BoxDeck(10, 1e7, 0.1, kFloorPlane));
  ASSERT_TRUE(ok.model);
  CheckStability(*ok.model, diag);
  EXPECT_EQ(Lines(diag), "");
  const auto stiff = CompileText(BoxDeck(10, 1e14, 0.1, kFloorPlane));
  ASSERT_TRUE(stiff.model);
  CheckStability(*stiff.model, diag);
  EXPECT_NE(Lines(diag).find("warning: contact 'Floor_cnt' with all 121 nodes of GROUP_FE "
                             "'Skin_gfe' touching 'Floor_srf': stiffness 4e+12 is beyond the "
                             "stability limit 4e+11 of the time step 1e-05 s for the reduced mass "
                             "10 kg; the run may become unstable"),
            std::string::npos)
      << Lines(diag);
}

// The box trees and the cheap lower bound only skip nodes that cannot touch: in random
// poses of the box against an ellipsoid (degree 2 and 4), the nodes that touch and the
// total force equal those of testing every node with the exact query.
TEST(FacetTest, NodeTreesSkipOnlyNodesThatCannotTouch) {
  for (const char* degree : {"2", "4"}) {
    const std::string ball =
        "<BODY.RIGID NAME=\"Ground_bod\" MASS=\"1\" INERTIA=\"1 1 1 0 0 0\"/>\n"
        "<JOINT.BRAC NAME=\"Ground_jnt\"><CRDSYS_OBJECT_1.REF POS=\"0.03 -0.02 -0.1\"/>"
        "<CRDSYS_OBJECT_2.MB BODY=\"Ground_bod\"/></JOINT.BRAC>\n"
        "<SURFACE.ELLIPSOID NAME=\"Floor_srf\" SEMI_AXIS=\"0.12 0.09 0.1\" DEGREE=\"" +
        std::string(degree) + "\"><CRDSYS_OBJECT_1.MB BODY=\"Ground_bod\"/></SURFACE.ELLIPSOID>\n";
    const auto c = CompileText(BoxDeck(10, 1e7, 0.05, ball));
    ASSERT_TRUE(c.model) << Lines(c.diag);
    const Model& m = *c.model;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int touching_poses = 0;
    for (int trial = 0; trial < 60; ++trial) {
      State s = MakeInitialState(m);
      s.q.segment<3>(0) = Eigen::Vector3d(0.05 * u(rng), 0.05 * u(rng), 0.05 + 0.006 * u(rng));
      const Eigen::Quaterniond q(
          Eigen::AngleAxisd(0.3 * u(rng), Eigen::Vector3d(u(rng), u(rng), 1).normalized()));
      s.q.segment<4>(3) << q.w(), q.x(), q.y(), q.z();
      Data d;
      CalcDynamics(m, s, d);
      // Every node with the exact query.
      const PlacedSurface ps = PlaceSurface(d.kin, m.surfaces[m.fe_contact_pairs[0].surface]);
      int want = 0;
      for (size_t i = 0; i < m.fe_nodes.size(); ++i) {
        const SpatialTransform& X = d.kin.X_link_world[m.fe_nodes[i].link];
        const Eigen::Vector3d x = X.r + X.E.transpose() * m.fe_nodes[i].p_L;
        const PointSurfaceDistance pd = CalcEllipsoidPointDistance(ps.ellipsoid, x);
        if (0.5 * m.fe_node_thickness[i] - pd.distance > 0) ++want;
      }
      EXPECT_EQ(d.loads.active_fe_nodes, want) << degree << " " << trial;
      touching_poses += want > 0;
    }
    EXPECT_GT(touching_poses, 20) << "the poses must touch for the test to mean something";
  }
}

// The kinematics file carries each FE model as a node set (its quadrilaterals as two
// triangles) and every frame the nodes' positions, which follow their body.
TEST(FacetTest, KinematicsFileHoldsTheFacetNodes) {
  Diagnostics diag;
  const std::optional<Model> m = CompileDeckFile(
      std::string(MANIKIN_SOURCE_DIR) + "/tests/data/facets/box_on_plane.xml", {}, diag);
  ASSERT_TRUE(m);
  const std::string dir = RunInScratchDir(*m, "manikin_facet_kin_test", 0.005);
  ASSERT_FALSE(dir.empty());
  const ReadResult<KinematicsFile> k = ReadKinematicsFile(dir + "/box_on_plane.kin.h5");
  ASSERT_TRUE(k.ok()) << k.error();
  ASSERT_EQ(k.value->geometry.node_sets.size(), 1u);
  const KinematicsNodeSet& ns = k.value->geometry.node_sets[0];
  EXPECT_EQ(ns.name, "/S/Skin_fem");
  EXPECT_EQ(ns.node_count, 25);
  EXPECT_EQ(ns.triangles.size(), 32u);
  ASSERT_GE(k.value->frames.size(), 2u);
  const KinematicsFrame& last = k.value->frames.back();
  ASSERT_EQ(last.p_WN.size(), 25u);
  // Node 13 (the centre) rides 5 cm below the box's origin.
  const KinematicsPose& box = last.X_WB[0];
  EXPECT_NEAR(last.p_WN[12][2], box.p[2] - 0.05, 1e-12);
  EXPECT_NEAR(last.p_WN[12][0], box.p[0], 1e-12);
  std::filesystem::remove_all(dir);
}

// OUTPUT_CONTACT of an MB_FE contact: its force on the slave side (the facet mesh) and its
// deepest penetration, at rest the weight and m g / (k A) (the box of box_on_plane.xml:
// 10 kg, 0.2 m square, 1e7 Pa/m).
TEST(FacetTest, ContactOutputOfAFacetContact) {
  std::ifstream in(std::string(MANIKIN_SOURCE_DIR) + "/tests/data/facets/box_on_plane.xml");
  std::string deck((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  deck.replace(deck.find("</SYSTEM.MODEL>"), 15,
               "<OUTPUT_CONTACT NAME=\"Floor_out\" CONTACT_LIST=\"Floor_cnt\"/>\n</SYSTEM.MODEL>\n"
               "<CONTROL_OUTPUT TIME_STEP=\"1e-4\"><TIME_HISTORY_CONTACT "
               "CONTACT_OUTPUT_LIST=\"ALL\"/></CONTROL_OUTPUT>");
  const auto c = CompileText(deck, "box_out.xml");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const std::string dir = RunInScratchDir(*c.model, "manikin_facet_output_test", 0.2);
  ASSERT_FALSE(dir.empty());
  std::ifstream csv(dir + "/box_out.cntfrc.csv");
  std::string line, last;
  while (std::getline(csv, line)) last = line;
  std::vector<double> v;
  std::stringstream row(last);
  for (std::string cell; std::getline(row, cell, ',');) v.push_back(std::stod(cell));
  ASSERT_EQ(v.size(), 6u) << last;  // time, x, y, z, resultant, penetration
  EXPECT_NEAR(v[0], 0.2, 1e-12);
  EXPECT_NEAR(v[3], 10 * 9.81, 1e-3 * 10 * 9.81);
  EXPECT_NEAR(v[5], 10 * 9.81 / (1e7 * 0.04), 1e-3 * 10 * 9.81 / (1e7 * 0.04));
  std::filesystem::remove_all(dir);
}

// What FE contacts do not do yet is said, not done silently.
TEST(FacetTest, CorrectInitialIsSaidToBeNotAppliedYet) {
  std::string deck = BoxDeck(10, 1e7, 0.1, kFloorPlane);
  deck.replace(deck.find("DAMP_COEF=\"5e4\""), 0, "INITIAL_TYPE=\"CORRECT\" ");
  const auto c = CompileText(deck);
  ASSERT_TRUE(c.model) << Lines(c.diag);
  EXPECT_NE(Lines(c.diag).find("warning: CONTACT.MB_FE 'Floor_cnt': INITIAL_TYPE=\"CORRECT\" is "
                               "not applied to FE contacts yet"),
            std::string::npos)
      << Lines(c.diag);
}

// The nearest-point query of the contact, against a dense sampling of the surface, for an
// ellipsoid and a superellipsoid, inside and outside.
TEST(FacetTest, PointDistanceMatchesSampledSurface) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double degree : {2.0, 4.0}) {
    Ellipsoid e;
    e.center = Eigen::Vector3d(0.1, -0.2, 0.3);
    e.R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    e.semi_axes = Eigen::Vector3d(0.3, 0.2, 0.12);
    e.degree = degree;
    for (int trial = 0; trial < 20; ++trial) {
      // A point near the surface: a random surface point pushed along its normal by up to
      // 2 cm either way.
      const Eigen::Vector3d dir(u(rng), u(rng), u(rng));
      const Eigen::Vector3d on = CalcEllipsoidRadialPoint(e, e.center + dir);
      const Eigen::Vector3d p = on + 0.02 * u(rng) * CalcEllipsoidNormal(e, on);
      const PointSurfaceDistance d = CalcEllipsoidPointDistance(e, p);
      ASSERT_TRUE(d.converged) << degree << " " << trial;
      // The nearest point is on the surface and its distance is the least over a dense
      // sampling (which can only be longer).
      EXPECT_NEAR(CalcEllipsoidImplicit(e, d.point), 0.0, 1e-10);
      EXPECT_NEAR(std::abs(d.distance), (p - d.point).norm(), 1e-12);
      EXPECT_EQ(d.distance < 0, CalcEllipsoidImplicit(e, p) < 0);
      double best = INFINITY;
      for (int i = 0; i <= 400; ++i) {
        for (int j = 0; j <= 200; ++j) {
          const double th = M_PI * j / 200, ph = 2 * M_PI * i / 400;
          const Eigen::Vector3d w(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph),
                                  std::cos(th));
          best = std::min(best, (CalcEllipsoidRadialPoint(e, e.center + e.R * w) - p).norm());
        }
      }
      EXPECT_LE(std::abs(d.distance), best + 1e-12);
      // The nearest point's conditions: p - x along the normal, and every nearby surface
      // point farther away.
      EXPECT_LT((p - d.point).cross(d.normal).norm(), 1e-10);
      Eigen::Vector3d t1 = d.normal.unitOrthogonal(), t2 = d.normal.cross(t1);
      const std::array<Eigen::Vector3d, 5> around = {t1, -t1, t2, -t2, t1 + t2};
      for (const Eigen::Vector3d& t : around) {
        const Eigen::Vector3d q = CalcEllipsoidRadialPoint(e, d.point + 1e-3 * t);
        EXPECT_GE((q - p).norm(), std::abs(d.distance) - 1e-14);
      }
    }
  }
}

// Bad meshes: each error names the file, line and value.
TEST(FacetTest, BadMeshesAreRefusedWithTheirLines) {
  std::string deck = BoxDeck(10, 1e7, 0.1, kFloorPlane);
  // An element naming a node the model does not have, a degenerate one, a node supported
  // twice, a node left without support.
  std::string bad = deck;
  bad.replace(bad.find("1 1 1 2 13 12\n"), 14, "1 1 1 2 13 999\n");
  bad.replace(bad.find("]]></ELEMENT.QUAD4>"), 0, "101 1 1 2 3 3\n");
  bad.replace(bad.find("<GROUP_FE"), 0,
              "<SUPPORT NAME=\"Again_sup\" BODY=\"Box_bod\" NODE_LIST=\"5\"/>\n");
  bad.replace(bad.find(" 121\"/>"), 7, "\"/>");  // node 121 without support
  const auto c = CompileText(bad);
  EXPECT_FALSE(c.model);
  const std::string lines = Lines(c.diag);
  EXPECT_NE(lines.find("deck.xml:134: error: FE_MODEL 'Skin_fem': element 1 names node 999, "
                       "which the FE model does not have"),
            std::string::npos)
      << lines;
  EXPECT_NE(lines.find("deck.xml:234: error: FE_MODEL 'Skin_fem': element 101 is degenerate"),
            std::string::npos)
      << lines;
  EXPECT_NE(
      lines.find("deck.xml:240: error: SUPPORT 'Again_sup': node 5 is already supported by SUPPORT "
                 "'Skin_sup'"),
      std::string::npos)
      << lines;
  EXPECT_NE(lines.find("deck.xml:130: error: FE_MODEL 'Skin_fem': node 121 has no SUPPORT"),
            std::string::npos)
      << lines;
}

// The other refusals of a mesh: an element in a part the model has no PART ID for, an
// element ID given twice, a SUPPORT and a GROUP_FE naming what the model does not have, a
// deformable material.
TEST(FacetTest, MoreBadMeshesAreRefusedWithTheirLines) {
  std::string bad = BoxDeck(10, 1e7, 0.1, kFloorPlane);
  bad.replace(bad.find("]]></ELEMENT.QUAD4>"), 0, "101 7 1 2 13 12\n2 1 1 2 13 12\n");
  bad.replace(bad.find("<GROUP_FE"), 0,
              "<SUPPORT NAME=\"Bad_sup\" BODY=\"Box_bod\" NODE_LIST=\"999\"/>\n"
              "<GROUP_FE NAME=\"Ids_gfe\" ELEMENT_LIST=\"1 555\"/>\n"
              "<PART ID=\"2\" NAME=\"Soft_prt\" MATERIAL=\"Soft_mat\" PROPERTY=\"Skin_prp\"/>\n"
              "<MATERIAL.ISOLIN NAME=\"Soft_mat\" DENSITY=\"1000\" YOUNGS_MODULUS=\"1e6\" "
              "POISSON_RATIO=\"0.3\"/>\n");
  const auto c = CompileText(bad);
  EXPECT_FALSE(c.model);
  EXPECT_EQ(
      Lines(c.diag),
      "deck.xml:234: error: FE_MODEL 'Skin_fem': element 101 is in part 7, which the FE model "
      "has no PART with that ID for\n"
      "deck.xml:235: error: FE_MODEL 'Skin_fem': element 2 is defined twice\n"
      "deck.xml:241: error: SUPPORT 'Bad_sup': node 999 is not a node of FE_MODEL "
      "'Skin_fem'\n"
      "deck.xml:242: error: GROUP_FE 'Ids_gfe': element 555 is not an element of FE_MODEL "
      "'Skin_fem'\n"
      "deck.xml:243: error: PART 'Soft_prt': MATERIAL.ISOLIN 'Soft_mat' is a deformable "
      "material; facet surfaces are contact shells of MATERIAL.NULL (deformable FE parts "
      "are not simulated yet)\n");
}

// The refusals of an MB_FE contact's characteristics, and the pairs it leaves out.
TEST(FacetTest, FacetContactCharacteristicsAreRefusedWithTheirLines) {
  // MASTER on a plane without CHAR.
  std::string deck = BoxDeck(10, 1e7, 0.1, kFloorPlane);
  deck.replace(deck.find("CONTACT_TYPE=\"SLAVE\""), 20, "CONTACT_TYPE=\"MASTER\"");
  EXPECT_EQ(
      Lines(CompileText(deck).diag),
      "deck.xml:248: error: CONTACT.MB_FE 'Floor_cnt': CONTACT_TYPE=\"MASTER\" needs the CHAR "
      "of SURFACE.PLANE 'Floor_srf'\n");
  // SLAVE on a group whose material has no CONTACT_CHAR.
  deck = BoxDeck(10, 1e7, 0.1, kFloorPlane);
  deck.replace(deck.find(" CONTACT_CHAR=\"Skin_chr\""), 24, "");
  EXPECT_EQ(Lines(CompileText(deck).diag),
            "deck.xml:248: error: CONTACT.MB_FE 'Floor_cnt': CONTACT_TYPE=\"SLAVE\" takes the "
            "CONTACT_CHAR of the material of GROUP_FE 'Skin_gfe', whose PART 'Skin_prt' has a "
            "material without CONTACT_CHAR\n");
  // SLAVE on a group of two parts with different CONTACT_CHARs.
  deck = BoxDeck(10, 1e7, 0.1, kFloorPlane);
  deck.replace(deck.find("1 1 1 2 13 12\n"), 14, "1 2 1 2 13 12\n");
  deck.replace(deck.find("<GROUP_FE"), 0,
               "<PART ID=\"2\" NAME=\"Other_prt\" MATERIAL=\"Other_mat\" "
               "PROPERTY=\"Skin_prp\"/>\n<MATERIAL.NULL NAME=\"Other_mat\" "
               "CONTACT_CHAR=\"Other_chr\"/>\n<CHARACTERISTIC.CONTACT NAME=\"Other_chr\" "
               "LOAD_FUNC=\"Skin_fun\"/>\n");
  deck.replace(deck.find("PART_LIST=\"Skin_prt\""), 20, "PART_LIST=\"ALL\"");
  EXPECT_EQ(Lines(CompileText(deck).diag),
            "deck.xml:251: error: CONTACT.MB_FE 'Floor_cnt': CONTACT_TYPE=\"SLAVE\" takes the "
            "CONTACT_CHAR of the material of GROUP_FE 'Skin_gfe': PART 'Other_prt' has "
            "CHARACTERISTIC.CONTACT 'Other_chr' and PART 'Skin_prt' CHARACTERISTIC.CONTACT "
            "'Skin_chr' (one group takes one)\n");
  // A cylinder among the surfaces: left out, with a warning.
  deck = BoxDeck(10, 1e7, 0.1,
                 kFloorPlane +
                     "<BODY.RIGID NAME=\"Pole_bod\" MASS=\"1\" INERTIA=\"1 1 1 0 0 0\"/>\n"
                     "<JOINT.BRAC NAME=\"Pole_jnt\"><CRDSYS_OBJECT_1.REF POS=\"2 0 0\"/>"
                     "<CRDSYS_OBJECT_2.MB BODY=\"Pole_bod\"/></JOINT.BRAC>\n"
                     "<SURFACE.CYLINDER NAME=\"Pole_cyl\" RADIUS=\"0.05\" LENGTH=\"1\">"
                     "<CRDSYS_OBJECT_1.MB BODY=\"Pole_bod\"/></SURFACE.CYLINDER>\n");
  deck.replace(deck.find("MASTER_SURFACE=\"Floor_srf\""), 26,
               "MASTER_SURFACE=\"Floor_srf Pole_cyl\"");
  const auto c = CompileText(deck);
  EXPECT_TRUE(c.model) << Lines(c.diag);
  EXPECT_EQ(Lines(c.diag),
            "deck.xml:251: warning: CONTACT.MB_FE 'Floor_cnt': 1 pair of a cylinder with FE nodes "
            "is not evaluated\n");
}

}  // namespace
}  // namespace manikin::sim
