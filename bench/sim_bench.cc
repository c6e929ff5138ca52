// Solver benchmarks (make bench): microseconds per step of a human-sized tree, and the
// pieces of a step. The model is generated here: 52 bodies on spherical joints (a free
// pelvis, an 8-body spine and head, two 10-body arms, two 12-body legs), a Cardan restraint
// on every spherical joint plus nine six-dof restraints on the spine (60 restraints), one
// ellipsoid per body, and contacts of every ellipsoid with the floor plus every arm
// ellipsoid with two spine ellipsoids (about a hundred candidate pairs). It lies on its back
// on the floor, pelvis and spine touching it, the arms along the torso touching the spine,
// the legs resting on it lightly, so that about twenty pairs touch.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "manikin/core/check.h"
#include "manikin/core/deck_reader.h"
#include "manikin/scale/scale.h"
#include "manikin/sim/compile.h"
#include "manikin/sim/forces.h"
#include "manikin/sim/run.h"
#include "manikin/sim/step.h"

namespace {

using namespace manikin;

// With `output`, the run writes what a pedestrian deck asks for: every joint's DOFs, every
// restraint, the constraint loads of every spine and leg joint and the motion of four
// bodies, sampled every 1e-4 s, with kinematics every 1e-3 s.
std::string HumanLikeDeck(bool output = false) {
  std::ostringstream x;
  x << "<MADYMO>\n<CONTROL_ANALYSIS.TIME TIME_END=\"0.1\" TIME_STEP=\"1e-5\"/>\n";
  if (output) {
    x << "<CONTROL_OUTPUT TIME_STEP=\"1e-4\" TIME_STEP_ANI=\"1e-3\"><TIME_HISTORY_MB "
         "BODY_OUTPUT_LIST=\"ALL\" "
         "JOINT_DOF_OUTPUT_LIST=\"ALL\" RESTRAINT_OUTPUT_LIST=\"ALL\" "
         "JOINT_CONSTRAINT_OUTPUT_LIST=\"ALL\" "
         "FILENAME=\"bench\"/></CONTROL_OUTPUT>\n";
  }
  x << "<SYSTEM.REF_SPACE NAME=\"Lab\">\n<SURFACE.PLANE NAME=\"Floor_pln\" POINT_1=\"-3 -3 0\" "
       "POINT_2=\"3 -3 0\" POINT_3=\"-3 3 0\"/>\n</SYSTEM.REF_SPACE>\n";
  x << "<SYSTEM.MODEL NAME=\"H\">\n";
  x << "<CHARACTERISTIC.LOAD NAME=\"Rot\" LOAD_FUNC=\"rot_fun\" DAMP_COEF=\"0.5\"/>\n"
       "<CHARACTERISTIC.LOAD NAME=\"Lin\" LOAD_FUNC=\"lin_fun\" DAMP_COEF=\"500\"/>\n"
       "<CHARACTERISTIC.CONTACT NAME=\"Skin\" LOAD_FUNC=\"skin_fun\" HYS_MODEL=\"1\" "
       "HYS_SLOPE=\"2e5\"/>\n"
       "<FUNCTION.XY NAME=\"rot_fun\"><TABLE TYPE=\"XY_PAIR\"><![CDATA[\n| XI YI |\n-1 -100\n0 "
       "0\n1 100\n]]></TABLE></FUNCTION.XY>\n"
       "<FUNCTION.XY NAME=\"lin_fun\"><TABLE TYPE=\"XY_PAIR\"><![CDATA[\n| XI YI |\n-0.1 -1e4\n0 "
       "0\n0.1 1e4\n]]></TABLE></FUNCTION.XY>\n"
       "<FUNCTION.XY NAME=\"skin_fun\"><TABLE TYPE=\"XY_PAIR\"><![CDATA[\n| XI YI |\n0 0\n0.01 "
       "500\n0.05 5000\n]]></TABLE></FUNCTION.XY>\n";
  int id = 0;
  std::vector<std::string> arm_ells, spine_ells, all_ells, restraints, spine_and_leg_joints;
  // A chain of n bodies hanging from `parent` at `pos`, each `len` long along -z (or +z).
  auto chain = [&](const std::string& prefix, const std::string& parent, const std::string& pos,
                   int n, double len, double radius, double dir, std::vector<std::string>* group,
                   bool six_dof) {
    std::string up = parent, at = pos;
    for (int i = 0; i < n; ++i) {
      const std::string b = prefix + std::to_string(i);
      x << "<BODY.RIGID NAME=\"" << b << "_bod\" MASS=\"1.4\" CENTRE_OF_GRAVITY=\"0 0 "
        << dir * len / 2 << "\" INERTIA=\"0.004 0.004 0.002 0 0 0\"/>\n";
      x << "<JOINT.SPHE NAME=\"" << b << "_jnt\"><CRDSYS_OBJECT_1.MB BODY=\"" << up << "\" POS=\""
        << at << "\"/><CRDSYS_OBJECT_2.MB BODY=\"" << b << "_bod\"/></JOINT.SPHE>\n";
      restraints.push_back(b + "_car");
      if (prefix != "ArmL" && prefix != "ArmR") spine_and_leg_joints.push_back(b + "_jnt");
      x << "<RESTRAINT.CARDAN NAME=\"" << b
        << "_car\" R1_CHAR=\"Rot\" R2_CHAR=\"Rot\" R3_CHAR=\"Rot\">"
        << "<CRDSYS_OBJECT_1.MB BODY=\"" << up << "\" POS=\"" << at
        << "\"/><CRDSYS_OBJECT_2.MB BODY=\"" << b << "_bod\"/></RESTRAINT.CARDAN>\n";
      if (six_dof) {
        x << "<RESTRAINT.SIX_DOF NAME=\"" << b << "_sdr\" JOINT=\"" << b << "_jnt\">";
        for (const char* d : {"D1", "D2", "D3", "R1", "R2", "R3"}) {
          x << "<COMP_SIX_DOF DOF_TYPE=\"" << d << "\" LOAD_TYPE=\"" << d << "\" CHAR=\""
            << (d[0] == 'D' ? "Lin" : "Rot") << "\"/>";
        }
        x << "</RESTRAINT.SIX_DOF>\n";
      }
      x << "<SURFACE.ELLIPSOID NAME=\"" << b << "_ell\" SEMI_AXIS=\"" << radius << " " << radius
        << " " << len * 0.55 << "\" CHAR=\"Skin\"><CRDSYS_OBJECT_1.MB BODY=\"" << b
        << "_bod\" POS=\"0 0 " << dir * len / 2 << "\"/></SURFACE.ELLIPSOID>\n";
      if (group) group->push_back(b + "_ell");
      all_ells.push_back(b + "_ell");
      up = b + "_bod";
      at = "0 0 " + std::to_string(dir * len);
      ++id;
    }
  };
  x << "<BODY.RIGID NAME=\"Pelvis_bod\" MASS=\"10\" INERTIA=\"0.1 0.08 0.1 0 0 0\"/>\n"
       "<JOINT.FREE NAME=\"Human_jnt\"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB "
       "BODY=\"Pelvis_bod\"/></JOINT.FREE>\n"
       "<INITIAL.JOINT_POS JOINT=\"Human_jnt\" D3=\"0.058\" R2=\"pi/2\"/>\n"
       "<SURFACE.ELLIPSOID NAME=\"Pelvis_ell\" SEMI_AXIS=\"0.06 0.17 0.1\" "
       "CHAR=\"Skin\"><CRDSYS_OBJECT_1.MB "
       "BODY=\"Pelvis_bod\"/></SURFACE.ELLIPSOID>\n";
  all_ells.push_back("Pelvis_ell");
  chain("Spine", "Pelvis_bod", "0 0 0.1", 8, 0.08, 0.06, +1, &spine_ells, false);
  // Nine six-dof restraints on the spine and the free pelvis joint (besides the Cardan ones).
  x << "<RESTRAINT.SIX_DOF NAME=\"Human_sdr\" JOINT=\"Human_jnt\"><COMP_SIX_DOF DOF_TYPE=\"R1\" "
       "LOAD_TYPE=\"R1\" "
       "CHAR=\"Rot\"/></RESTRAINT.SIX_DOF>\n";
  for (int i = 0; i < 8; ++i) {
    restraints.push_back("Spine" + std::to_string(i) + "_sdr");
    x << "<RESTRAINT.SIX_DOF NAME=\"Spine" << i << "_sdr\" JOINT=\"Spine" << i << "_jnt\">";
    for (const char* d : {"D1", "D2", "D3", "R1", "R2", "R3"}) {
      x << "<COMP_SIX_DOF DOF_TYPE=\"" << d << "\" LOAD_TYPE=\"" << d << "\" CHAR=\""
        << (d[0] == 'D' ? "Lin" : "Rot") << "\"/>";
    }
    x << "</RESTRAINT.SIX_DOF>\n";
  }
  chain("ArmL", "Spine6_bod", "0 0.1 0.05", 10, 0.065, 0.045, -1, &arm_ells, false);
  chain("ArmR", "Spine6_bod", "0 -0.1 0.05", 10, 0.065, 0.045, -1, &arm_ells, false);
  chain("LegL", "Pelvis_bod", "0 0.09 -0.05", 12, 0.075, 0.056, -1, nullptr, false);
  chain("LegR", "Pelvis_bod", "0 -0.09 -0.05", 12, 0.075, 0.056, -1, nullptr, false);
  if (output) {
    x << "<OUTPUT_JOINT_DOF NAME=\"Dofs\" JOINT_LIST=\"ALL\"/>\n<OUTPUT_RESTRAINT NAME=\"Res\" "
         "RESTRAINT_LIST=\"";
    for (const std::string& r : restraints) x << r << " ";
    x << "\" EXTENDED=\"ON\"/>\n";
    for (const std::string& j : spine_and_leg_joints) {
      for (const char* sig : {"FORCE", "TORQUE"}) {
        x << "<OUTPUT_JOINT_CONSTRAINT NAME=\"" << j << "_" << sig << "\" JOINT=\"" << j
          << "\" SIGNAL_TYPE=\"" << sig << "\"/>\n";
      }
    }
    for (const char* b : {"Pelvis_bod", "Spine7_bod", "LegL6_bod", "LegR6_bod"}) {
      for (const char* sig : {"LIN_ACC", "LIN_VEL", "LIN_DISP"}) {
        x << "<OUTPUT_BODY NAME=\"" << b << "_" << sig << "\" SIGNAL_TYPE=\"" << sig
          << "\"><CRDSYS_OBJECT_1.MB BODY=\"" << b << "\"/></OUTPUT_BODY>\n";
      }
    }
  }
  x << "</SYSTEM.MODEL>\n";
  auto list = [](const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& e : v) s += (s.empty() ? "" : " ") + ("/H/" + e);
    return s;
  };
  x << "<CONTACT.MB_MB NAME=\"Body_Floor\" MASTER_SURFACE=\"" << list(all_ells)
    << "\" SLAVE_SURFACE=\"/Lab/Floor_pln\" DAMP_COEF=\"200\" "
       "FRIC_COEF=\"0.5\"><CONTACT_FORCE.CHAR "
       "CONTACT_TYPE=\"MASTER\"/></CONTACT.MB_MB>\n";
  std::vector<std::string> upper(spine_ells.begin() + 2, spine_ells.begin() + 4);
  x << "<CONTACT.MB_MB NAME=\"Arms_Torso\" MASTER_SURFACE=\"" << list(upper)
    << "\" SLAVE_SURFACE=\"" << list(arm_ells)
    << "\" DAMP_COEF=\"50\"><CONTACT_FORCE.CHAR CONTACT_TYPE=\"MASTER\"/></CONTACT.MB_MB>\n";
  x << "<FUNCTION.XY NAME=\"g\"><TABLE TYPE=\"XY_PAIR\"><![CDATA[\n| XI YI |\n0 -9.81\n1 "
       "-9.81\n]]></TABLE></FUNCTION.XY>\n"
       "<LOAD.SYSTEM_ACC NAME=\"Gravity\" SYSTEM_LIST=\"ALL\" AZ_FUNC=\"g\"/>\n</MADYMO>\n";
  return x.str();
}

