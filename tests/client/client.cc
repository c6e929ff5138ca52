// A program that uses the installed libraries the way an outside client would: reads and
// compiles a deck, then steps it. Built by tests/client/client_test.sh from the install tree
// with the client's own flags (not the library's -march=native), so that a public header
// whose layout depends on the compiler's target flags shows up as a crash or a wrong result.
// Usage: manikin_client <deck.xml> <steps>; prints the time and the energies reached.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "manikin/core/diagnostics.h"
#include "manikin/sim/compile.h"
#include "manikin/sim/model.h"
#include "manikin/sim/step.h"

int main(int argc, char** argv) {
  using namespace manikin;
  if (argc != 3) {
    std::fprintf(stderr, "usage: manikin_client <deck.xml> <steps>\n");
    return 2;
  }
  const int steps = std::atoi(argv[2]);

  // Compile the deck: the Model is built by the library and handed to the client.
  Diagnostics diag;
  std::optional<sim::Model> model = sim::CompileDeckFile(argv[1], ReadOptions{}, diag);
  for (const Diagnostic& d : diag.items())
    std::fprintf(stderr, "%s\n", FormatDiagnostic(d).c_str());
  if (!model) return 1;

  // State and Data are made and owned by the client, filled and resized by the library.
  sim::State state = sim::MakeInitialState(*model);
  sim::Data data;
  for (int i = 0; i < steps; ++i) {
    const std::string problem = sim::Step(*model, state, data);
    if (!problem.empty()) {
      std::fprintf(stderr, "step %d: %s\n", i, problem.c_str());
      return 1;
    }
  }

  // The spatial inertias the library computed, read through the client's view of the types.
  double mass = 0.0;
  for (const Matrix6d& I : model->link_inertia) mass += I(5, 5);
  sim::CalcDynamics(*model, state, data);
  const sim::Energy e = sim::CalcEnergy(*model, data);
  if (!std::isfinite(e.kinetic) || !std::isfinite(e.potential) || !std::isfinite(mass)) {
    std::fprintf(stderr, "non-finite result\n");
    return 1;
  }
  std::printf("time %.6f s, links %d, mass %.6f kg, kinetic %.9g J, potential %.9g J\n", state.time,
              model->nlink(), mass, e.kinetic, e.potential);
  return 0;
}
