// Deck reading and checking speed: a generated deck of N rigid bodies in a chain, each
// with an ellipsoid, a cardan restraint with a characteristic and a 20-row function —
// about the element mix of a human model, scaled up.

#include <benchmark/benchmark.h>

#include <string>

#include "manikin/core/check.h"
#include "manikin/core/deck_writer.h"
#include "manikin/core/expression.h"

namespace {

std::string ChainDeck(int n) {
  std::string s =
      "<MADYMO RELEASE=\"R7.6\">\n<CONTROL_ANALYSIS.TIME TIME_END=\"0.1\" TIME_STEP=\"1e-5\">\n"
      "<DEFINE VAR_NAME=\"m\" VALUE=\"1.5\"/>\n</CONTROL_ANALYSIS.TIME>\n"
      "<SYSTEM.MODEL ID=\"1\" NAME=\"Chain\">\n";
  for (int i = 1; i <= n; ++i) {
    const std::string id = std::to_string(i), b = "B" + id + "_bod";
    s += "<BODY.RIGID ID=\"" + id + "\" NAME=\"" + b +
         "\" MASS=\"#m*1.01\" INERTIA=\"0.01 0.02 0.025 0 0 0\"/>\n";
    s += "<JOINT.SPHE ID=\"" + id + "\" NAME=\"J" + id + "_jnt\">";
    s += i == 1
             ? "<CRDSYS_OBJECT_1.REF/>"
             : "<CRDSYS_OBJECT_1.MB BODY=\"B" + std::to_string(i - 1) + "_bod\" POS=\"0 0 -0.1\"/>";
    s += "<CRDSYS_OBJECT_2.MB BODY=\"" + b + "\"/></JOINT.SPHE>\n";
    s += "<SURFACE.ELLIPSOID ID=\"" + id + "\" NAME=\"E" + id +
         "_ell\" SEMI_AXIS=\"0.05 0.05 0.1\" DEGREE=\"2\">"
         "<CRDSYS_OBJECT_1.MB BODY=\"" +
         b + "\" POS=\"0 0 -0.05\"/></SURFACE.ELLIPSOID>\n";
    if (i > 1) {
      s += "<RESTRAINT.CARDAN ID=\"" + id + "\" NAME=\"R" + id + "_cnr\" R1_CHAR=\"C" + id +
           "_chr\">"
           "<CRDSYS_OBJECT_1.MB BODY=\"B" +
           std::to_string(i - 1) + "_bod\"/><CRDSYS_OBJECT_2.MB BODY=\"" + b +
           "\"/></RESTRAINT.CARDAN>\n";
    }
    s += "<CHARACTERISTIC.LOAD ID=\"" + id + "\" NAME=\"C" + id + "_chr\" LOAD_FUNC=\"F" + id +
         "_fun\"/>\n";
    s += "<FUNCTION.XY ID=\"" + id + "\" NAME=\"F" + id +
         "_fun\"><TABLE TYPE=\"XY_PAIR\"><![CDATA[\n| XI YI |\n";
    for (int k = 0; k < 20; ++k)
      s += std::to_string(k * 0.1) + " " + std::to_string(k * k * 3.0) + "\n";
    s += "]]></TABLE></FUNCTION.XY>\n";
  }
  return s + "</SYSTEM.MODEL>\n</MADYMO>\n";
}

void BM_ReadDeck(benchmark::State& state) {
  const std::string text = ChainDeck(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    manikin::Diagnostics d;
    benchmark::DoNotOptimize(manikin::ReadDeckFromText(text, "bench.xml", {}, d));
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * text.size()));
  state.counters["bodies"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_ReadDeck)->Arg(52)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_ReadAndCheckDeck(benchmark::State& state) {
  const std::string text = ChainDeck(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    manikin::Diagnostics d;
    const manikin::Deck deck = manikin::ReadDeckFromText(text, "bench.xml", {}, d);
    manikin::CheckDeck(deck, d);
    if (d.HasErrors()) state.SkipWithError("generated deck has errors");
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * text.size()));
}
BENCHMARK(BM_ReadAndCheckDeck)->Arg(52)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_WriteDeck(benchmark::State& state) {
  manikin::Diagnostics d;
  const manikin::Deck deck = manikin::ReadDeckFromText(ChainDeck(1000), "bench.xml", {}, d);
  for (auto _ : state) benchmark::DoNotOptimize(manikin::WriteDocumentToString(deck.main()));
}
BENCHMARK(BM_WriteDeck)->Unit(benchmark::kMillisecond);

void BM_Expression(benchmark::State& state) {
  const manikin::VariableLookup vars = [](std::string_view) {
    return manikin::VariableValue{true, {0.5}, ""};
  };
  for (auto _ : state) {
    benchmark::DoNotOptimize(manikin::EvaluateScalar("#a*cos(#b+pi/3)-2^0.5", vars));
  }
}
BENCHMARK(BM_Expression);

}  // namespace

BENCHMARK_MAIN();