sim::Model CompileHumanLike(bool output) {
  Diagnostics diag;
  const Deck deck = ReadDeckFromText(HumanLikeDeck(output), "bench.xml", {}, diag);
  CheckDeck(deck, diag);
  const DeckIndex index(deck, diag);
  std::optional<sim::Model> m = sim::CompileDeck(index, diag);
  if (!m || diag.HasErrors()) {
    for (const Diagnostic& d : diag.items()) fprintf(stderr, "%s\n", FormatDiagnostic(d).c_str());
    std::abort();
  }
  return std::move(*m);
}

const sim::Model& HumanLike() {
  static const sim::Model model = CompileHumanLike(false);
  return model;
}

// One full step (EULER) after 2000 steps of settling, so the contacts are warm. The same
// 1000-step window (10 ms of motion) is timed over and over, so that the figure does not
// depend on how long the benchmark runs.
void BM_StepHumanLikeTree(benchmark::State& st) {
  const sim::Model& m = HumanLike();
  sim::State s = sim::MakeInitialState(m);
  sim::Data d;
  for (int i = 0; i < 2000; ++i) sim::Step(m, s, d);
  const sim::State s0 = s;
  const sim::Data d0 = d;
  long active = 0, n = 0;
  for (auto _ : st) {
    sim::Step(m, s, d);
    active += d.loads.active_pairs;
    if (++n % 1000 == 0) {
      st.PauseTiming();
      s = s0;
      d = d0;
      st.ResumeTiming();
    }
  }
  st.counters["bodies"] = m.nbody();
  st.counters["restraints"] = static_cast<double>(m.restraints.size());
  st.counters["pairs"] = static_cast<double>(m.contact_pairs.size());
  st.counters["active_pairs"] = n ? static_cast<double>(active) / n : 0.0;
}
BENCHMARK(BM_StepHumanLikeTree)->Unit(benchmark::kMicrosecond);

