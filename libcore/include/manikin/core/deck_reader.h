#pragma once
// Reading decks: XML text -> Deck, with INCLUDE files resolved (docs/deck-language.md).

#include <string>
#include <string_view>
#include <vector>

#include "manikin/core/deck.h"
#include "manikin/core/diagnostics.h"

namespace manikin {

struct ReadOptions {
  // Extra directories searched for INCLUDE files after the including file's directory.
  std::vector<std::string> include_dirs;
  // Inputs beyond these limits are rejected with a diagnostic instead of being processed.
  size_t max_file_bytes = size_t{512} << 20;     // [byte]
  size_t max_attribute_bytes = size_t{4} << 20;  // [byte]
  int max_include_depth = 32;
  // False reads only the named file: INCLUDE elements stay unresolved (include == -1).
  // For tools that edit one file of a deck.
  bool resolve_includes = true;
  // When set, the root element the main file must have instead of <MADYMO> / <MADYMO_INCLUDE>
  // (the project's other XML files, e.g. a parameter model); its includes are not resolved.
  std::string_view root_element;
};

// Reads a deck file and everything it includes. Problems (unreadable or malformed files,
// non-UTF-8 bytes, missing or cyclic includes, wrong root element) are added to `diag`;
// the returned Deck holds whatever could be read, so that checking can go on.
Deck ReadDeck(const std::string& path, const ReadOptions& options, Diagnostics& diag);

// Reads a deck from memory as if it were the file `path` (includes are resolved relative
// to the directory of `path` on disk). Used by tests and by tools that filter text.
Deck ReadDeckFromText(std::string_view text, const std::string& path, const ReadOptions& options,
                      Diagnostics& diag);

}  // namespace manikin
