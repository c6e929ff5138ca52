#include "manikin/core/deck_reader.h"

#include <tinyxml2.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "manikin/core/text.h"
#include "xml_scan.h"

namespace manikin {

namespace fs = std::filesystem;

namespace {

// Returns the 1-based line of byte offset `pos`.
int LineOf(std::string_view text, size_t pos) {
  int line = 1;
  for (size_t i = 0; i < pos && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

// Checks that the bytes are UTF-8 text. Reports the first NUL byte (binary data, fatal)
// and the first invalid UTF-8 sequence. Returns false when the file must not be parsed.
bool CheckEncoding(std::string_view text, const std::string& path, Diagnostics& diag) {
  size_t i = 0;
  bool reported_utf8 = false;
  while (i < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == 0) {
      diag.Error({path, LineOf(text, i)}, "file contains binary data (a NUL byte at offset " +
                                              std::to_string(i) + "); a deck must be XML text");
      return false;
    }
    if (c < 0x80) {
      ++i;
      continue;
    }
    int n = 0;
    unsigned min = 0;
    if ((c & 0xE0) == 0xC0)
      n = 1, min = 0x80;
    else if ((c & 0xF0) == 0xE0)
      n = 2, min = 0x800;
    else if ((c & 0xF8) == 0xF0)
      n = 3, min = 0x10000;
    bool ok = n > 0;
    unsigned cp = n == 1 ? (c & 0x1F) : n == 2 ? (c & 0x0F) : (c & 0x07);
    for (int k = 1; ok && k <= n; ++k) {
      if (i + k >= text.size()) {
        ok = false;
        break;
      }
      const unsigned char cc = static_cast<unsigned char>(text[i + k]);
      if ((cc & 0xC0) != 0x80) ok = false;
      cp = (cp << 6) | (cc & 0x3F);
    }
    if (ok && (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))) ok = false;
    if (!ok) {
      if (!reported_utf8) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "0x%02X", c);
        diag.Error({path, LineOf(text, i)}, std::string("invalid UTF-8 byte ") + buf +
                                                " (decks are UTF-8; re-save the file as UTF-8)");
        reported_utf8 = true;
      }
      ++i;
      continue;
    }
    i += n + 1;
  }
  return true;
}

class Reader {
 public:
  Reader(const ReadOptions& options, Diagnostics& diag) : options_(options), diag_(diag) {}

  Deck Run(std::string_view text, const std::string& path) {
    deck_.documents.push_back(Document{path});
    chain_.push_back({path, 0});
    Parse(0, text, /*expect_include=*/false);
    chain_.pop_back();
    return std::move(deck_);
  }

 private:
  struct ChainLink {
    std::string path;
    int line;  // line of the INCLUDE in `path` that led to the next link
  };

