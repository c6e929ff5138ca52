// The scaling report: target versus achieved anthropometry, the factors per part, the
// masses, the fracture levels and what the scaler had to say (docs/file-formats.md).

#include <cmath>
#include <iomanip>
#include <sstream>

#include "manikin/core/time_history.h"
#include "manikin/scale/scale.h"
#include "scale_internal.h"

namespace manikin::scale {

namespace {

std::string ModeName(const Target& t) {
  switch (t.mode) {
    case Target::Mode::kAnthropometry:
      return "anthropometry";
    case Target::Mode::kFactors:
      return "factors";
    case Target::Mode::kRegression:
      return "regression";
  }
  return "?";
}

std::string Origin(const Target& t, const std::string& key) {
  if (t.mode == Target::Mode::kFactors) return "-";
  const auto it = t.origin.find(key);
  return it == t.origin.end() ? "-" : std::string(TargetOriginName(it->second));
}

std::string Cell(double v) { return std::isnan(v) ? "-" : FormatNumber(v); }

std::string Dev(double achieved, double target) {
  if (std::isnan(achieved) || std::isnan(target)) return "-";
  std::ostringstream o;
  o << std::showpos << std::fixed << std::setprecision(2) << 100 * (achieved / target - 1) << " %";
  return o.str();
}

}  // namespace

std::string ReportText(const ParModel& par, const Target& target, const ScaleResult& r) {
  std::ostringstream o;
  o << "manikin-scale report\n"
    << "  parameter model  " << par.path << "\n"
    << "  reference deck   " << par.user_file << "\n"
    << "  target           " << ModeName(target) << ": " << target.source << "\n"
    << "  written          " << FileName(r.deck.documents[0].path) << " + "
    << FileName(r.deck.documents[1].path) << "\n"
    << "  weight           " << FormatNumber(r.weight) << " kg (reference "
    << FormatNumber(r.weight_ref) << " kg)\n"
    << "  time factor      " << FormatNumber(r.time_factor_body)
    << " (mass-weighted mean of sqrt(mass factor / (length factor x modulus ratio)); the deck's "
       "time step is kept)\n"
    << "  material factors "
    << (target.modulus_ratio != 1 ? "modulus ratio " + FormatNumber(target.modulus_ratio) +
                                        " (moduli, strengths and hence forces x " +
                                        FormatNumber(target.modulus_ratio) + ")"
                                  : std::string("off (no age-dependent material properties)"))
    << "\n"
    << "  fit              " << r.fit_iterations << " secant steps\n\n";
  o << "Anthropometry (m, weight kg). reference and target are the anthropometry of the person; "
       "'measured' is\n"
       "what the MEASURE finds on the reference model and 'achieved' on the scaled one (in the "
       ".par's postures);\n"
       "deviation compares achieved / measured with target / reference.\n";
  o << std::left << std::setw(4) << "#" << std::setw(30) << "dimension" << std::right
    << std::setw(11) << "reference" << std::setw(11) << "target"
    << "  " << std::left << std::setw(11) << "origin" << std::right << std::setw(11) << "measured"
    << std::setw(11) << "achieved" << std::setw(11) << "deviation"
    << "\n";
  for (size_t i = 0; i < r.measured.size(); ++i) {
    const MeasuredDimension& m = r.measured[i];
    const DimensionDef& d = Dimensions()[i];
    o << std::left << std::setw(4) << d.number << std::setw(30) << d.key << std::right
      << std::setw(11) << Cell(m.reference) << std::setw(11) << Cell(m.target) << "  " << std::left
      << std::setw(11) << Origin(target, m.key) << std::right << std::setw(11)
      << Cell(m.measured_reference) << std::setw(11) << Cell(m.achieved) << std::setw(11)
      << Dev(m.achieved_stated, m.target) << "\n";
  }
  o << "\nFactors per part (geometry in the part's body axes) and masses\n";
  o << std::left << std::setw(10) << "part" << std::right << std::setw(10) << "depth x"
    << std::setw(10) << "breadth y" << std::setw(10) << "length z" << std::setw(10) << "mass"
    << std::setw(11) << "ref [kg]" << std::setw(11) << "[kg]"
    << "\n";
  for (size_t p = 0; p < r.factors.size(); ++p) {
    const PartFactors& f = r.factors[p];
    o << std::left << std::setw(10) << PartNames()[p] << std::right << std::setw(10)
      << FormatNumber(f.geometry[0]) << std::setw(10) << FormatNumber(f.geometry[1])
      << std::setw(10) << FormatNumber(f.geometry[2]) << std::setw(10) << FormatNumber(f.mass)
      << std::setw(11) << FormatNumber(r.part_mass_ref[p]) << std::setw(11)
      << FormatNumber(r.part_mass[p]) << "\n";
  }
  if (!r.defines.empty()) {
    o << "\nDEFINEs (fracture levels and other values scaled through their uses)\n";
    for (const DefineChange& d : r.defines) {
      o << "  " << std::left << std::setw(26) << d.name << std::right << std::setw(12)
        << FormatNumber(d.reference) << " -> " << std::setw(12) << FormatNumber(d.written)
        << "   (by law " << FormatNumber(d.by_law) << "; " << d.source << ")\n";
    }
  }
  if (!r.notes.empty()) {
    o << "\nNotes\n";
    for (const std::string& n : r.notes) o << "  - " << n << "\n";
  }
  return o.str();
}

std::string ReportCsv(const Target& target, const ScaleResult& r) {
  std::string o =
      "# manikin scale report 1\nkind,name,reference,target,origin,measured,achieved,unit,note\n";
  auto row = [&](std::initializer_list<std::string> cells) {
    bool first = true;
    for (const std::string& c : cells) {
      if (!first) o += ',';
      first = false;
      AppendCsvCell(o, c);
    }
    o += '\n';
  };
  for (size_t i = 0; i < r.measured.size(); ++i) {
    const MeasuredDimension& m = r.measured[i];
    const DimensionDef& d = Dimensions()[i];
    row({"dimension", m.key, Cell(m.reference), Cell(m.target), Origin(target, m.key),
         Cell(m.measured_reference), Cell(m.achieved), std::string(DimensionUnit(d)),
         m.measured ? "" : "not measured"});
  }
  for (size_t p = 0; p < r.factors.size(); ++p) {
    const std::string part(PartNames()[p]);
    const char* dir[3] = {"depth", "breadth", "length"};
    for (int k = 0; k < 3; ++k)
      row({"factor", part + "." + dir[k], "1", "", "", "", FormatNumber(r.factors[p].geometry[k]),
           "", ""});
    row({"factor", part + ".mass", "1", "", "", "", FormatNumber(r.factors[p].mass), "", ""});
    row({"mass", part, FormatNumber(r.part_mass_ref[p]), "", "", "", FormatNumber(r.part_mass[p]),
         "kg", ""});
  }
  for (const DefineChange& d : r.defines) {
    row({"define", d.name, FormatNumber(d.reference), FormatNumber(d.by_law), "", "",
         FormatNumber(d.written), "", d.source});
  }
  for (const std::string& n : r.notes) row({"note", "", "", "", "", "", "", "", n});
  return o;
}

}  // namespace manikin::scale
