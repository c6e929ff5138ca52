// The run's checks and their reports (run_checks.h): initial contacts, stored energy, the
// energy check.

#include "run_checks.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "manikin/core/deck_writer.h"
#include "manikin/core/time_history.h"
#include "manikin/sim/run.h"

namespace manikin::sim::run_detail {

std::string Fixed(double v, int digits) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return o.str();
}

// ---- Initial contacts and the energy check (run.h).

// The integral of a piecewise-linear function from 0 to d (exact: trapezoids between the
// breakpoints that lie in between); negative for d < 0 when f keeps its sign.
static double IntegralFromZero(const PiecewiseLinear& f, double d) {
  if (d == 0.0) return 0.0;
  const double lo = std::min(0.0, d), hi = std::max(0.0, d);
  std::vector<double> x{lo, hi};
  for (double u : f.x()) {
    const double xi = (u + f.scale().x_offset) * f.scale().x_scale;  // u = x / X_SCALE - X_OFFSET
    if (xi > lo && xi < hi) x.push_back(xi);
  }
  std::sort(x.begin(), x.end());
  double sum = 0.0;
  for (size_t i = 1; i < x.size(); ++i)
    sum += 0.5 * (f.Evaluate(x[i - 1]) + f.Evaluate(x[i])) * (x[i] - x[i - 1]);
  return d < 0.0 ? -sum : sum;
}

// U0: the elastic energy in the restraints and contacts at the start, the load functions
// integrated from zero to each component's deflection (times the ramp and bending factors
// the evaluation applied) and to each touching pair's penetration (none for an overlap
// INITIAL_TYPE="CORRECT" forgives).
double CalcStoredEnergy(const Model& m, const Data& d, const std::vector<PairDistance>& pairs) {
  double u = 0.0;
  for (size_t r = 0; r < m.restraints.size(); ++r) {
    const Restraint& rs = m.restraints[r];
    for (int c = rs.first_component; c < rs.first_component + rs.ncomponents; ++c) {
      const std::optional<PiecewiseLinear>& f =
          m.characteristics[m.restraint_components[c].characteristic].load_function;
      if (!f) continue;
      const ComponentResult& res = d.loads.component[c];
      const double f0 = f->Evaluate(res.deflection);
      const double factor = f0 != 0.0 ? res.load.elastic / f0 : 1.0;
      u += factor * IntegralFromZero(*f, res.deflection);
    }
  }
  for (const PairDistance& p : pairs) {
    const ContactPair& cp = m.contact_pairs[p.pair];
    if (p.proximity != PairProximity::kTouching || m.contacts[cp.contact].correct_initial) continue;
    if (const auto& f = m.characteristics[cp.characteristic].load_function)
      u += IntegralFromZero(*f, -p.distance);
  }
  return u;
}

static const char* ProximityName(const Model& m, const PairDistance& p) {
  switch (p.proximity) {
    case PairProximity::kApart:
      return "apart";
    case PairProximity::kTouching:
      return m.contacts[m.contact_pairs[p.pair].contact].correct_initial ? "corrected" : "touching";
    case PairProximity::kBehind:
      return "behind";
    case PairProximity::kOutside:
      return "outside";
    case PairProximity::kFar:
      return "far";
  }
  return "";
}

// The body a surface is fixed to: its path, or REF_SPACE.
static std::string SurfaceBody(const Model& m, int sf) {
  const int b = m.surfaces[sf].frame.body;
  return b < 0 ? std::string("REF_SPACE") : m.body_path[b];
}

// "'Ball_ell' (body 'Ball', deck.xml:10)"
static std::string DescribeSurface(const Model& m, int sf) {
  const Surface& s = m.surfaces[sf];
  const std::string body = s.frame.body < 0 ? std::string("the reference space")
                                            : "body '" + m.body_name[s.frame.body] + "'";
  return "'" + s.name + "' (" + body + ", " + FormatLoc(s.loc) + ")";
}

// The <run>.contact_init.csv text (docs/file-formats.md, "Initial contacts").
std::string FormatContactInit(const Model& m, const std::vector<PairDistance>& pairs) {
  std::ostringstream o;
  o << "# manikin contact-init 1\n"
    << "# " << m.run_name << ", " << pairs.size()
    << (pairs.size() == 1 ? " contact pair" : " contact pairs")
    << " at t = " << FormatRoundTrip(m.time_start) << " s\n"
    << "contact,master,master_body,slave,slave_body,state,distance,thinner,thickness,fraction\n";
  std::string row;
  for (const PairDistance& p : pairs) {
    const ContactPair& cp = m.contact_pairs[p.pair];
    row.clear();
    bool first = true;
    // The cells as the time histories quote them (RFC 4180).
    for (const std::string& cell :
         {m.contacts[cp.contact].path, m.surfaces[cp.master()].path, SurfaceBody(m, cp.master()),
          m.surfaces[cp.slave()].path, SurfaceBody(m, cp.slave()), std::string(ProximityName(m, p)),
          FormatRoundTrip(p.distance), m.surfaces[p.thinner].path, FormatRoundTrip(p.thickness),
          FormatRoundTrip(p.fraction)}) {
      if (!first) row += ',';
      first = false;
      AppendCsvCell(row, cell);
    }
    o << row << "\n";
  }
  return o.str();
}

