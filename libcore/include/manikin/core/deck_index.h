#pragma once
// The logical view of a Deck: elements across include files, scopes, DEFINEs and
// references, resolved once (STYLE.md §2; the rules are in docs/deck-language.md).
//
// Containers. Every element is a container for the elements written inside it; an
// INCLUDE is transparent (the included file's top-level elements belong to the element
// holding the INCLUDE), and a DISABLE hides its content entirely. A name is registered in
// the container it is written in.
//
// References, from an element E (the element carrying the attribute):
//  - `/A/B/C`: from the top of the deck, down through containers named A and B;
//  - `../C`, `../../A/C`: `..` steps from E's container to that container's container;
//  - a plain name `C`: looked up in E's container, then outward container by container up
//    to the top of the deck; the nearest match wins;
//  - all digits `12`: the element with ID 12 among the accepted classes in E's system
//    (or at the top when E is outside a system).
// Only elements of the accepted classes match; a name found only in other classes is a
// wrongly typed reference.
//
// DEFINEs belong to the nearest enclosing system or the deck top (GROUP_DEFINE and
// CONTROL_ANALYSIS.TIME are transparent). `#name` looks in that scope, then outward.

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "manikin/core/deck.h"
#include "manikin/core/diagnostics.h"
#include "manikin/core/expression.h"
#include "manikin/core/schema.h"

namespace manikin {

using ElementIndex = int;
constexpr ElementIndex kNoElement = -1;

struct IndexedElement {
  const Node* node = nullptr;
  int document = 0;                   // which file it was written in
  ElementIndex parent = kNoElement;   // logical container
  ElementIndex system = kNoElement;   // enclosing SYSTEM.* (or kNoElement at the top)
  const ElementSpec* spec = nullptr;  // nullptr for elements not in the schema
  std::vector<ElementIndex> children;
};

class DeckIndex {
 public:
  // Indexes the deck and reports duplicate names, IDs and DEFINEs.
  DeckIndex(const Deck& deck, Diagnostics& diag);

  const Deck& deck() const { return deck_; }
  const std::vector<IndexedElement>& elements() const { return elements_; }
  const IndexedElement& at(ElementIndex e) const { return elements_.at(static_cast<size_t>(e)); }
  // The root element of the main file (index 0), or kNoElement for an empty deck.
  ElementIndex root() const { return elements_.empty() ? kNoElement : 0; }

  SourceLoc Loc(ElementIndex e) const;
  SourceLoc Loc(ElementIndex e, const Attribute& a) const;
  SourceLoc LocAt(int document, int line) const { return deck_.Loc(document, line); }
  // "BODY.RIGID 'Pelvis_bod'" or "BODY.RIGID" when unnamed.
  std::string Describe(ElementIndex e) const;
  // "/Ped/Pelvis_bod": the element's path of names (unnamed containers shown by tag).
  std::string Path(ElementIndex e) const;

  // Elements of the given tag (in deck order).
  std::vector<ElementIndex> ElementsNamed(std::string_view tag) const;
  // First child of `e` with the given tag, or kNoElement.
  ElementIndex FindChild(ElementIndex e, std::string_view tag) const;

  // The value of DEFINE `name` as seen from element `from`.
  VariableValue LookupVariable(ElementIndex from, std::string_view name) const;
  // The DEFINE element `name` refers to as seen from `from` (nearest enclosing system
  // first, then outwards), or kNoElement.
  ElementIndex DefineElement(ElementIndex from, std::string_view name) const;
  // The attribute value with a whole-value `#name` replaced by the DEFINE's text (for
  // non-numeric attributes); the value itself otherwise. Sets `error` for unknown names.
  std::string SubstituteText(ElementIndex from, std::string_view value, std::string* error) const;

  // Numeric evaluation of an attribute value from element `from`.
  EvalResult EvaluateList(ElementIndex from, std::string_view value) const;
  EvalResult EvaluateScalar(ElementIndex from, std::string_view value) const;

  struct Resolution {
    ElementIndex element = kNoElement;
    std::string error;  // set when the reference cannot be resolved
    // Set with `error` when the reference may name an element of an include file that
    // could not be read (the search passed a container holding such an INCLUDE): the
    // checker does not report it as a second consequence of the one missing file.
    bool unchecked = false;
  };
  // Resolves one reference (a name, a path or an ID) written on element `from`. A plain
  // name that is not visible from `from` but exists deeper in a system gets a hint with the
  // path to write ("... there is OUTPUT_BODY 'Ball_pos' in system 'Ball': write
  // '/Ball/Ball_pos'").
  Resolution Resolve(ElementIndex from, std::string_view ref, uint32_t classes) const;

  // The INCLUDE elements whose file could not be read (or is no MADYMO_INCLUDE), in deck
  // order; with ReadOptions::resolve_includes false, every INCLUDE.
  const std::vector<ElementIndex>& unread_includes() const { return unread_includes_; }

 private:
  struct DefineEntry {
    ElementIndex element;
    std::string value;
  };
  struct DefineCache {
    enum State { kUnvisited, kInProgress, kDone } state = kUnvisited;
    VariableValue value;
  };

  void Add(const Node& node, int document, ElementIndex parent, ElementIndex system,
           Diagnostics& diag);
  void RegisterNames(Diagnostics& diag);
  ElementIndex DefineScope(ElementIndex e) const;
  const DefineEntry* FindDefine(ElementIndex from, std::string_view name,
                                ElementIndex* scope) const;
  std::vector<ElementIndex> Lookup(ElementIndex container, std::string_view name,
                                   uint32_t classes) const;
  std::vector<std::string> NamesIn(ElementIndex container, uint32_t classes) const;
  bool HoldsUnreadInclude(ElementIndex container) const;
  // " (there is ... in system 'S': write '/S/name')" for a plain name found elsewhere.
  std::string WhereElse(std::string_view name, uint32_t classes) const;

  const Deck& deck_;
  std::vector<IndexedElement> elements_;
  // (container, name) -> elements with that NAME written in that container.
  std::map<std::pair<ElementIndex, std::string>, std::vector<ElementIndex>> names_;
  // (system or kNoElement, ID) -> elements with that ID in that system.
  std::map<std::pair<ElementIndex, long long>, std::vector<ElementIndex>> ids_;
  // (scope, VAR_NAME) -> DEFINE.
  std::map<std::pair<ElementIndex, std::string>, DefineEntry> defines_;
  mutable std::map<const DefineEntry*, DefineCache> define_cache_;
  std::vector<ElementIndex> unread_includes_;
};

}  // namespace manikin
