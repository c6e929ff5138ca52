#include "manikin/core/deck_reader.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace manikin {
namespace {

using testing::Lines;
using testing::TempDir;

std::vector<std::string> ReadLines(const std::string& text, ReadOptions opt = {}) {
  Diagnostics d;
  ReadDeckFromText(text, "deck.xml", opt, d);
  return Lines(d);
}

TEST(DeckReaderTest, KeepsLinesCommentsAndCdata) {
  Diagnostics d;
  const Deck deck = ReadDeckFromText(
      "<?xml version=\"1.0\"?>\n<MADYMO RELEASE=\"R7.6\">\n  <!-- a comment -->\n"
      "  <BODY.RIGID\n     NAME=\"B\"\n     INERTIA=\"1\n 2 3\n 0 0 0\"/>\n"
      "  <COMMENT><![CDATA[text]]></COMMENT>\n</MADYMO>\n",
      "deck.xml", {}, d);
  ASSERT_TRUE(d.empty()) << Lines(d)[0];
  const Node* root = deck.main().root();
  ASSERT_NE(root, nullptr);
  EXPECT_EQ(root->line, 2);
  ASSERT_EQ(root->children.size(), 3u);
  EXPECT_EQ(root->children[0].kind, NodeKind::kComment);
  const Node& body = root->children[1];
  EXPECT_EQ(body.line, 4);
  EXPECT_EQ(body.FindAttribute("NAME")->line, 5);
  EXPECT_EQ(body.Value("INERTIA"), "1\n 2 3\n 0 0 0");  // attribute values may span lines
  EXPECT_EQ(root->children[2].children[0].cdata, true);
}

TEST(DeckReaderTest, MalformedXmlNamesLineAndColumn) {
  EXPECT_EQ(ReadLines("<MADYMO>\n  <BODY.RIGID NAME=\"B\">\n</MADYMO>\n"),
            std::vector<std::string>{
                "deck.xml:3: error: XML is not well formed: closing tag "
                "</MADYMO> does not match <BODY.RIGID> opened at line 2 (column 1)"});
  EXPECT_EQ(ReadLines("<MADYMO>\n  <BODY.RIGID NAME=\"B\"/>\n"),
            std::vector<std::string>{
                "deck.xml:3: error: XML is not well formed: element <MADYMO> "
                "opened at line 1 is never closed: the file looks truncated (column 1)"});
  EXPECT_EQ(ReadLines("<MADYMO>\n <A B=1/>\n</MADYMO>"),
            std::vector<std::string>{"deck.xml:2: error: XML is not well formed: the value of "
                                     "attribute B must be in quotes (column 7)"});
  EXPECT_EQ(ReadLines("<MADYMO>\n <A B=\"1\" B=\"2\"/>\n</MADYMO>"),
            std::vector<std::string>{"deck.xml:2: error: XML is not well formed: attribute B given "
                                     "twice in <A> (column 11)"});
}

TEST(DeckReaderTest, EncodingAndBinaryData) {
  EXPECT_EQ(ReadLines(std::string("<MADYMO>\n<!-- caf\xE9 -->\n</MADYMO>\n")),
            std::vector<std::string>{"deck.xml:2: error: invalid UTF-8 byte 0xE9 (decks are UTF-8; "
                                     "re-save the file as UTF-8)"});
  EXPECT_EQ(ReadLines(std::string("<MADYMO>\n\x01\x02\0\x03", 13)),
            std::vector<std::string>{"deck.xml:2: error: file contains binary data (a NUL byte at "
                                     "offset 11); a deck must be XML text"});
  // Valid multi-byte UTF-8 is fine.
  EXPECT_TRUE(ReadLines("<MADYMO DESCRIPTION=\"Lövsund §1.3 – ok\"/>").empty());
}

TEST(DeckReaderTest, DeepNestingAndHugeAttributes) {
  std::string deep;
  for (int i = 0; i < 5000; ++i) deep += "<A>";
  const std::vector<std::string> d = ReadLines("<MADYMO>" + deep);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0],
            "deck.xml:1: error: elements are nested more than 100 deep; a deck is never that deep");

  // With the default limit (4 MiB) a 5 MB attribute is refused.
  EXPECT_EQ(
      ReadLines("<MADYMO DESCRIPTION=\"" + std::string(5000000, 'x') + "\"/>"),
      std::vector<std::string>{"deck.xml:1: error: attribute DESCRIPTION is 5000000 bytes long, "
                               "over the limit of 4194304 bytes"});
  ReadOptions small;
  small.max_attribute_bytes = 100;
  EXPECT_EQ(ReadLines("<MADYMO DESCRIPTION=\"" + std::string(200, 'x') + "\"/>", small),
            std::vector<std::string>{"deck.xml:1: error: attribute DESCRIPTION is 200 bytes long, "
                                     "over the limit of 100 bytes"});
}

TEST(DeckReaderTest, WrongRoot) {
  EXPECT_EQ(
      ReadLines("<DECK/>"),
      std::vector<std::string>{"deck.xml:1: error: root element is <DECK>; a deck starts with "
                               "<MADYMO> and an include file with <MADYMO_INCLUDE>"});
}