// The pieces: kinematics, restraint loads, contact loads, articulated-body algorithm.
void BM_StepPieces(benchmark::State& st) {
  const sim::Model& m = HumanLike();
  sim::State s = sim::MakeInitialState(m);
  sim::Data d;
  for (int i = 0; i < 2000; ++i) sim::Step(m, s, d);
  const int piece = static_cast<int>(st.range(0));
  for (auto _ : st) {
    switch (piece) {
      case 0:
        sim::ForwardKinematics(m, s, d.kin);
        break;
      case 1:
        d.loads.f_ext.assign(m.nlink(), Vector6d::Zero());
        d.loads.tau.setZero(m.nv);
        d.loads.hysteresis = s.hysteresis;
        sim::CalcRestraintLoads(m, s, d.kin, d.loads);
        break;
      case 2:
        d.loads.f_ext.assign(m.nlink(), Vector6d::Zero());
        sim::CalcContactLoads(m, s, d.kin, d.loads, d.contact_cache);
        break;
      case 3:
        // As the step runs it: the workspace, accelerations and joint wrenches of Data.
        sim::ForwardDynamics(m, s, d.kin, d.loads.tau, d.f_total, d.aba, d.qdd, &d.a_link,
                             &d.f_joint);
        benchmark::DoNotOptimize(d.qdd.data());
        break;
    }
  }
  static const char* kNames[4] = {"kinematics", "restraints", "contacts", "ABA"};
  st.SetLabel(kNames[piece]);
}
BENCHMARK(BM_StepPieces)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

