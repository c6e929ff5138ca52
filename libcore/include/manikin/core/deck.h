#pragma once
// The Deck: what the engineer wrote, as a lossless tree (STYLE.md §1).
//
// A Deck is the main file plus every file it includes, each kept as its own Document so
// that the writer can put back exactly what was read: element order, comments, CDATA
// tables, DEFINE references (`#name` stays `#name`), INCLUDE elements. Every node carries
// the line it was read from; the file is the owning Document's path.

#include <string>
#include <string_view>
#include <vector>

#include "manikin/core/diagnostics.h"

namespace manikin {

enum class NodeKind {
  kDocument,     // the top of one file
  kElement,      // <NAME attr="..."> ... </NAME>
  kComment,      // <!-- text -->
  kText,         // character data; `cdata` tells whether it was written as <![CDATA[...]]>
  kDeclaration,  // <?xml ... ?> (text holds what is between <? and ?>)
  kUnknown,      // <!DOCTYPE ...> and the like (text holds what is between <! and >)
};

struct Attribute {
  std::string name;
  std::string value;  // as written (entities decoded), white space and line breaks kept
  int line = 0;
};

struct Node {
  NodeKind kind = NodeKind::kElement;
  std::string name;  // element name (kElement only)
  std::vector<Attribute> attributes;
  std::string text;  // comment, text, declaration or unknown content
  bool cdata = false;
  int line = 0;
  // For an INCLUDE element: index of the included Document in Deck::documents, or -1 when
  // the file could not be read.
  int include = -1;
  std::vector<Node> children;

  const Attribute* FindAttribute(std::string_view attr) const;
  Attribute* FindAttribute(std::string_view attr);
  // The attribute's value, or "" when absent.
  std::string_view Value(std::string_view attr) const;
  bool Has(std::string_view attr) const { return FindAttribute(attr) != nullptr; }
  // Sets (or adds at the end) an attribute value.
  void SetValue(std::string_view attr, std::string value);
  // The first element child (the root element for a kDocument node), or nullptr.
  const Node* FirstElement() const;
  Node* FirstElement();
  // The concatenated text and CDATA children.
  std::string Text() const;
  // The non-blank text children concatenated (a table's CDATA rows), with in `line` the
  // line of the first of them (left as it is when there is none).
  std::string ContentText(int& line) const;
};

struct Document {
  std::string path;  // as opened (relative paths stay relative, for readable diagnostics)
  Node node{NodeKind::kDocument};
  bool parsed = false;  // false when the file could not be read or is not well formed

  const Node* root() const { return node.FirstElement(); }
  Node* root() { return node.FirstElement(); }
};

struct Deck {
  // documents[0] is the main file; includes follow in the order they were first met.
  std::vector<Document> documents;

  const Document& main() const { return documents.at(0); }
  SourceLoc Loc(int document, int line) const {
    return {documents.at(static_cast<size_t>(document)).path, line};
  }
};

// Structural equality of two node trees, ignoring line numbers (the writer test's notion of
// "the same deck").
bool SameTree(const Node& a, const Node& b);

}  // namespace manikin
