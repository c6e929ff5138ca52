#pragma once
// The scaler's entry point for the fit (scale.cc); the Scaler itself is in scaler.cc.

#include <string>
#include <vector>

#include "manikin/core/deck.h"
#include "manikin/core/diagnostics.h"
#include "manikin/scale/scale.h"

namespace manikin::scale {

// Scales every number of `deck` (a copy of the reference) by the part factors and the
// target's modulus ratio, with the target's DEFINE overrides; the DEFINE values it changed
// go to `defines`, what it noticed to `notes`. False after an error in `diag`.
bool ScaleDeckNumbers(const ParModel& par, const std::vector<PartFactors>& factors,
                      const Target& target, Deck& deck, std::vector<DefineChange>& defines,
                      std::vector<std::string>* notes, Diagnostics& diag);

}  // namespace manikin::scale