// A whole run of 20 ms (2000 steps) through RunSimulation with the outputs of a pedestrian
// deck on: the cost of recording (time histories, JNTPOS, kinematics file) on top of the
// steps. Reported per step.
void BM_RunHumanLikeWithOutput(benchmark::State& st) {
  static const sim::Model m = CompileHumanLike(true);
  const std::string dir = std::filesystem::temp_directory_path() / "manikin_bench_run";
  sim::RunOptions opt;
  opt.run_dir = dir;
  opt.end_time = 0.02;
  long steps = 0;
  double us_per_step = 0.0;
  size_t channels = 0;
  for (const sim::OutputFileSpec& f : m.output_files) channels += f.channels.size();
  for (auto _ : st) {
    std::ostringstream log;
    const sim::RunSummary sum = sim::RunSimulation(m, opt, log);
    if (!sum.completed) st.SkipWithError(sum.stop_reason.c_str());
    steps += sum.steps;
    us_per_step += sum.us_per_step;  // the run loop's own wall time per step
  }
  std::filesystem::remove_all(dir);
  const double n = static_cast<double>(std::max<benchmark::IterationCount>(st.iterations(), 1));
  st.counters["us_per_step"] = us_per_step / n;
  st.counters["steps"] = static_cast<double>(steps) / n;
  st.counters["channels"] = static_cast<double>(channels);
}
BENCHMARK(BM_RunHumanLikeWithOutput)->Unit(benchmark::kMillisecond)->Iterations(5);

