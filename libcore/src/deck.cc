#include "manikin/core/deck.h"

#include "manikin/core/text.h"

namespace manikin {

const Attribute* Node::FindAttribute(std::string_view attr) const {
  for (const Attribute& a : attributes) {
    if (a.name == attr) return &a;
  }
  return nullptr;
}

Attribute* Node::FindAttribute(std::string_view attr) {
  for (Attribute& a : attributes) {
    if (a.name == attr) return &a;
  }
  return nullptr;
}

std::string_view Node::Value(std::string_view attr) const {
  const Attribute* a = FindAttribute(attr);
  return a ? std::string_view(a->value) : std::string_view();
}

void Node::SetValue(std::string_view attr, std::string value) {
  if (Attribute* a = FindAttribute(attr)) {
    a->value = std::move(value);
  } else {
    attributes.push_back({std::string(attr), std::move(value), 0});
  }
}

const Node* Node::FirstElement() const {
  for (const Node& c : children) {
    if (c.kind == NodeKind::kElement) return &c;
  }
  return nullptr;
}

Node* Node::FirstElement() {
  for (Node& c : children) {
    if (c.kind == NodeKind::kElement) return &c;
  }
  return nullptr;
}

std::string Node::Text() const {
  std::string s;
  for (const Node& c : children) {
    if (c.kind == NodeKind::kText) s += c.text;
  }
  return s;
}

std::string Node::ContentText(int& line) const {
  std::string s;
  for (const Node& c : children) {
    if (c.kind != NodeKind::kText || Trim(c.text).empty()) continue;
    if (s.empty()) line = c.line;
    s += c.text;
  }
  return s;
}

bool SameTree(const Node& a, const Node& b) {
  if (a.kind != b.kind || a.name != b.name || a.text != b.text || a.cdata != b.cdata ||
      a.attributes.size() != b.attributes.size() || a.children.size() != b.children.size()) {
    return false;
  }
  for (size_t i = 0; i < a.attributes.size(); ++i) {
    if (a.attributes[i].name != b.attributes[i].name ||
        a.attributes[i].value != b.attributes[i].value) {
      return false;
    }
  }
  for (size_t i = 0; i < a.children.size(); ++i) {
    if (!SameTree(a.children[i], b.children[i])) return false;
  }
  return true;
}

}  // namespace manikin