TEST(DeckReaderTest, IncludesResolveRelativeToTheIncludingFile) {
  TempDir dir;
  dir.Write("sub/model_inc.xml",
            "<MADYMO_INCLUDE>\n<INCLUDE FILE=\"more/inner_inc.xml\"/>\n</MADYMO_INCLUDE>\n");
  dir.Write("sub/more/inner_inc.xml",
            "<MADYMO_INCLUDE>\n<BODY.RIGID NAME=\"B\"/>\n</MADYMO_INCLUDE>\n");
  const std::string main =
      dir.Write("deck.xml",
                "<MADYMO>\n<SYSTEM.MODEL NAME=\"S\">\n<INCLUDE FILE=\"sub/model_inc.xml\"/>\n"
                "</SYSTEM.MODEL>\n</MADYMO>\n");
  Diagnostics d;
  const Deck deck = ReadDeck(main, {}, d);
  EXPECT_TRUE(d.empty());
  ASSERT_EQ(deck.documents.size(), 3u);
  EXPECT_EQ(deck.documents[2].root()->children[0].Value("NAME"), "B");
}

TEST(DeckReaderTest, IncludeDirectories) {
  TempDir dir;
  dir.Write("lib/m_inc.xml", "<MADYMO_INCLUDE/>");
  const std::string main =
      dir.Write("d/deck.xml", "<MADYMO>\n<INCLUDE FILE=\"m_inc.xml\"/>\n</MADYMO>");
  Diagnostics d;
  ReadDeck(main, {}, d);
  ASSERT_EQ(d.items().size(), 1u);
  EXPECT_NE(d.items()[0].message.find("cannot open include file 'm_inc.xml'"), std::string::npos);
  Diagnostics d2;
  ReadOptions opt;
  opt.include_dirs.push_back(dir.path() + "/lib");
  ReadDeck(main, opt, d2);
  EXPECT_TRUE(d2.empty());
}

TEST(DeckReaderTest, MissingIncludeNamesTheChain) {
  TempDir dir;
  dir.Write("a_inc.xml",
            "<MADYMO_INCLUDE>\n\n<INCLUDE FILE=\"gone_inc.xml\"/>\n</MADYMO_INCLUDE>\n");
  const std::string main =
      dir.Write("deck.xml", "<MADYMO>\n<INCLUDE FILE=\"a_inc.xml\"/>\n</MADYMO>\n");
  Diagnostics d;
  ReadDeck(main, {}, d);
  ASSERT_EQ(d.items().size(), 1u);
  const Diagnostic& x = d.items()[0];
  EXPECT_EQ(x.loc.file, dir.path() + "/a_inc.xml");
  EXPECT_EQ(x.loc.line, 3);
  EXPECT_EQ(x.message, "cannot open include file 'gone_inc.xml' (looked for " + dir.path() +
                           "/gone_inc.xml) (included from " + main +
                           ":2); if it is in another folder, give it "
                           "with -I DIR");
}

TEST(DeckReaderTest, IncludeCycleIsAnError) {
  TempDir dir;
  dir.Write("a_inc.xml", "<MADYMO_INCLUDE>\n<INCLUDE FILE=\"b_inc.xml\"/>\n</MADYMO_INCLUDE>\n");
  dir.Write("b_inc.xml", "<MADYMO_INCLUDE>\n\n<INCLUDE FILE=\"a_inc.xml\"/>\n</MADYMO_INCLUDE>\n");
  const std::string main =
      dir.Write("deck.xml", "<MADYMO>\n<INCLUDE FILE=\"a_inc.xml\"/>\n</MADYMO>\n");
  Diagnostics d;
  ReadDeck(main, {}, d);
  ASSERT_EQ(d.items().size(), 1u);
  EXPECT_EQ(d.items()[0].loc.line, 3);
  EXPECT_EQ(d.items()[0].message, "include cycle: " + main + ":2 -> " + dir.path() +
                                      "/a_inc.xml:2 -> " + dir.path() + "/b_inc.xml:3 -> " +
                                      dir.path() + "/a_inc.xml");
}

TEST(DeckReaderTest, IncludedFileMustBeAnIncludeFile) {
  TempDir dir;
  dir.Write("x.xml", "<MADYMO/>");
  const std::string main =
      dir.Write("deck.xml", "<MADYMO>\n<INCLUDE FILE=\"x.xml\"/>\n</MADYMO>\n");
  Diagnostics d;
  ReadDeck(main, {}, d);
  ASSERT_EQ(d.items().size(), 1u);
  EXPECT_EQ(d.items()[0].message,
            "an included file must have the root element <MADYMO_INCLUDE>, "
            "not <MADYMO> (included from " +
                main + ":2)");
}

TEST(DeckReaderTest, MissingDeckFile) {
  Diagnostics d;
  ReadDeck("/nonexistent/deck.xml", {}, d);
  EXPECT_EQ(Lines(d),
            std::vector<std::string>{"/nonexistent/deck.xml: error: cannot open deck file"});
}

}  // namespace
}  // namespace manikin