// Issue 4's figure: the full example e_ped50el (car into the standing pedestrian), 200 ms at
// 1e-5 s with every output the deck asks for, through RunSimulation as manikin-sim runs it.
// Goal: <= 1.0 s wall on one core (issue 4), <= 0.5 s (issue 15). Reported as wall time and per
// step.
void BM_RunPedestrianExample(benchmark::State& st) {
  Diagnostics diag;
  static const std::optional<sim::Model> m =
      sim::CompileDeckFile(std::string(MANIKIN_SOURCE_DIR) + "/models/e_ped50el.xml", {}, diag);
  if (!m) {
    st.SkipWithError("models/e_ped50el.xml does not compile");
    return;
  }
  const std::string dir = std::filesystem::temp_directory_path() / "manikin_bench_ped";
  sim::RunOptions opt;
  opt.run_dir = dir;
  long steps = 0;
  double us_per_step = 0.0, wall = 0.0;
  for (auto _ : st) {
    std::ostringstream log;
    const sim::RunSummary sum = sim::RunSimulation(*m, opt, log);
    if (!sum.completed) st.SkipWithError(sum.stop_reason.c_str());
    steps += sum.steps;
    us_per_step += sum.us_per_step;
    wall += sum.wall_seconds;
  }
  std::filesystem::remove_all(dir);
  const double n = static_cast<double>(std::max<benchmark::IterationCount>(st.iterations(), 1));
  st.counters["wall_s"] = wall / n;
  st.counters["us_per_step"] = us_per_step / n;
  st.counters["steps"] = static_cast<double>(steps) / n;
}
BENCHMARK(BM_RunPedestrianExample)->Unit(benchmark::kMillisecond)->Iterations(3);

// Issue 15: what INT_MTH="RUNGE_KUTTA" costs against EULER on e_ped50el, as Euler steps per
// step (goal <= 4.2: four evaluations of the dynamics, and little around them). Each
// iteration runs the first 20 ms with one method and then with the other (interleaved, so
// that the machine's drift reaches both alike), through RunSimulation with every output.
void BM_RungeKuttaCost(benchmark::State& st) {
  Diagnostics diag;
  static const std::optional<sim::Model> euler =
      sim::CompileDeckFile(std::string(MANIKIN_SOURCE_DIR) + "/models/e_ped50el.xml", {}, diag);
  if (!euler) {
    st.SkipWithError("models/e_ped50el.xml does not compile");
    return;
  }
  sim::Model rk4 = *euler;
  rk4.runge_kutta = true;
  const std::string dir = std::filesystem::temp_directory_path() / "manikin_bench_rk4";
  sim::RunOptions opt;
  opt.run_dir = dir;
  opt.end_time = 0.02;
  double us[2] = {0.0, 0.0};
  for (auto _ : st) {
    for (int k = 0; k < 2; ++k) {
      std::ostringstream log;
      const sim::RunSummary sum = sim::RunSimulation(k == 0 ? *euler : rk4, opt, log);
      if (!sum.completed) st.SkipWithError(sum.stop_reason.c_str());
      us[k] += sum.us_per_step;
    }
  }
  std::filesystem::remove_all(dir);
  const double n = static_cast<double>(std::max<benchmark::IterationCount>(st.iterations(), 1));
  st.counters["euler_us_per_step"] = us[0] / n;
  st.counters["rk4_us_per_step"] = us[1] / n;
  st.counters["rk4_in_euler_steps"] = us[1] / us[0];
}
BENCHMARK(BM_RungeKuttaCost)->Unit(benchmark::kMillisecond)->Iterations(3);