  // Parses `text` into documents[doc] and resolves its includes.
  void Parse(int doc, std::string_view text, bool expect_include) {
    const std::string path = deck_.documents[doc].path;
    if (text.size() > options_.max_file_bytes) {
      diag_.Error({path, 0}, "file is " + std::to_string(text.size()) +
                                 " bytes, larger than the limit of " +
                                 std::to_string(options_.max_file_bytes) + " bytes");
      return;
    }
    if (!CheckEncoding(text, path, diag_)) return;

    tinyxml2::XMLDocument xml(/*processEntities=*/true, tinyxml2::PRESERVE_WHITESPACE);
    if (xml.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
      if (xml.ErrorID() == tinyxml2::XML_ELEMENT_DEPTH_EXCEEDED) {
        diag_.Error({path, xml.ErrorLineNum()}, "elements are nested more than " +
                                                    std::to_string(TINYXML2_MAX_ELEMENT_DEPTH) +
                                                    " deep; a deck is never that deep");
        return;
      }
      const XmlScanError e = ScanXmlForError(text);
      if (e.found) {
        diag_.Error({path, e.line}, "XML is not well formed: " + e.message + " (column " +
                                        std::to_string(e.column) + ")");
      } else {
        diag_.Error({path, xml.ErrorLineNum()},
                    std::string("XML is not well formed: ") + TinyxmlErrorText(xml.ErrorID()));
      }
      return;
    }
    Document& d = deck_.documents[doc];
    d.parsed = true;
    for (const tinyxml2::XMLNode* n = xml.FirstChild(); n; n = n->NextSibling()) {
      Convert(*n, deck_.documents[doc].node, path, 0);
    }

    // The root element decides what kind of file this is.
    const Node* root = deck_.documents[doc].root();
    const char* want = expect_include ? "MADYMO_INCLUDE" : "MADYMO";
    if (!root) {
      diag_.Error({path, 0}, "file holds no XML element; expected <" + std::string(want) + ">");
      return;
    }
    if (!options_.root_element.empty() && !expect_include) {
      if (root->name != options_.root_element) {
        diag_.Error({path, root->line}, "root element is <" + Quote(root->name) + ">, expected <" +
                                            std::string(options_.root_element) + ">");
      }
      return;
    }
    if (root->name != "MADYMO" && root->name != "MADYMO_INCLUDE") {
      diag_.Error({path, root->line}, "root element is <" + Quote(root->name) +
                                          ">; a deck starts with <MADYMO> and an include file "
                                          "with <MADYMO_INCLUDE>");
      return;
    }
    if (expect_include && root->name != "MADYMO_INCLUDE") {
      diag_.Error({path, root->line},
                  "an included file must have the root element <MADYMO_INCLUDE>, not <" +
                      root->name + ">" + IncludedFrom());
      return;
    }
    if (options_.resolve_includes) ResolveIncludes(doc, *deck_.documents[doc].root());
  }

  static const char* TinyxmlErrorText(tinyxml2::XMLError e) {
    return tinyxml2::XMLDocument::ErrorIDToName(e);
  }

