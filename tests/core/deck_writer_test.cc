#include "manikin/core/deck_writer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "manikin/core/deck_reader.h"
#include "test_util.h"

namespace manikin {
namespace {

// Read -> write -> read gives the same tree, and writing that again gives the same bytes.
void ExpectRoundTrip(const Document& doc) {
  const std::string once = WriteDocumentToString(doc);
  Diagnostics d;
  ReadOptions single_file;
  single_file.resolve_includes = false;
  const Deck again = ReadDeckFromText(once, doc.path, single_file, d);
  ASSERT_FALSE(d.HasErrors()) << testing::Lines(d)[0];
  EXPECT_TRUE(SameTree(doc.node, again.main().node)) << doc.path;
  EXPECT_EQ(WriteDocumentToString(again.main()), once) << doc.path;
}

TEST(DeckWriterTest, RoundTripKeepsEverything) {
  const std::string text = R"(<?xml version="1.0" encoding="UTF-8" standalone="no"?>
<!DOCTYPE MADYMO SYSTEM "mtd_3d.dtd">
<!-- header comment -->
<MADYMO RELEASE="R7.6">
  <CONTROL_ANALYSIS.TIME TIME_END="0.1" TIME_STEP="1e-5">
    <DEFINE VAR_NAME="a" VALUE="2*pi"/>
  </CONTROL_ANALYSIS.TIME>
  <SYSTEM.MODEL NAME="S">
    <INCLUDE FILE="does_not_matter_inc.xml"/>
    <BODY.RIGID NAME="B" MASS="#a &amp; more" INERTIA="1
        2 3 0 0 0"/>
    <FUNCTION.XY NAME="F"><TABLE TYPE="XY_PAIR"><![CDATA[
|  XI   YI |
   0.0  1.0
   1.0  2.0
]]></TABLE><COMMENT><![CDATA[a <comment> with & specials]]></COMMENT></FUNCTION.XY>
  </SYSTEM.MODEL>
</MADYMO>
)";
  Diagnostics d;
  ReadOptions single_file;
  single_file.resolve_includes = false;
  const Deck deck = ReadDeckFromText(text, "deck.xml", single_file, d);
  ASSERT_TRUE(d.empty());
  ExpectRoundTrip(deck.main());
  const std::string out = WriteDocumentToString(deck.main());
  EXPECT_NE(out.find("<!DOCTYPE MADYMO SYSTEM \"mtd_3d.dtd\">"), std::string::npos);
  EXPECT_NE(out.find("MASS=\"#a &amp; more\""), std::string::npos);
  EXPECT_NE(out.find("<![CDATA[\n|  XI   YI |\n   0.0  1.0\n   1.0  2.0\n]]>"), std::string::npos);
  EXPECT_NE(out.find("<INCLUDE\n         FILE=\"does_not_matter_inc.xml\"\n      />"),
            std::string::npos);
}

TEST(DeckWriterTest, RoundTripOfEveryModelFile) {
  int files = 0;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(testing::SourceDir() + "/models")) {
    if (entry.path().extension() != ".xml") continue;
    Diagnostics d;
    const Deck deck = ReadDeck(entry.path().string(), {}, d);
    ASSERT_FALSE(d.HasErrors()) << entry.path();
    for (const Document& doc : deck.documents) ExpectRoundTrip(doc);
    ++files;
  }
  EXPECT_GT(files, 0);
}

TEST(DeckWriterTest, EditedAttributeIsWrittenAndTheRestKept) {
  Diagnostics d;
  Deck deck = ReadDeckFromText(
      "<MADYMO>\n<!-- keep -->\n<INITIAL.JOINT_POS JOINT=\"J\" R1=\"#x\"/>\n</MADYMO>", "deck.xml",
      {}, d);
  deck.documents[0].root()->children[1].SetValue("R2", "0.5");
  const std::string out = WriteDocumentToString(deck.main());
  EXPECT_EQ(
      out,
      "<MADYMO>\n   <!-- keep -->\n   <INITIAL.JOINT_POS\n      JOINT=\"J\"\n      R1=\"#x\"\n"
      "      R2=\"0.5\"\n   />\n</MADYMO>\n");
}

TEST(DeckWriterTest, AtomicWrite) {
  testing::TempDir dir;
  const std::string path = dir.path() + "/out.xml";
  EXPECT_EQ(WriteFileAtomically(path, "abc"), "");
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "abc");
  EXPECT_NE(WriteFileAtomically(dir.path() + "/no/such/dir/out.xml", "x"), "");
  // No temporary file is left behind.
  int count = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    count += e.is_regular_file();
  EXPECT_EQ(count, 1);
}

// A file where the folder should be: said in words.
TEST(DeckWriterTest, AFileWhereTheFolderShouldBeIsNamed) {
  testing::TempDir dir;
  ASSERT_EQ(WriteFileAtomically(dir.path() + "/plain", "x"), "");
  EXPECT_EQ(
      WriteFileAtomically(dir.path() + "/plain/d.txt", "d"),
      "cannot create " + dir.path() + "/plain/d.txt: '" + dir.path() + "/plain' is not a folder");
}

// Several files as one output: when one cannot be written, none of the others changes and
// no temporary file stays.
TEST(DeckWriterTest, AtomicWriteOfSeveralFilesIsAllOrNothing) {
  testing::TempDir dir;
  const std::string a = dir.path() + "/a.xml", b = dir.path() + "/b.csv";
  ASSERT_EQ(WriteFileAtomically(a, "old a"), "");
  const std::string err =
      WriteFilesAtomically({{a, "new a"}, {b, "new b"}, {dir.path() + "/no/dir/c.txt", "c"}});
  EXPECT_EQ(err, "cannot create " + dir.path() + "/no/dir/c.txt: the folder '" + dir.path() +
                     "/no/dir' does not exist");
  auto read = [](const std::string& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  EXPECT_EQ(read(a), "old a");
  EXPECT_FALSE(std::filesystem::exists(b));
  int count = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    count += e.is_regular_file();
  EXPECT_EQ(count, 1);
  EXPECT_EQ(WriteFilesAtomically({{a, "new a"}, {b, "new b"}}), "");
  EXPECT_EQ(read(a), "new a");
  EXPECT_EQ(read(b), "new b");
}

}  // namespace
}  // namespace manikin
