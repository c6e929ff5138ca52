#include "manikin/core/deck_writer.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>

#include <unistd.h>

namespace manikin {

namespace {

void Escape(std::ostream& out, const std::string& s, bool attribute) {
  for (char c : s) {
    switch (c) {
      case '&':
        out << "&amp;";
        break;
      case '<':
        out << "&lt;";
        break;
      case '>':
        out << "&gt;";
        break;
      case '"':
        if (attribute) {
          out << "&quot;";
        } else {
          out << c;
        }
        break;
      default:
        out << c;
    }
  }
}

void Indent(std::ostream& out, int depth) {
  for (int i = 0; i < depth; ++i) out << "   ";
}

void WriteNode(const Node& n, std::ostream& out, int depth) {
  switch (n.kind) {
    case NodeKind::kDocument:
      for (const Node& c : n.children) WriteNode(c, out, 0);
      return;
    case NodeKind::kDeclaration:
      out << "<?" << n.text << "?>\n";
      return;
    case NodeKind::kUnknown:
      Indent(out, depth);
      out << "<!" << n.text << ">\n";
      return;
    case NodeKind::kComment:
      Indent(out, depth);
      out << "<!--" << n.text << "-->\n";
      return;
    case NodeKind::kText:
      // CDATA is written at the start of the line, exactly as read, so that tables keep
      // their layout and line numbering.
      if (n.cdata) {
        out << "<![CDATA[" << n.text << "]]>\n";
      } else {
        Indent(out, depth);
        Escape(out, n.text, false);
        out << "\n";
      }
      return;
    case NodeKind::kElement:
      break;
  }
  Indent(out, depth);
  out << "<" << n.name;
  for (const Attribute& a : n.attributes) {
    out << "\n";
    Indent(out, depth + 1);
    out << a.name << "=\"";
    Escape(out, a.value, true);
    out << "\"";
  }
  if (n.children.empty()) {
    out << (n.attributes.empty() ? "/>\n" : "\n");
    if (!n.attributes.empty()) {
      Indent(out, depth);
      out << "/>\n";
    }
    return;
  }
  if (!n.attributes.empty()) {
    out << "\n";
    Indent(out, depth + 1);
  }
  out << ">\n";
  for (const Node& c : n.children) WriteNode(c, out, depth + 1);
  Indent(out, depth);
  out << "</" << n.name << ">\n";
}

}  // namespace

void WriteDocument(const Document& doc, std::ostream& out) { WriteNode(doc.node, out, 0); }

std::string WriteDocumentToString(const Document& doc) {
  std::ostringstream ss;
  WriteDocument(doc, ss);
  return ss.str();
}

std::string WriteFileAtomically(const std::string& path, const std::string& content) {
  return WriteFilesAtomically({{path, content}});
}

namespace {

// Why a file could not be created next to `target`: a missing or wrong folder said in
// words, otherwise the system's reason.
std::string WhyCannotCreate(const std::filesystem::path& target, int error) {
  namespace fs = std::filesystem;
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  if (!fs::exists(dir, ec)) return "the folder '" + dir.string() + "' does not exist";
  if (!fs::is_directory(dir, ec)) return "'" + dir.string() + "' is not a folder";
  return std::strerror(error);
}

}  // namespace

std::string WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files) {
  namespace fs = std::filesystem;
  std::vector<fs::path> tmps;
  auto remove_tmps = [&](size_t from) {
    std::error_code ec;
    for (size_t k = from; k < tmps.size(); ++k) fs::remove(tmps[k], ec);
  };
  for (const auto& [path, content] : files) {
    fs::path tmp(path);
    tmp += ".tmp" + std::to_string(::getpid());
    tmps.push_back(tmp);
    errno = 0;
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) {
      const int error = errno;
      tmps.pop_back();
      remove_tmps(0);
      return "cannot create " + path + ": " + WhyCannotCreate(path, error);
    }
    f << content;
    f.flush();
    if (!f) {
      remove_tmps(0);
      return "cannot write " + path + ": " + std::strerror(errno);
    }
  }
  for (size_t k = 0; k < files.size(); ++k) {
    std::error_code ec;
    fs::rename(tmps[k], files[k].first, ec);
    if (ec) {
      remove_tmps(k);
      return "cannot rename " + tmps[k].string() + " to " + files[k].first + ": " + ec.message() +
             (k ? " (" + std::to_string(k) + " of the " + std::to_string(files.size()) +
                      " files were written)"
                : "");
    }
  }
  return "";
}

}  // namespace manikin
