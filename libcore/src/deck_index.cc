#include "manikin/core/deck_index.h"

#include <algorithm>

#include "manikin/core/number.h"
#include "manikin/core/text.h"

namespace manikin {

namespace {

bool AllDigits(std::string_view s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// Whether two elements compete for the same name or ID: the same reference class, or the
// same tag for elements that cannot be referred to.
bool SameFamily(const IndexedElement& a, const IndexedElement& b) {
  const uint32_t ca = a.spec ? a.spec->ref_class : 0, cb = b.spec ? b.spec->ref_class : 0;
  if (ca != 0 || cb != 0) return (ca & cb) != 0;
  return a.node->name == b.node->name;
}

}  // namespace

DeckIndex::DeckIndex(const Deck& deck, Diagnostics& diag) : deck_(deck) {
  if (!deck.documents.empty() && deck.documents[0].root()) {
    Add(*deck.documents[0].root(), 0, kNoElement, kNoElement, diag);
  }
  RegisterNames(diag);
}

void DeckIndex::Add(const Node& node, int document, ElementIndex parent, ElementIndex system,
                    Diagnostics& diag) {
  const ElementIndex self = static_cast<ElementIndex>(elements_.size());
  IndexedElement e;
  e.node = &node;
  e.document = document;
  e.parent = parent;
  e.system = system;
  e.spec = FindElementSpec(node.name);
  elements_.push_back(e);
  if (parent != kNoElement) elements_[static_cast<size_t>(parent)].children.push_back(self);

  const ElementIndex inner_system = e.spec && e.spec->is_system ? self : system;
  for (const Node& c : node.children) {
    if (c.kind != NodeKind::kElement || c.name == "DISABLE") continue;
    const ElementIndex child = static_cast<ElementIndex>(elements_.size());
    Add(c, document, self, inner_system, diag);
    // An INCLUDE is transparent: the included file's elements belong to our container.
    if (c.name != "INCLUDE") continue;
    const Document* inc =
        c.include >= 0 ? &deck_.documents[static_cast<size_t>(c.include)] : nullptr;
    if (!inc || !inc->parsed || !inc->root() || inc->root()->name != "MADYMO_INCLUDE") {
      unread_includes_.push_back(child);
      continue;
    }
    for (const Node& ic : inc->root()->children) {
      if (ic.kind != NodeKind::kElement || ic.name == "DISABLE") continue;
      Add(ic, c.include, self, inner_system, diag);
    }
  }
}

void DeckIndex::RegisterNames(Diagnostics& diag) {
  for (ElementIndex i = 0; i < static_cast<ElementIndex>(elements_.size()); ++i) {
    const IndexedElement& e = elements_[static_cast<size_t>(i)];
    const Node& n = *e.node;

    // NAME within its container.
    if (const Attribute* a = n.FindAttribute("NAME");
        a && !Trim(a->value).empty() && n.name != "DEFINE") {
      auto& list = names_[{e.parent, std::string(Trim(a->value))}];
      for (ElementIndex other : list) {
        if (SameFamily(e, at(other))) {
          const SourceLoc o = Loc(other);
          diag.Error(Loc(i, *a), "duplicate NAME '" + std::string(Trim(a->value)) +
                                     "': " + Describe(other) + " at " + FormatLoc(o) +
                                     " has the same name in this container");
          break;
        }
      }
      list.push_back(i);
    }

    // ID within its system.
    if (const Attribute* a = n.FindAttribute("ID")) {
      if (const auto id = ParseInteger(Trim(a->value))) {
        auto& list = ids_[{e.system, *id}];
        for (ElementIndex other : list) {
          if (SameFamily(e, at(other))) {
            const SourceLoc o = Loc(other);
            diag.Error(Loc(i, *a), "duplicate ID " + std::to_string(*id) + ": " + Describe(other) +
                                       " at " + FormatLoc(o) + " has the same ID in this " +
                                       (e.system == kNoElement ? "deck" : "system"));
            break;
          }
        }
        list.push_back(i);
      }
    }

    // DEFINEs within their scope.
    if (n.name == "DEFINE") {
      const std::string name(Trim(n.Value("VAR_NAME")));
      if (name.empty() || !IsVariableName(name)) continue;  // the checker reports it
      const ElementIndex scope = DefineScope(i);
      auto [it, inserted] =
          defines_.try_emplace({scope, name}, DefineEntry{i, std::string(n.Value("VALUE"))});
      if (!inserted) {
        const std::string_view redefine = Trim(n.Value("REDEFINE"));
        const SourceLoc o = Loc(it->second.element);
        const std::string msg = "DEFINE '" + name + "' is defined again; the first definition at " +
                                FormatLoc(o) + " is used";
        if (redefine == "WARNING") {
          diag.Warning(Loc(i), msg);
        } else if (redefine != "IGNORE") {
          diag.Error(Loc(i), msg);
        }
      }
    }
  }
}

SourceLoc DeckIndex::Loc(ElementIndex e) const {
  const IndexedElement& x = at(e);
  return deck_.Loc(x.document, x.node->line);
}

SourceLoc DeckIndex::Loc(ElementIndex e, const Attribute& a) const {
  const IndexedElement& x = at(e);
  return deck_.Loc(x.document, a.line > 0 ? a.line : x.node->line);
}

std::string DeckIndex::Describe(ElementIndex e) const {
  const Node& n = *at(e).node;
  const std::string_view name = Trim(n.Value("NAME"));
  return name.empty() ? n.name : n.name + " '" + std::string(name) + "'";
}

std::string DeckIndex::Path(ElementIndex e) const {
  std::vector<std::string> parts;
  for (ElementIndex x = e; x != kNoElement && x != root(); x = at(x).parent) {
    const std::string_view name = Trim(at(x).node->Value("NAME"));
    parts.push_back(name.empty() ? at(x).node->name : std::string(name));
  }
  std::string s;
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) s += "/" + *it;
  return s.empty() ? "/" : s;
}

std::vector<ElementIndex> DeckIndex::ElementsNamed(std::string_view tag) const {
  std::vector<ElementIndex> out;
  for (ElementIndex i = 0; i < static_cast<ElementIndex>(elements_.size()); ++i) {
    if (elements_[static_cast<size_t>(i)].node->name == tag) out.push_back(i);
  }
  return out;
}

ElementIndex DeckIndex::FindChild(ElementIndex e, std::string_view tag) const {
  for (ElementIndex c : at(e).children) {
    if (at(c).node->name == tag) return c;
  }
  return kNoElement;
}

ElementIndex DeckIndex::DefineScope(ElementIndex e) const {
  for (ElementIndex x = at(e).parent; x != kNoElement; x = at(x).parent) {
    if (x == root() || (at(x).spec && at(x).spec->is_system)) return x;
  }
  return root();
}

const DeckIndex::DefineEntry* DeckIndex::FindDefine(ElementIndex from, std::string_view name,
                                                    ElementIndex* scope_out) const {
  // The scope of `from` itself when it is a system, so that a system's attributes see the
  // DEFINEs written inside it.
  ElementIndex scope = at(from).spec && at(from).spec->is_system ? from : DefineScope(from);
  for (;;) {
    const auto it = defines_.find({scope, std::string(name)});
    if (it != defines_.end()) {
      if (scope_out) *scope_out = scope;
      return &it->second;
    }
    if (scope == root() || scope == kNoElement) return nullptr;
    scope = DefineScope(scope);
  }
}

ElementIndex DeckIndex::DefineElement(ElementIndex from, std::string_view name) const {
  const DefineEntry* d = FindDefine(from, name, nullptr);
  return d ? d->element : kNoElement;
}

VariableValue DeckIndex::LookupVariable(ElementIndex from, std::string_view name) const {
  const DefineEntry* d = FindDefine(from, name, nullptr);
  if (!d) return {};
  DefineCache& c = define_cache_[d];
  if (c.state == DefineCache::kDone) return c.value;
  if (c.state == DefineCache::kInProgress) {
    VariableValue v;
    v.found = true;
    v.error = "its value refers back to itself";
    return v;
  }
  c.state = DefineCache::kInProgress;
  const EvalResult r = EvaluateList(d->element, d->value);
  VariableValue v;
  v.found = true;
  if (r.ok) {
    v.values = r.values;
  } else {
    const SourceLoc l = Loc(d->element);
    // The position inside the DEFINE's VALUE is left out: the message is reported where
    // the variable is used, and that place's column follows.
    std::string why = r.error;
    if (const size_t at = why.rfind(" at column "); at != std::string::npos) why.resize(at);
    v.error =
        "its VALUE '" + Quote(d->value) + "' (" + FormatLoc(l) + ") is not numeric (" + why + ")";
  }
  // The cache entry may have been re-created by recursion; look it up again.
  DefineCache& done = define_cache_[d];
  done.state = DefineCache::kDone;
  done.value = v;
  return v;
}

std::string DeckIndex::SubstituteText(ElementIndex from, std::string_view value,
                                      std::string* error) const {
  std::string v(Trim(value));
  for (int depth = 0; depth < 16 && v.size() > 1 && v[0] == '#' && IsVariableName(v.substr(1));
       ++depth) {
    const DefineEntry* d = FindDefine(from, v.substr(1), nullptr);
    if (!d) {
      if (error)
        *error =
            "unknown variable '" + v + "' (no DEFINE named '" + v.substr(1) + "' is visible here)";
      return std::string(value);
    }
    v = std::string(Trim(d->value));
    from = d->element;
  }
  return v;
}

EvalResult DeckIndex::EvaluateList(ElementIndex from, std::string_view value) const {
  return manikin::EvaluateList(value, [&](std::string_view n) { return LookupVariable(from, n); });
}

EvalResult DeckIndex::EvaluateScalar(ElementIndex from, std::string_view value) const {
  return manikin::EvaluateScalar(value,
                                 [&](std::string_view n) { return LookupVariable(from, n); });
}

std::vector<ElementIndex> DeckIndex::Lookup(ElementIndex container, std::string_view name,
                                            uint32_t classes) const {
  std::vector<ElementIndex> out;
  const auto it = names_.find({container, std::string(name)});
  if (it == names_.end()) return out;
  for (ElementIndex e : it->second) {
    const uint32_t c = at(e).spec ? at(e).spec->ref_class : 0;
    if (classes == 0 || (c & classes)) out.push_back(e);
  }
  return out;
}

std::vector<std::string> DeckIndex::NamesIn(ElementIndex container, uint32_t classes) const {
  std::vector<std::string> out;
  for (auto it = names_.lower_bound({container, std::string()});
       it != names_.end() && it->first.first == container; ++it) {
    for (ElementIndex e : it->second) {
      if (at(e).spec && (at(e).spec->ref_class & classes)) {
        out.push_back(it->first.second);
        break;
      }
    }
  }
  return out;
}

DeckIndex::Resolution DeckIndex::Resolve(ElementIndex from, std::string_view ref_in,
                                         uint32_t classes) const {
  Resolution r;
  const std::string_view ref = Trim(ref_in);
  const std::string wanted = RefClassList(classes);
  if (ref.empty()) {
    r.error = "empty reference (expected the name of a " + wanted + ")";
    return r;
  }

  // Numeric ID: the enclosing system first, then outward.
  if (AllDigits(ref)) {
    const auto id = ParseInteger(ref);
    if (!id) {
      r.error = "ID '" + Quote(ref) + "' is too large";
      return r;
    }
    for (ElementIndex sys = at(from).system;; sys = at(sys).system) {
      const auto it = ids_.find({sys, *id});
      if (it != ids_.end()) {
        for (ElementIndex e : it->second) {
          if (at(e).spec && (at(e).spec->ref_class & classes)) {
            r.element = e;
            return r;
          }
        }
      }
      if (sys == kNoElement) break;
    }
    r.error = "no " + wanted + " with ID " + std::string(ref) + " in this " +
              (at(from).system == kNoElement ? "deck" : "system");
    for (ElementIndex sys = at(from).system;; sys = at(sys).system) {
      if (HoldsUnreadInclude(sys == kNoElement ? root() : sys)) r.unchecked = true;
      if (sys == kNoElement) break;
    }
    return r;
  }

  // Path: walk containers; the last part is the element's name.
  const bool absolute = ref[0] == '/';
  std::vector<std::string_view> parts;
  {
    const std::string_view body = absolute ? ref.substr(1) : ref;
    size_t start = 0;
    for (size_t i = 0; i <= body.size(); ++i) {
      if (i == body.size() || body[i] == '/') {
        if (i > start) parts.push_back(body.substr(start, i - start));
        start = i + 1;
      }
    }
  }
  if (parts.empty()) {
    r.error = "reference '" + Quote(ref) + "' names no element";
    return r;
  }
  const bool is_path = absolute || parts.size() > 1;
  ElementIndex container =
      absolute ? root() : (at(from).parent == kNoElement ? root() : at(from).parent);
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    if (parts[i] == ".") continue;
    if (parts[i] == "..") {
      if (container == root() || at(container).parent == kNoElement) {
        r.error = "reference '" + Quote(ref) + "' goes above the top of the deck with '..'";
        return r;
      }
      container = at(container).parent;
      continue;
    }
    const std::vector<ElementIndex> next = Lookup(container, parts[i], 0);
    if (next.empty() && HoldsUnreadInclude(container)) r.unchecked = true;
    if (next.size() != 1) {
      r.error = next.empty()
                    ? "reference '" + Quote(ref) + "': there is no '" + std::string(parts[i]) +
                          "' in " + Path(container) + DidYouMean(parts[i], NamesIn(container, ~0u))
                    : "reference '" + Quote(ref) + "': '" + std::string(parts[i]) +
                          "' is ambiguous in " + Path(container);
      return r;
    }
    container = next[0];
  }
  const std::string_view last = parts.back();