  // Copies a tinyxml2 node (and its subtree) into our tree.
  void Convert(const tinyxml2::XMLNode& in, Node& parent, const std::string& path, int depth) {
    Node out;
    out.line = in.GetLineNum();
    if (const tinyxml2::XMLElement* e = in.ToElement()) {
      out.kind = NodeKind::kElement;
      out.name = e->Name();
      for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
        std::string value = a->Value();
        if (value.size() > options_.max_attribute_bytes) {
          diag_.Error({path, a->GetLineNum()},
                      "attribute " + std::string(a->Name()) + " is " +
                          std::to_string(value.size()) + " bytes long, over the limit of " +
                          std::to_string(options_.max_attribute_bytes) + " bytes");
          value.clear();
        }
        out.attributes.push_back({a->Name(), std::move(value), a->GetLineNum()});
      }
      for (const tinyxml2::XMLNode* c = e->FirstChild(); c; c = c->NextSibling()) {
        Convert(*c, out, path, depth + 1);
      }
    } else if (const tinyxml2::XMLText* t = in.ToText()) {
      out.kind = NodeKind::kText;
      out.text = t->Value();
      out.cdata = t->CData();
      // White space between elements carries no meaning and is re-created by the writer.
      if (!out.cdata && Trim(out.text).empty()) return;
    } else if (const tinyxml2::XMLComment* c = in.ToComment()) {
      out.kind = NodeKind::kComment;
      out.text = c->Value();
    } else if (const tinyxml2::XMLDeclaration* d = in.ToDeclaration()) {
      out.kind = NodeKind::kDeclaration;
      out.text = d->Value();
    } else if (const tinyxml2::XMLUnknown* u = in.ToUnknown()) {
      out.kind = NodeKind::kUnknown;
      out.text = u->Value();
    } else {
      return;
    }
    parent.children.push_back(std::move(out));
  }

  // Finds the file an INCLUDE names: relative to the including file, then -I directories.
  std::string Locate(const std::string& file, const std::string& including) const {
    const fs::path p(file);
    if (p.is_absolute()) return file;
    const fs::path here = fs::path(including).parent_path() / p;
    std::error_code ec;
    if (fs::exists(here, ec)) return here.lexically_normal().string();
    for (const std::string& dir : options_.include_dirs) {
      const fs::path q = fs::path(dir) / p;
      if (fs::exists(q, ec)) return q.lexically_normal().string();
    }
    return here.lexically_normal().string();
  }

  void ResolveIncludes(int doc, Node& element) {
    for (Node& child : element.children) {
      if (child.kind != NodeKind::kElement) continue;
      if (child.name == "INCLUDE") {
        Include(doc, child);
      } else if (child.name != "DISABLE" &&
                 child.name != "TYPEDEFS") {  // vendor typedefs are not read
        ResolveIncludes(doc, child);
      }
    }
  }

  void Include(int doc, Node& inc) {
    const std::string including = deck_.documents[doc].path;
    const std::string file(Trim(inc.Value("FILE")));
    if (file.empty()) return;  // the checker reports the missing FILE attribute
    const std::string path = Locate(file, including);
    chain_.back().line = inc.line;

    // A file that includes itself, directly or through others, can never be read.
    std::error_code ec;
    const fs::path canon = fs::weakly_canonical(path, ec);
    for (const ChainLink& link : chain_) {
      if (fs::weakly_canonical(link.path, ec) == canon) {
        std::string cycle;
        for (const ChainLink& l : chain_) cycle += l.path + ":" + std::to_string(l.line) + " -> ";
        diag_.Error({including, inc.line}, "include cycle: " + cycle + path);
        return;
      }
    }
    if (static_cast<int>(chain_.size()) > options_.max_include_depth) {
      diag_.Error({including, inc.line}, "includes nested more than " +
                                             std::to_string(options_.max_include_depth) + " deep" +
                                             IncludedFrom());
      return;
    }

    std::ifstream in(path, std::ios::binary);
    std::error_code dir_ec;
    if (!in || fs::is_directory(path, dir_ec)) {
      std::string looked = path;
      for (const std::string& d : options_.include_dirs)
        looked += ", " + (fs::path(d) / file).string();
      diag_.Error({including, inc.line}, "cannot open include file '" + file + "' (looked for " +
                                             looked + ")" + IncludedFrom() +
                                             "; if it is in another folder, give it with -I DIR");
      return;
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();

    const int index = static_cast<int>(deck_.documents.size());
    deck_.documents.push_back(Document{path});
    inc.include = index;
    chain_.push_back({path, 0});
    Parse(index, text, /*expect_include=*/true);
    chain_.pop_back();
  }

  // " (... included from a.xml:3)" describing how the current file was reached.
  std::string IncludedFrom() const {
    std::string s;
    for (size_t i = chain_.size() - 1; i-- > 0;) {
      s += (s.empty() ? " (" : ", ") + std::string("included from ") + chain_[i].path + ":" +
           std::to_string(chain_[i].line);
    }
    return s.empty() ? s : s + ")";
  }

  const ReadOptions& options_;
  Diagnostics& diag_;
  Deck deck_;
  std::vector<ChainLink> chain_;
};

}  // namespace

Deck ReadDeckFromText(std::string_view text, const std::string& path, const ReadOptions& options,
                      Diagnostics& diag) {
  return Reader(options, diag).Run(text, path);
}

Deck ReadDeck(const std::string& path, const ReadOptions& options, Diagnostics& diag) {
  std::error_code ec;
  std::ifstream in(path, std::ios::binary);
  if (!in || fs::is_directory(path, ec)) {
    diag.Error({path, 0}, "cannot open deck file");
    Deck deck;
    deck.documents.push_back(Document{path});
    return deck;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return ReadDeckFromText(ss.str(), path, options, diag);
}

}  // namespace manikin