// The warning for a pair that starts deeper than kInitialPenetrationWarningFraction of its
// thinner surface.
static Diagnostic InitialPenetrationWarning(const Model& m, const PairDistance& p) {
  const ContactPair& cp = m.contact_pairs[p.pair];
  const Contact& ct = m.contacts[cp.contact];
  const int master = cp.master(), slave = cp.slave();
  const Surface& plane = m.surfaces[cp.surface_b];
  std::ostringstream o;
  o << std::setprecision(4) << "contact '" << ct.name << "': master " << DescribeSurface(m, master)
    << " and slave " << DescribeSurface(m, slave) << " start " << -1e3 * p.distance
    << " mm deep in each other, " << 100.0 * p.fraction << " % of the thinner surface '"
    << m.surfaces[p.thinner].name << "' (" << 1e3 * p.thickness << " mm; warned above "
    << 100.0 * kInitialPenetrationWarningFraction << " %)";
  if (p.proximity == PairProximity::kBehind) {
    o << "; the centre of '" << m.surfaces[cp.surface_a].name << "' is behind plane '" << plane.name
      << "', which pushes only towards its normal and will push it out the far side: is the "
         "plane's normal reversed? "
         "swap POINT_2 and POINT_3";
  } else if (plane.kind == SurfaceKind::kPlane) {
    o << "; check the initial position against plane '" << plane.name << "'";
  } else {
    o << "; check the initial positions, or INITIAL_TYPE=\"CORRECT\" if the overlap is meant";
  }
  return {Severity::kWarning, ct.loc, o.str()};
}

// The log's lines on the initial contacts: a summary (the pairs at or below contact, the
// deepest, the nearest apart), each pair at or below contact, and a warning for each pair
// that starts too deep (also added to `warnings`).
std::string DescribeInitialContacts(const Model& m, const std::vector<PairDistance>& pairs,
                                    const std::string& csv, std::vector<Diagnostic>& warnings) {
  auto pair_text = [&](const PairDistance& p) {
    const ContactPair& cp = m.contact_pairs[p.pair];
    const int master = cp.master(), slave = cp.slave();
    return m.surfaces[master].path + " - " + m.surfaces[slave].path + " (" +
           m.contacts[cp.contact].name + ")";
  };
  // Outside a plane's boundary or beyond the query's reach, the distance is a lower bound.
  auto in_reach = [](const PairDistance& p) {
    return p.proximity != PairProximity::kOutside && p.proximity != PairProximity::kFar;
  };
  int at_contact = 0, deep = 0;
  const PairDistance *deepest = nullptr, *nearest = nullptr;
  std::ostringstream lines;
  for (const PairDistance& p : pairs) {
    const bool forgiven = p.proximity == PairProximity::kTouching &&
                          m.contacts[m.contact_pairs[p.pair].contact].correct_initial;
    if (p.proximity == PairProximity::kApart && p.distance > 0.0 &&
        (!nearest || p.distance < nearest->distance)) {
      nearest = &p;
    }
    if (!in_reach(p) || p.distance > 0.0) continue;
    ++at_contact;
    if (p.distance < 0.0 && (!deepest || p.fraction > deepest->fraction)) deepest = &p;
    lines << "  " << pair_text(p) << ": " << ProximityName(m, p) << ", distance " << p.distance
          << " m, " << Fixed(100.0 * p.fraction, 1) << " % of " << m.surfaces[p.thinner].name
          << " (" << p.thickness << " m)\n";
    if (!forgiven && p.fraction > kInitialPenetrationWarningFraction) {
      ++deep;
      warnings.push_back(InitialPenetrationWarning(m, p));
    }
  }
  std::ostringstream o;
  o << "initial contacts: " << pairs.size() << (pairs.size() == 1 ? " pair, " : " pairs, ")
    << at_contact << " at or below contact, " << deep << " deeper than "
    << 100.0 * kInitialPenetrationWarningFraction << " % of the thinner surface";
  if (deepest) {
    o << "; deepest " << -deepest->distance << " m = " << Fixed(100.0 * deepest->fraction, 1)
      << " % of " << m.surfaces[deepest->thinner].name << ", " << pair_text(*deepest) << ", "
      << ProximityName(m, *deepest);
  }
  if (nearest) o << "; nearest apart " << nearest->distance << " m, " << pair_text(*nearest);
  o << "; every pair in " << csv << "\n" << lines.str();
  for (const Diagnostic& w : warnings) o << FormatDiagnostic(w) << "\n";
  return o.str();
}

bool EnergyCheck::failed() const {
  return std::max(std::abs(error), created) >
         kEnergyWarningFraction * std::max(work_done, kEnergyWarningFloor);
}

EnergyCheck CalcEnergyCheck(const Energy& e0, double stored, const Energy& e, const State& s,
                            double potential_swing) {
  EnergyCheck c;
  const double change = (e.kinetic + e.potential) - (e0.kinetic + e0.potential);
  c.error = change - s.work_elements - s.work_fields - s.work_prescribed;
  c.created = change - stored - s.work_fields - s.work_prescribed - s.work_dissipated;
  c.work_done = e0.kinetic + stored + potential_swing + s.work_external_gross;
  c.stored = stored;
  return c;
}

// The warning of a failed energy check, at the element with the largest power.
Diagnostic EnergyWarning(const Model& m, const Data& d, const EnergyCheck& c, double time,
                         const std::string& deck) {
  SourceLoc where{deck, 0};
  const std::string carriers = DescribeEnergyCarriers(m, d, &where);
  std::ostringstream o;
  o << std::setprecision(4) << "at t = " << time << " s the energy balance is off by more than "
    << 100.0 * kEnergyWarningFraction << " % of the work done (" << c.work_done << " J): ";
  if (c.created >= std::abs(c.error)) {
    o << "the restraints and contacts have given back " << c.created
      << " J more than was stored in them (" << c.stored << " J at the start)";
  } else {
    o << "the balance error is " << c.error << " J";
  }
  return {Severity::kWarning, where, o.str() + carriers};
}

}  // namespace manikin::sim::run_detail