  // Search the container (and for plain names the containers around it).
  std::vector<std::string> suggestions;
  std::vector<ElementIndex> other_class;
  for (ElementIndex c = container; c != kNoElement; c = at(c).parent) {
    if (HoldsUnreadInclude(c)) r.unchecked = true;
    const std::vector<ElementIndex> hits = Lookup(c, last, classes);
    if (hits.size() == 1) {
      r.element = hits[0];
      return r;
    }
    if (hits.size() > 1) {
      r.unchecked = false;  // found: the missing file is not the reason
      std::string where;
      for (ElementIndex h : hits) {
        const SourceLoc l = Loc(h);
        where += (where.empty() ? "" : ", ") + Describe(h) + " at " + FormatLoc(l);
      }
      r.error = "reference '" + Quote(ref) + "' is ambiguous: " + where;
      return r;
    }
    if (other_class.empty()) other_class = Lookup(c, last, 0);
    const std::vector<std::string> names = NamesIn(c, classes);
    suggestions.insert(suggestions.end(), names.begin(), names.end());
    if (is_path) break;
  }
  if (!other_class.empty()) {
    r.unchecked = false;
    const SourceLoc l = Loc(other_class[0]);
    r.error = "'" + Quote(ref) + "' is " + Describe(other_class[0]) + " (" + FormatLoc(l) +
              "), but a " + wanted + " is needed here";
    return r;
  }
  r.error = "unknown " + wanted + " '" + Quote(ref) + "'" + DidYouMean(last, suggestions) +
            (is_path ? "" : WhereElse(last, classes));
  return r;
}

bool DeckIndex::HoldsUnreadInclude(ElementIndex container) const {
  for (ElementIndex inc : unread_includes_) {
    if (at(inc).parent == container) return true;
  }
  return false;
}

std::string DeckIndex::WhereElse(std::string_view name, uint32_t classes) const {
  std::vector<ElementIndex> found;
  for (const auto& [key, list] : names_) {
    if (key.second != name) continue;
    for (ElementIndex e : list) {
      if (at(e).spec && (at(e).spec->ref_class & classes)) found.push_back(e);
    }
  }
  if (found.empty()) return "";
  std::sort(found.begin(), found.end());
  std::string out = "; a plain name is looked up only in its own container and the ones around it:";
  for (size_t k = 0; k < found.size() && k < 3; ++k) {
    const ElementIndex e = found[k];
    const SourceLoc l = Loc(e);
    const ElementIndex sys = at(e).system;
    out += std::string(k ? ";" : "") + " there is " + Describe(e) + " in " +
           (sys == kNoElement ? std::string("the deck") : Describe(sys)) + " (" + FormatLoc(l) +
           "): write '" + Path(e) + "'";
  }
  if (found.size() > 3) out += "; and " + std::to_string(found.size() - 3) + " more";
  return out;
}

}  // namespace manikin