// Issue 16: CONTACT.MB_FE of a 5,041-node skin (a 1.4 m square sheet, 2 cm spacing, 2 mm
// shells, in ten strips each supported on its own fixed body) against ten ellipsoids
// resting 1 mm into it and two planes (the floor 1 mm below its shells, a wall beside it):
// the cost of the facet contact's loads in one evaluation, and the nodes touching.
std::string FacetSheetDeck() {
  const int n = 70;  // quads per side
  const double side = 1.4, h = side / n;
  std::ostringstream x;
  x.precision(10);
  x << "<MADYMO>\n<CONTROL_ANALYSIS.TIME TIME_END=\"0.01\" TIME_STEP=\"1e-5\"/>\n"
    << "<SYSTEM.MODEL NAME=\"S\">\n";
  for (int b = 0; b < 10; ++b) {
    x << "<BODY.RIGID NAME=\"Strip" << b << "\" MASS=\"1\" INERTIA=\"0.1 0.1 0.1 0 0 0\"/>\n"
      << "<JOINT.BRAC NAME=\"Strip" << b << "_jnt\"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB "
      << "BODY=\"Strip" << b << "\"/></JOINT.BRAC>\n";
    x << "<BODY.RIGID NAME=\"Ball" << b << "\" MASS=\"2\" INERTIA=\"0.01 0.01 0.01 0 0 0\"/>\n"
      << "<JOINT.FREE NAME=\"Ball" << b << "_jnt\"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB "
      << "BODY=\"Ball" << b << "\"/></JOINT.FREE>\n"
      << "<INITIAL.JOINT_POS JOINT=\"Ball" << b << "_jnt\" D1=\"" << -0.55 + 0.12 * b << "\" D2=\""
      << (b % 2 ? 0.3 : -0.3) << "\" D3=\"0.1\"/>\n"
      << "<SURFACE.ELLIPSOID NAME=\"Ball" << b << "_ell\" SEMI_AXIS=\"0.1 0.08 0.101\" "
      << "CHAR=\"Skin_chr\"><CRDSYS_OBJECT_1.MB BODY=\"Ball" << b << "\"/></SURFACE.ELLIPSOID>\n";
  }
  x << "<FE_MODEL NAME=\"Skin_fem\">\n<COORDINATE.CARTESIAN><![CDATA[\n| ID XI YI ZI |\n";
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      x << 1 + i + j * (n + 1) << " " << -0.5 * side + h * i << " " << -0.5 * side + h * j
        << " 0\n";
  x << "]]></COORDINATE.CARTESIAN>\n<ELEMENT.QUAD4><![CDATA[\n| ID PART N1 N2 N3 N4 |\n";
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = 1 + i + j * (n + 1);
      x << 1 + i + j * n << " 1 " << a << " " << a + 1 << " " << a + n + 2 << " " << a + n + 1
        << "\n";
    }
  }
  x << "]]></ELEMENT.QUAD4>\n<PART ID=\"1\" NAME=\"Skin_prt\" MATERIAL=\"Skin_mat\" "
    << "PROPERTY=\"Skin_prp\"/>\n<MATERIAL.NULL NAME=\"Skin_mat\" CONTACT_CHAR=\"Skin_chr\"/>\n"
    << "<PROPERTY.SHELL NAME=\"Skin_prp\" THICK=\"0.002\"/>\n";
  for (int b = 0; b < 10; ++b) {  // strips of 7 or 8 node rows
    x << "<SUPPORT NAME=\"Strip" << b << "_sup\" BODY=\"/S/Strip" << b << "\" NODE_LIST=\"";
    for (int j = b * (n + 1) / 10; j < (b + 1) * (n + 1) / 10; ++j)
      for (int i = 0; i <= n; ++i) x << 1 + i + j * (n + 1) << " ";
    x << "\"/>\n";
  }
  x << "<GROUP_FE NAME=\"Skin_gfe\" PART_LIST=\"Skin_prt\"/>\n</FE_MODEL>\n"
    << "<SURFACE.PLANE NAME=\"Floor_pln\" POINT_1=\"-1 -1 -0.002\" POINT_2=\"1 -1 -0.002\" "
    << "POINT_3=\"-1 1 -0.002\" CHAR=\"Skin_chr\"/>\n"
    << "<SURFACE.PLANE NAME=\"Wall_pln\" POINT_1=\"0.8 -1 0\" POINT_2=\"0.8 -1 1\" "
    << "POINT_3=\"0.8 1 0\" CHAR=\"Skin_chr\"/>\n"
    << "<CHARACTERISTIC.CONTACT NAME=\"Skin_chr\" CONTACT_MODEL=\"STRESS\" "
       "LOAD_FUNC=\"Skin_fun\"/>\n"
    << "<FUNCTION.XY NAME=\"Skin_fun\"><TABLE TYPE=\"XY_PAIR\"><![CDATA[\n| XI YI |\n0 0\n1 1e7\n"
    << "]]></TABLE></FUNCTION.XY>\n<CONTACT.MB_FE NAME=\"Skin_cnt\" MASTER_SURFACE=\"";
  for (int b = 0; b < 10; ++b) x << "Ball" << b << "_ell ";
  x << "Floor_pln Wall_pln\" SLAVE_SURFACE=\"/S/Skin_fem/Skin_gfe\"><CONTACT_FORCE.CHAR "
    << "CONTACT_TYPE=\"MASTER\"/></CONTACT.MB_FE>\n</SYSTEM.MODEL>\n</MADYMO>\n";
  return x.str();
}

