#pragma once
// Compiling a deck into a Model (docs/theory/dynamics.md, "From deck to model").
//
// The deck must have passed CheckDeck; CompileDeck still never trusts it: anything it
// cannot turn into a model is a diagnostic with the file and line of the element.

#include <optional>

#include "manikin/core/deck_index.h"
#include "manikin/core/deck_reader.h"
#include "manikin/core/diagnostics.h"
#include "manikin/sim/model.h"

namespace manikin::sim {

std::optional<Model> CompileDeck(const DeckIndex& index, Diagnostics& diag);

// Reads, checks and compiles a deck file: nullopt when the deck has errors (all of them
// in `diag`, sorted by file and line), else the model and any warnings. The stability
// check of the elements against the time step runs as part of it.
std::optional<Model> CompileDeckFile(const std::string& path, const ReadOptions& options,
                                     Diagnostics& diag);

// Warns (with the element's file and line) about every restraint component whose stiffness
// or damping is beyond the stability limit of the time step for the effective mass it acts
// on at the initial posture (docs/theory/dynamics.md, "Stability of the time step").
void CheckStability(const Model& model, Diagnostics& diag);

// The rotation an ORIENTATION.* element describes (R_AB, columns = new axes in old), or
// identity when `orientation` is kNoElement.
Eigen::Matrix3d CompileOrientation(const DeckIndex& index, ElementIndex orientation);

}  // namespace manikin::sim
