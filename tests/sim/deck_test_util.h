#pragma once
// Decks written inline in solver tests: read, check, index and compile one text.

#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "manikin/core/check.h"
#include "manikin/core/deck_reader.h"
#include "manikin/sim/compile.h"
#include "manikin/sim/step.h"

namespace manikin::sim::testing {

struct Compiled {
  Diagnostics diag;
  std::optional<Model> model;
};

inline Compiled CompileText(const std::string& text, const std::string& path = "deck.xml") {
  Compiled c;
  const Deck deck = ReadDeckFromText(text, path, {}, c.diag);
  CheckDeck(deck, c.diag);
  const DeckIndex index(deck, c.diag);
  // As manikin-sim does: a deck with check errors is not compiled.
  if (!c.diag.HasErrors()) c.model = CompileDeck(index, c.diag);
  if (c.diag.HasErrors()) c.model.reset();
  c.diag.SortAndUnique();
  return c;
}

inline std::string Lines(const Diagnostics& d) {
  std::string s;
  for (const Diagnostic& x : d.items()) s += FormatDiagnostic(x) + "\n";
  return s;
}

// A FUNCTION.XY through (0, 0) and (1, slope), the slope written to round-trip precision.
inline std::string LinearFunction(const std::string& name, double slope) {
  std::ostringstream o;
  o.precision(17);
  o << "<FUNCTION.XY NAME=\"" << name << "\"><TABLE TYPE=\"XY_PAIR\"><![CDATA[\n| XI YI |\n0 0\n1 "
    << slope << "\n]]></TABLE></FUNCTION.XY>\n";
  return o.str();
}

// Steps `s` to `end` and returns the evaluation there (a failing step fails the test).
inline Data Settle(const Model& m, State& s, double end) {
  Data d;
  while (s.time < end) {
    const std::string err = Step(m, s, d);
    EXPECT_EQ(err, "");
    if (!err.empty()) break;
  }
  CalcDynamics(m, s, d);
  return d;
}

// Top-level elements for gravity along -z on every system: a constant table and the
// LOAD.SYSTEM_ACC that uses it.
inline std::string GravityElements(const std::string& g = "9.81") {
  return "<FUNCTION.XY NAME=\"g\"><TABLE TYPE=\"XY_PAIR\"><![CDATA[\n| XI YI |\n0 -" + g + "\n1 -" +
         g +
         "\n]]></TABLE></FUNCTION.XY>\n<LOAD.SYSTEM_ACC NAME=\"Gravity\" SYSTEM_LIST=\"ALL\" "
         "AZ_FUNC=\"g\"/>\n";
}

// The three-body chain of the solver tests, to go inside a SYSTEM.MODEL: a free root on a
// soft point restraint, a spherical and a universal joint with Cardan and joint restraints,
// with the rotational and linear damping coefficients given.
inline std::string ChainElements(const std::string& rot_damp, const std::string& lin_damp) {
  return R"(<BODY.RIGID NAME="A" MASS="2" CENTRE_OF_GRAVITY="0 0 -0.1" INERTIA="0.02 0.02 0.01 0 0 0"/>
<BODY.RIGID NAME="B" MASS="1" CENTRE_OF_GRAVITY="0 0 -0.15" INERTIA="0.01 0.01 0.005 0 0 0"/>
<BODY.RIGID NAME="C" MASS="0.5" CENTRE_OF_GRAVITY="0 0 -0.1" INERTIA="0.004 0.004 0.002 0 0 0"/>
<JOINT.FREE NAME="Root_jnt"><CRDSYS_OBJECT_1.REF POS="0 0 1"/><CRDSYS_OBJECT_2.MB BODY="A"/></JOINT.FREE>
<JOINT.SPHE NAME="AB_jnt"><CRDSYS_OBJECT_1.MB BODY="A" POS="0 0 -0.2"/><CRDSYS_OBJECT_2.MB BODY="B"/></JOINT.SPHE>
<JOINT.UNIV NAME="BC_jnt"><CRDSYS_OBJECT_1.MB BODY="B" POS="0 0 -0.3"/><CRDSYS_OBJECT_2.MB BODY="C"/></JOINT.UNIV>
<CHARACTERISTIC.LOAD NAME="Rot" LOAD_FUNC="rot_fun" DAMP_COEF=")" +
         rot_damp + R"("/>
<CHARACTERISTIC.LOAD NAME="Lin" LOAD_FUNC="lin_fun" DAMP_COEF=")" +
         lin_damp + R"("/>
<FUNCTION.XY NAME="rot_fun"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
-3 -30
3 30
]]></TABLE></FUNCTION.XY>
<FUNCTION.XY NAME="lin_fun"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
-1 -2000
1 2000
]]></TABLE></FUNCTION.XY>
<RESTRAINT.POINT NAME="Hang_res" D1_CHAR="Lin" D2_CHAR="Lin" D3_CHAR="Lin">
  <CRDSYS_OBJECT_1.REF POS="0 0 1"/><POINT_OBJECT_2.MB BODY="A"/>
</RESTRAINT.POINT>
<RESTRAINT.CARDAN NAME="AB_res" R1_CHAR="Rot" R2_CHAR="Rot" R3_CHAR="Rot">
  <CRDSYS_OBJECT_1.MB BODY="A" POS="0 0 -0.2"/><CRDSYS_OBJECT_2.MB BODY="B"/>
</RESTRAINT.CARDAN>
<RESTRAINT.JOINT NAME="BC_res" JOINT="BC_jnt" Q1_CHAR="Rot" Q2_CHAR="Rot"/>
)";
}

}  // namespace manikin::sim::testing