void BM_FacetContactLoads(benchmark::State& st) {
  Diagnostics diag;
  const Deck deck = ReadDeckFromText(FacetSheetDeck(), "facets.xml", {}, diag);
  CheckDeck(deck, diag);
  const DeckIndex index(deck, diag);
  const std::optional<sim::Model> m =
      diag.HasErrors() ? std::nullopt : sim::CompileDeck(index, diag);
  if (!m) {
    st.SkipWithError("the facet deck does not compile");
    return;
  }
  const sim::State s = sim::MakeInitialState(*m);
  sim::Data d;
  sim::CalcDynamics(*m, s, d);
  for (auto _ : st) {
    d.loads.f_ext.assign(m->nlink(), Vector6d::Zero());
    d.loads.contact_force.assign(m->contacts.size(), Eigen::Vector3d::Zero());
    d.loads.active_fe_nodes = 0;
    sim::CalcFeContactLoads(*m, s, d.kin, d.loads);
    benchmark::DoNotOptimize(d.loads.f_ext.data());
  }
  st.counters["nodes"] = static_cast<double>(m->fe_nodes.size());
  st.counters["pairs"] = static_cast<double>(m->fe_contact_pairs.size());
  st.counters["touching"] = d.loads.active_fe_nodes;
}
BENCHMARK(BM_FacetContactLoads)->Unit(benchmark::kMicrosecond);

// Issue 7: manikin-scale's work for one family member (the small female of Table 5.1):
// read the .par and the target, scale every number of the pedestrian, place it on the
// ground, measure it, and fit the four measured dimensions (5 secant steps, each a full
// scaling, compilation and measurement). /0 without the fit: one scaling.
void BM_ScalePedestrian(benchmark::State& st) {
  const std::string src = MANIKIN_SOURCE_DIR;
  for (auto _ : st) {
    Diagnostics diag;
    const auto par = scale::ReadParModel(src + "/models/h_ped50el.par", diag);
    auto target = scale::ReadTargetFile(src + "/models/pedestrian_family/h_ped05el.csv", diag);
    if (!par || !target || !scale::FillTarget(*par, *target, diag)) {
      st.SkipWithError("the .par or the target does not read");
      return;
    }
    scale::ScaleOptions opt;
    opt.fit = st.range(0) != 0;
    const auto r = scale::ScaleModel(*par, *target, opt, diag);
    if (!r) st.SkipWithError("scaling failed");
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_ScalePedestrian)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
