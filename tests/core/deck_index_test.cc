#include "manikin/core/deck_index.h"

#include <gtest/gtest.h>

#include "manikin/core/deck_reader.h"
#include "test_util.h"

namespace manikin {
namespace {

// An index over an inline deck, with helpers to resolve a reference written on the first
// element of a given tag.
class IndexFixture {
 public:
  explicit IndexFixture(const std::string& text)
      : deck_(ReadDeckFromText(text, "deck.xml", {}, diag_)), index_(deck_, diag_) {}
  ElementIndex First(std::string_view tag, int k = 0) const {
    return index_.ElementsNamed(tag).at(k);
  }
  std::string Resolve(ElementIndex from, std::string_view ref, uint32_t cls) const {
    const auto r = index_.Resolve(from, ref, cls);
    return r.error.empty() ? index_.Path(r.element) : "error: " + r.error;
  }
  const DeckIndex& index() const { return index_; }
  Diagnostics& diag() { return diag_; }

 private:
  Diagnostics diag_;
  Deck deck_;
  DeckIndex index_;
};

const char* kTwoSystems = R"(<MADYMO>
<FUNCTION.XY ID="7" NAME="Top_fun"/>
<SYSTEM.MODEL ID="1" NAME="Car">
  <BODY.RIGID ID="1" NAME="Car_bod"/>
  <FE_MODEL ID="1" NAME="Car_FE"><GROUP_FE ID="3" NAME="Car_grp"/></FE_MODEL>
  <CRDSYS_OBJECT.MB ID="1" NAME="Seat" BODY="Car_bod"/>
</SYSTEM.MODEL>
<SYSTEM.MODEL ID="2" NAME="Ped">
  <BODY.RIGID ID="1" NAME="Head_bod"/>
  <BODY.RIGID ID="2" NAME="Neck_bod"/>
  <SURFACE.ELLIPSOID ID="1" NAME="Head_ell"><CRDSYS_OBJECT_1.MB BODY="Head_bod"/></SURFACE.ELLIPSOID>
  <CHARACTERISTIC.LOAD ID="4" NAME="Neck_char"><FUNC_USAGE.2D FUNC="../Neck_fun"/></CHARACTERISTIC.LOAD>
  <FUNCTION.XY ID="5" NAME="Neck_fun"/>
</SYSTEM.MODEL>
</MADYMO>
)";

TEST(DeckIndexTest, PlainNamesSearchOutward) {
  IndexFixture f(kTwoSystems);
  const ElementIndex crd = f.First("CRDSYS_OBJECT_1.MB");
  EXPECT_EQ(f.Resolve(crd, "Head_bod", kRefBody), "/Ped/Head_bod");
  EXPECT_EQ(f.Resolve(crd, "Top_fun", kRefFunction), "/Top_fun");
  // Not into another system.
  EXPECT_EQ(
      f.Resolve(crd, "Car_bod", kRefBody),
      "error: unknown body 'Car_bod'; a plain name is looked up only in its own container and the "
      "ones around "
      "it: there is BODY.RIGID 'Car_bod' in SYSTEM.MODEL 'Car' (deck.xml:4): write '/Car/Car_bod'");
}

TEST(DeckIndexTest, Paths) {
  IndexFixture f(kTwoSystems);
  const ElementIndex crd = f.First("CRDSYS_OBJECT_1.MB");
  EXPECT_EQ(f.Resolve(crd, "/Car/Car_bod", kRefBody), "/Car/Car_bod");
  EXPECT_EQ(f.Resolve(crd, "../../Car/Car_bod", kRefBody), "/Car/Car_bod");
  EXPECT_EQ(f.Resolve(crd, "../Head_bod", kRefBody), "/Ped/Head_bod");
  EXPECT_EQ(f.Resolve(crd, "/Car/Car_FE/Car_grp", kRefGroupFe), "/Car/Car_FE/Car_grp");
  EXPECT_EQ(f.Resolve(f.First("FUNC_USAGE.2D"), "../Neck_fun", kRefFunction), "/Ped/Neck_fun");
  // A path does not search outward.
  EXPECT_EQ(f.Resolve(crd, "../Top_fun", kRefFunction), "error: unknown function '../Top_fun'");
  EXPECT_EQ(f.Resolve(crd, "../../../x", kRefBody),
            "error: reference '../../../x' goes above the top of the deck with '..'");
  EXPECT_EQ(f.Resolve(crd, "/Cars/Car_bod", kRefBody),
            "error: reference '/Cars/Car_bod': there is no 'Cars' in / (did you mean 'Car'?)");
}

TEST(DeckIndexTest, NumericIds) {
  IndexFixture f(kTwoSystems);
  const ElementIndex crd = f.First("CRDSYS_OBJECT_1.MB");
  EXPECT_EQ(f.Resolve(crd, "2", kRefBody), "/Ped/Neck_bod");
  EXPECT_EQ(f.Resolve(crd, "4", kRefCharLoad), "/Ped/Neck_char");
  EXPECT_EQ(f.Resolve(crd, "7", kRefFunction), "/Top_fun");  // outward to the deck top
  EXPECT_EQ(f.Resolve(crd, "9", kRefBody), "error: no body with ID 9 in this system");
}

TEST(DeckIndexTest, WronglyTypedAndSuggestions) {
  IndexFixture f(kTwoSystems);
  const ElementIndex crd = f.First("CRDSYS_OBJECT_1.MB");
  EXPECT_EQ(
      f.Resolve(crd, "Head_ell", kRefBody),
      "error: 'Head_ell' is SURFACE.ELLIPSOID 'Head_ell' (deck.xml:11), but a body is needed here");
  EXPECT_EQ(f.Resolve(crd, "Head_bd", kRefBody),
            "error: unknown body 'Head_bd' (did you mean 'Head_bod'?)");
  EXPECT_EQ(f.Resolve(crd, "Head_ell", kRefSurface | kRefGroupMb), "/Ped/Head_ell");
}

TEST(DeckIndexTest, DuplicatesAreReported) {
  IndexFixture f(R"(<MADYMO>
<SYSTEM.MODEL ID="1" NAME="S">
  <BODY.RIGID ID="1" NAME="A"/>
  <BODY.RIGID ID="1" NAME="A"/>
  <JOINT.FREE ID="1" NAME="A"/>
</SYSTEM.MODEL>
</MADYMO>
)");
  EXPECT_EQ(
      testing::Lines(f.diag()),
      (std::vector<std::string>{
          "deck.xml:4: error: duplicate NAME 'A': BODY.RIGID 'A' at deck.xml:3 has the same name "
          "in this container",
          "deck.xml:4: error: duplicate ID 1: BODY.RIGID 'A' at deck.xml:3 has the same ID in "
          "this system"}));
  // Same name, different family: the reference class decides.
  EXPECT_EQ(f.Resolve(f.First("BODY.RIGID"), "A", kRefJoint), "/S/A");
}

TEST(DeckIndexTest, DefinesAreScopedBySystem) {
  IndexFixture f(R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="1" TIME_STEP="1e-5">
  <DEFINE VAR_NAME="g" VALUE="9.81"/>
  <DEFINE VAR_NAME="v" VALUE="1 2 #g"/>
</CONTROL_ANALYSIS.TIME>
<SYSTEM.MODEL NAME="A">
  <GROUP_DEFINE NAME="G"><DEFINE VAR_NAME="g" VALUE="1.62"/></GROUP_DEFINE>
  <DEFINE VAR_NAME="loop" VALUE="#loop2+1"/>
  <DEFINE VAR_NAME="loop2" VALUE="#loop"/>
  <DEFINE VAR_NAME="word" VALUE="Head_bod"/>
  <BODY.RIGID NAME="a"/>
</SYSTEM.MODEL>
<SYSTEM.MODEL NAME="B"><BODY.RIGID NAME="b"/></SYSTEM.MODEL>
</MADYMO>
)");
  const ElementIndex a = f.First("BODY.RIGID", 0), b = f.First("BODY.RIGID", 1);
  EXPECT_EQ(f.index().EvaluateScalar(a, "#g").values, std::vector<double>{1.62});  // shadowed
  EXPECT_EQ(f.index().EvaluateScalar(b, "#g").values, std::vector<double>{9.81});
  EXPECT_EQ(f.index().EvaluateList(b, "#v").values, (std::vector<double>{1, 2, 9.81}));
  const EvalResult loop = f.index().EvaluateScalar(a, "#loop");
  EXPECT_FALSE(loop.ok);
  EXPECT_NE(loop.error.find("refers back to itself"), std::string::npos) << loop.error;
  EXPECT_EQ(f.index().SubstituteText(a, "#word", nullptr), "Head_bod");
  std::string err;
  f.index().SubstituteText(b, "#word", &err);
  EXPECT_EQ(err, "unknown variable '#word' (no DEFINE named 'word' is visible here)");
  EXPECT_TRUE(f.diag().empty());
}

TEST(DeckIndexTest, IncludesAreTransparentAndDisableHides) {
  testing::TempDir dir;
  dir.Write("m_inc.xml", "<MADYMO_INCLUDE>\n<BODY.RIGID NAME=\"Inc_bod\"/>\n</MADYMO_INCLUDE>\n");
  const std::string main = dir.Write("deck.xml", R"(<MADYMO>
<SYSTEM.MODEL NAME="S">
  <INCLUDE FILE="m_inc.xml"/>
  <DISABLE><BODY.RIGID NAME="Off_bod"/></DISABLE>
  <BODY.RIGID NAME="On_bod"/>
</SYSTEM.MODEL>
</MADYMO>
)");
  Diagnostics d;
  const Deck deck = ReadDeck(main, {}, d);
  const DeckIndex ix(deck, d);
  const ElementIndex on = ix.ElementsNamed("BODY.RIGID").at(1);
  EXPECT_EQ(ix.Path(ix.Resolve(on, "Inc_bod", kRefBody).element), "/S/Inc_bod");
  EXPECT_EQ(ix.Loc(ix.Resolve(on, "Inc_bod", kRefBody).element).file, dir.path() + "/m_inc.xml");
  EXPECT_EQ(ix.Resolve(on, "Off_bod", kRefBody).error,
            "unknown body 'Off_bod' (did you mean 'On_bod'?)");
}

}  // namespace
}  // namespace manikin
