// The run loop (run.h): step, record, check, report.

#include "manikin/sim/run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>
#include <tuple>

#include "manikin/core/deck_writer.h"
#include "manikin/core/kinematics_file.h"
#include "manikin/core/time_history.h"
#include "manikin/injury/injury.h"
#include "manikin/sim/joint_coordinates.h"

namespace manikin::sim {

namespace {

using injury::CfcFilterOptions;
using injury::EvaluateInjury;
using injury::InjuryOutcome;
using injury::InjurySignal;
using injury::PeakValue;
using injury::Resample;
using injury::WritePeakFiles;

// The filter settings of recorded channels, for injury::FilterChannels.
std::vector<injury::ChannelFilter> FilterSettings(const std::vector<Channel>& channels) {
  std::vector<injury::ChannelFilter> out;
  out.reserve(channels.size());
  for (const Channel& c : channels) out.push_back({c.column, c.cfc, c.resultant_of_previous});
  return out;
}

std::vector<std::vector<double>> FilterChannels(const std::vector<Channel>& channels,
                                                const std::vector<std::vector<double>>& raw,
                                                std::span<const double> time,
                                                const CfcFilterOptions& options) {
  return injury::FilterChannels(FilterSettings(channels), raw, time, options);
}

// Writes every line to the log file and to the caller's stream.
class Log {
 public:
  Log(std::ostream& out, const std::string& path) : out_(out), file_(path) {}
  template <typename T>
  Log& operator<<(const T& x) {
    out_ << x;
    if (file_) file_ << x;
    return *this;
  }
  void Flush() {
    out_.flush();
    if (file_) file_.flush();
  }
  bool ok() const { return static_cast<bool>(file_); }

 private:
  std::ostream& out_;
  std::ofstream file_;
};

KinematicsPose Pose(const SpatialTransform& X_BW) {
  KinematicsPose p;
  const Eigen::Quaterniond q(X_BW.R());
  p.p = {X_BW.r.x(), X_BW.r.y(), X_BW.r.z()};
  p.q = {q.w(), q.x(), q.y(), q.z()};
  return p;
}

KinematicsPose Pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  return Pose(SpatialTransform::FromPose(R, p));
}

KinematicsGeometry Geometry(const Model& m) {
  KinematicsGeometry g;
  for (BodyIndex b = 0; b < m.nbody(); ++b) g.bodies.push_back({m.body_path[b], m.body_system[b]});
  for (const Surface& s : m.surfaces) {
    const int body = s.frame.body;
    switch (s.kind) {
      case SurfaceKind::kEllipsoid:
        g.ellipsoids.push_back({s.path,
                                body,
                                Pose(s.R_BS, s.p_BS),
                                {s.semi_axes.x(), s.semi_axes.y(), s.semi_axes.z()},
                                s.degree});
        break;
      case SurfaceKind::kPlane: {
        KinematicsPlane p{s.path, body, {}};
        for (int k = 0; k < 3; ++k)
          p.points[k] = {s.points_B[k].x(), s.points_B[k].y(), s.points_B[k].z()};
        g.planes.push_back(p);
        break;
      }
      case SurfaceKind::kCylinder:
        g.cylinders.push_back({s.path, body, Pose(s.R_BS, s.p_BS), s.radius, s.length});
        break;
    }
  }
  for (const auto& [name, members] : m.surface_groups) {
    KinematicsSurfaceGroup group{name, {}};
    for (int s : members) group.surfaces.push_back(m.surfaces[s].path);
    g.groups.push_back(std::move(group));
  }
  return g;
}

std::string Fixed(double v, int digits) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return o.str();
}

// The raw samples a run keeps for post-processing (RunSimulation) and the post-processing
// itself: the filtered time-history files, the injury criteria, the PEAK and INJURY files.
class Recording {
 public:
  explicit Recording(const Model& m) : m_(m) {
    files_.resize(m.output_files.size());
    for (size_t i = 0; i < m.output_files.size(); ++i) {
      const auto& ch = m.output_files[i].channels;
      const bool filtered =
          std::any_of(ch.begin(), ch.end(), [](const Channel& c) { return c.cfc > 0; });
      if (!filtered) continue;
      files_[i].kept = true;
      files_[i].raw.resize(ch.size());
      files_[i].step.resize(ch.size());
      for (const Channel& c : ch) extended_ |= c.extended;
    }
    // Criteria that read the same signal share its samples.
    std::map<std::tuple<int, int, int, int, bool>, size_t> slot_of;
    slot_.resize(m.injuries.size());
    for (size_t j = 0; j < m.injuries.size(); ++j) {
      for (const auto& input : m.injuries[j].inputs) {
        slot_[j].emplace_back();
        for (const Channel& c : input) {
          extended_ |= c.extended;
          const auto key =
              std::make_tuple(static_cast<int>(c.source), c.index, c.component, c.sub, c.extended);
          auto it = slot_of.find(key);
          if (it == slot_of.end()) {
            it = slot_of.emplace(key, slots_.size()).first;
            slots_.push_back({&c, {}});
          }
          slot_[j].back().push_back(it->second);
        }
      }
    }
  }

  bool has_extended() const { return extended_; }
  bool has_work() const {
    return !m_.injuries.empty() ||
           std::any_of(files_.begin(), files_.end(), [](const FileSamples& f) { return f.kept; });
  }

  void BeginOutputRow(double t) {
    out_time_.push_back(t);
    out_step_.push_back(step_time_.empty() ? 0 : step_time_.size() - 1);
  }
  void BeginStep(double t) { step_time_.push_back(t); }

  void KeepFileRow(size_t file, const std::vector<double>& row) {
    if (!files_[file].kept) return;
    for (size_t c = 0; c < row.size(); ++c) files_[file].raw[c].push_back(row[c]);
  }

  // The injury inputs at an output row (extended = false) or the extended channels of files
  // and injuries at a step.
  template <typename ValueFn>
  void KeepInjuryRow(ValueFn&& value, bool extended) {
    for (Slot& s : slots_) {
      if (s.channel->extended == extended) s.samples.push_back(value(*s.channel));
    }
  }
  template <typename ValueFn>
  void KeepExtended(ValueFn&& value) {
    for (size_t i = 0; i < files_.size(); ++i) {
      if (!files_[i].kept) continue;
      const auto& ch = m_.output_files[i].channels;
      for (size_t c = 0; c < ch.size(); ++c) {
        if (ch[c].extended) files_[i].step[c].push_back(value(ch[c]));
      }
    }
    KeepInjuryRow(value, true);
  }

  // Writes the filtered files over the raw ones, then the PEAK and INJURY files. Returns
  // "" or the first write failure; what could not be evaluated goes to `log` as warnings.
  template <typename PathFn>
  std::string PostProcess(PathFn&& path, const std::string& base, std::vector<std::string>& files,
                          std::vector<std::string>& log) {
    const CfcFilterOptions options{.padding_time = m_.padding_time};
    std::string failure;
    for (size_t i = 0; i < files_.size(); ++i) {
      if (!files_[i].kept || out_time_.empty()) continue;
      const OutputFileSpec& spec = m_.output_files[i];
      TimeHistory h;
      h.time = out_time_;
      for (const Channel& c : spec.channels) h.columns.push_back(c.column);
      try {
        h.values = Filtered(spec.channels, files_[i].raw, files_[i].step, options);
      } catch (const std::invalid_argument& e) {
        log.push_back("warning: " + spec.file_name() + " is left unfiltered: " + e.what());
        continue;
      }
      // Written whole under a temporary name and renamed over the raw file.
      if (std::string err = WriteTimeHistory(path(spec.file_name()), h);
          !err.empty() && failure.empty()) {
        failure = "cannot write the filtered " + spec.file_name() + ": " + err;
      }
    }
    if (m_.injuries.empty()) return failure;

    std::vector<PeakValue> peaks;
    int load_cells = 0;
    TimeHistory injury_file;
    injury_file.time = out_time_;
    for (size_t j = 0; j < m_.injuries.size(); ++j) {
      const Injury& inj = m_.injuries[j];
      try {
        std::vector<InjurySignal> signals;
        for (size_t k = 0; k < inj.inputs.size(); ++k) {
          const std::vector<Channel>& ch = inj.inputs[k];
          InjurySignal sig{inj.input_names[k],
                           ch.front().column.filter,
                           ch.front().column.unit,
                           ch.front().extended ? step_time_ : out_time_,
                           {}};
          std::vector<std::vector<double>> raw;
          for (size_t slot : slot_[j][k]) raw.push_back(slots_[slot].samples);
          sig.channels = FilterChannels(ch, raw, sig.time, options);
          signals.push_back(std::move(sig));
        }
        InjuryOutcome o = EvaluateInjury(inj, signals);
        for (size_t c = 0; c < o.columns.size(); ++c) {
          injury_file.columns.push_back(o.columns[c]);
          injury_file.values.push_back(o.time == out_time_
                                           ? std::move(o.histories[c])
                                           : Resample(o.time, o.histories[c], out_time_));
        }
        // The log names the criteria; the load-cell peaks are many and stay in the files.
        if (inj.kind != InjuryKind::kLoadCell) {
          std::ostringstream line;
          line << std::setprecision(6) << "injury: " << o.peak.criterion << " = " << o.peak.value
               << (o.peak.unit == "-" ? "" : " " + o.peak.unit);
          if (o.peak.has_times && o.peak.t1 == o.peak.t2) line << " at t = " << o.peak.t1 << " s";
          if (o.peak.has_times && o.peak.t1 != o.peak.t2)
            line << " over t = " << o.peak.t1 << " .. " << o.peak.t2 << " s";
          log.push_back(line.str());
        } else {
          ++load_cells;
        }
        peaks.push_back(std::move(o.peak));
      } catch (const std::invalid_argument& e) {
        PeakValue p{.criterion = inj.name,
                    .element = inj.element,
                    .value = std::nan(""),
                    .has_times = false};
        p.note = std::string("not evaluated: ") + e.what();
        log.push_back("warning: " + FormatLoc(inj.loc) + ": " + p.note);
        peaks.push_back(std::move(p));
      }
    }
    if (load_cells > 0) {
      log.push_back("injury: " + std::to_string(load_cells) + " load-cell peaks in " + base +
                    ".peak, their signals in " + base + ".injury.csv");
    }
    const std::string title =
        base + ", " + std::to_string(out_time_.size()) + " output times" +
        (out_time_.empty() ? "" : " to t = " + FormatRoundTrip(out_time_.back()) + " s");
    if (std::string err =
            WritePeakFiles(path(base + ".peak"), path(base + ".peak.csv"), title, peaks);
        !err.empty()) {
      if (failure.empty()) failure = err;
    } else {
      files.push_back(base + ".peak");
      files.push_back(base + ".peak.csv");
    }
    if (!injury_file.columns.empty() && !out_time_.empty()) {
      if (std::string err = WriteTimeHistory(path(base + ".injury.csv"), injury_file);
          !err.empty()) {
        if (failure.empty()) failure = err;
      } else {
        files.push_back(base + ".injury.csv");
      }
    }
    return failure;
  }

 private:
  struct FileSamples {
    bool kept = false;
    std::vector<std::vector<double>> raw;   // per channel, at the output times
    std::vector<std::vector<double>> step;  // per extended channel, at every step
  };

  // A file's channels filtered, each on its own grid, and brought to the output times.
  std::vector<std::vector<double>> Filtered(const std::vector<Channel>& ch,
                                            const std::vector<std::vector<double>>& raw,
                                            const std::vector<std::vector<double>>& step,
                                            const CfcFilterOptions& options) const {
    std::vector<Channel> at_out, at_step;
    std::vector<std::vector<double>> raw_out, raw_step;
    std::vector<size_t> where(ch.size());
    for (size_t c = 0; c < ch.size(); ++c) {
      if (ch[c].extended) {
        where[c] = at_step.size();
        at_step.push_back(ch[c]);
        raw_step.push_back(step[c]);
      } else {
        where[c] = at_out.size();
        at_out.push_back(ch[c]);
        raw_out.push_back(raw[c]);
      }
    }
    const auto f_out = FilterChannels(at_out, raw_out, out_time_, options);
    const auto f_step = at_step.empty() ? std::vector<std::vector<double>>{}
                                        : FilterChannels(at_step, raw_step, step_time_, options);
    std::vector<std::vector<double>> values(ch.size());
    for (size_t c = 0; c < ch.size(); ++c) {
      if (!ch[c].extended) {
        values[c] = f_out[where[c]];
        continue;
      }
      values[c].resize(out_time_.size());
      for (size_t r = 0; r < out_time_.size(); ++r) values[c][r] = f_step[where[c]][out_step_[r]];
    }
    return values;
  }

  const Model& m_;
  bool extended_ = false;
  std::vector<FileSamples> files_;
  struct Slot {
    const Channel* channel;
    std::vector<double> samples;
  };
  std::vector<Slot> slots_;                             // one per distinct signal the criteria read
  std::vector<std::vector<std::vector<size_t>>> slot_;  // [injury][input][channel] -> slots_
  std::vector<double> out_time_, step_time_;
  std::vector<size_t> out_step_;  // the step (index into step_time_) of each output row
};

// ---- Initial contacts and the energy check (run.h).

// The integral of a piecewise-linear function from 0 to d (exact: trapezoids between the
// breakpoints that lie in between); negative for d < 0 when f keeps its sign.
double IntegralFromZero(const PiecewiseLinear& f, double d) {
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
    for (size_t c = 0; c < rs.components.size(); ++c) {
      const std::optional<PiecewiseLinear>& f = rs.components[c].characteristic.load_function;
      if (!f) continue;
      const ComponentResult& res = d.loads.restraint[r][c];
      const double f0 = f->Evaluate(res.deflection);
      const double factor = f0 != 0.0 ? res.load.elastic / f0 : 1.0;
      u += factor * IntegralFromZero(*f, res.deflection);
    }
  }
  for (const PairDistance& p : pairs) {
    const ContactPair& cp = m.contact_pairs[p.pair];
    if (p.proximity != PairProximity::kTouching || m.contacts[cp.contact].correct_initial) continue;
    if (cp.characteristic.load_function)
      u += IntegralFromZero(*cp.characteristic.load_function, -p.distance);
  }
  return u;
}

const char* ProximityName(const Model& m, const PairDistance& p) {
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
std::string SurfaceBody(const Model& m, int sf) {
  const int b = m.surfaces[sf].frame.body;
  return b < 0 ? std::string("REF_SPACE") : m.body_path[b];
}

// "'Ball_ell' (body 'Ball', deck.xml:10)"
std::string DescribeSurface(const Model& m, int sf) {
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
Diagnostic InitialPenetrationWarning(const Model& m, const PairDistance& p) {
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

// The energy check at one output time (run.h): the balance error e, the energy created c
// and the work done W.
struct EnergyCheck {
  double error = 0.0;      // [J] e
  double created = 0.0;    // [J] c
  double work_done = 0.0;  // [J] W
  double stored = 0.0;     // [J] U0
  bool failed() const {
    return std::max(std::abs(error), created) >
           kEnergyWarningFraction * std::max(work_done, kEnergyWarningFloor);
  }
};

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

}  // namespace

double CalcChannelValue(const Model& m, const State& s, const Data& d, const Channel& c) {
  switch (c.source) {
    case ChannelSource::kProbe:
      return CalcSensorValue(m, s, d, m.probes[c.index]);
    case ChannelSource::kJointDof: {
      std::vector<double> x, xd;
      if (c.sub == 2) {
        CalcJointDofAccelerations(m, s.q, s.v, d.qdd, c.index, x);
        return x[c.component];
      }
      CalcJointDofs(m, s.q, s.v, c.index, x, &xd);
      return c.sub == 0 ? x[c.component] : xd[c.component];
    }
    case ChannelSource::kRestraint: {
      const ComponentResult& r = d.loads.restraint[c.index][c.component];
      switch (c.sub) {
        case 0:
          return r.deflection;
        case 1:
          return r.rate;
        case 2:
          return r.load.total;
        case 3:
          return r.load.elastic;
        case 4:
          return r.load.damping;
        default:
          return r.load.friction;
      }
    }
    case ChannelSource::kSensor:
      return d.sensor[c.index];
    case ChannelSource::kSwitch:
      return s.switch_on[c.index] ? 1.0 : 0.0;
    case ChannelSource::kContact: {
      const ContactProbe& p = m.contact_probes[c.index];
      if (c.sub == 4) {
        double deepest = 0.0;
        for (int k : p.contacts) deepest = std::max(deepest, d.loads.contact_penetration[k]);
        return deepest;
      }
      Eigen::Vector3d F = Eigen::Vector3d::Zero();
      for (int k : p.contacts) F += d.loads.contact_force[k];
      if (p.axes_body >= 0) {
        const BodyIndex b = p.axes_body;
        F = (m.body_X_link[b] * d.kin.X_link_world[m.body_link[b]]).E * F;
      }
      return c.sub < 3 ? F[c.sub] : F.norm();
    }
  }
  return 0.0;
}

std::vector<JointDofs> CalcJntposJoints(const Model& m, const State& s) {
  std::vector<JointDofs> joints;
  std::vector<double> x;
  for (JointIndex j = 0; j < m.njoint(); ++j) {
    const std::vector<std::string>& names = JointDofNames(m.joint_type[j]);
    if (names.empty()) continue;
    CalcJointDofs(m, s.q, s.v, j, x, nullptr);
    JointDofs jd{m.joint_path[j], std::string(JointTypeName(m.joint_type[j])), {}};
    for (size_t k = 0; k < names.size(); ++k) jd.dofs.emplace_back(names[k], x[k]);
    joints.push_back(std::move(jd));
  }
  return joints;
}

RunSummary RunSimulation(const Model& m, const RunOptions& opt, std::ostream& out) {
  namespace fs = std::filesystem;
  RunSummary sum;
  std::error_code ec;
  fs::create_directories(opt.run_dir, ec);
  const std::string base = m.run_name;
  auto path = [&](const std::string& name) { return (fs::path(opt.run_dir) / name).string(); };
  Log log(out, path(base + ".log"));
  if (!log.ok()) {
    sum.stop_reason = "cannot write the run log in '" + opt.run_dir + "'";
    return sum;
  }
  sum.files.push_back(base + ".log");
  const double t_end = opt.end_time.value_or(m.time_end);
  const double dt = m.time_step;
  const double per_second =
      std::abs(1.0 / dt - std::round(1.0 / dt)) < 1e-9 / dt ? std::round(1.0 / dt) : 0.0;

  // ---- Header: what runs.
  int ncomponents = 0;
  for (const Restraint& r : m.restraints) ncomponents += static_cast<int>(r.components.size());
  log << "manikin-sim: " << opt.deck_path << "\n"
      << "model: " << m.nbody() << " bodies, " << m.njoint() << " joints, " << m.nv
      << " degrees of freedom, " << m.restraints.size() << " restraints (" << ncomponents
      << " characteristics), " << m.surfaces.size() << " surfaces, " << m.contacts.size()
      << " contacts (" << m.contact_pairs.size() << " candidate pairs), " << m.sensors.size()
      << " sensors, " << m.switches.size() << " switches\n"
      << "analysis: t = " << m.time_start << " .. " << t_end << " s, step " << dt << " s, "
      << (m.runge_kutta ? "RUNGE_KUTTA" : "EULER") << "\n";
  for (const std::string& r : opt.remarks) log << r << "\n";

  // ---- Output files.
  std::vector<TimeHistoryWriter> histories(m.output_files.size());
  for (size_t i = 0; i < m.output_files.size(); ++i) {
    // Written raw during the run (the filter row says NONE); the filtered columns replace
    // them when the run ends (PostProcess).
    std::vector<TimeHistoryColumn> cols;
    for (const Channel& c : m.output_files[i].channels) {
      cols.push_back(c.column);
      cols.back().filter = "NONE";
    }
    const std::string err = histories[i].Open(path(m.output_files[i].file_name()), cols);
    if (!err.empty()) {
      sum.stop_reason = err;
      log << "error: " << err << "\n";
      return sum;
    }
    sum.files.push_back(m.output_files[i].file_name());
  }
  JntposWriter jntpos;
  if (const std::string err = jntpos.Open(path(base + ".jntpos")); !err.empty()) {
    sum.stop_reason = err;
    log << "error: " << err << "\n";
    return sum;
  }
  sum.files.push_back(base + ".jntpos");
  KinematicsWriter kinematics;
  if (const std::string err =
          kinematics.Open(path(base + ".kin.h5"), opt.deck_path, base, Geometry(m));
      !err.empty()) {
    sum.stop_reason = err;
    log << "error: " << err << "\n";
    return sum;
  }
  sum.files.push_back(base + ".kin.h5");

  // ---- Recording.
  std::vector<double> row;
  std::vector<KinematicsPose> poses(m.nbody());
  auto write_kinematics = [&](const State& s, const Data& d) {
    for (BodyIndex b = 0; b < m.nbody(); ++b) {
      poses[b] = Pose(m.body_X_link[b] * d.kin.X_link_world[m.body_link[b]]);
    }
    if (std::string err = kinematics.Append(s.time, poses); !err.empty()) return err;
    // The JNTPOS file follows the animation grid: a settling run is imported from its last
    // frame (or the one nearest a time), which needs no finer grid than the pictures.
    return jntpos.Append({s.time, CalcJntposJoints(m, s)});
  };
  // A joint's D/R values, rates or accelerations are computed once per record for all its
  // columns (a joint with three DOFs has three columns per signal).
  std::vector<int> dof_stamp(3 * m.njoint(), -1);
  std::vector<std::vector<double>> dof_values(3 * m.njoint());
  int stamp = 0;
  auto value = [&](const State& s, const Data& d, const Channel& c) {
    if (c.source != ChannelSource::kJointDof) return CalcChannelValue(m, s, d, c);
    const int key = 3 * c.index + c.sub;
    if (dof_stamp[key] != stamp) {
      dof_stamp[key] = stamp;
      std::vector<double> x, xd;
      if (c.sub == 2)
        CalcJointDofAccelerations(m, s.q, s.v, d.qdd, c.index, dof_values[key]);
      else
        CalcJointDofs(m, s.q, s.v, c.index, x, &xd), dof_values[key] = c.sub == 0 ? x : xd;
    }
    return dof_values[key][c.component];
  };
  // Raw samples kept for filtering and the injury criteria: every column of a file that
  // has a filtered channel (the file is rewritten at the end), and every input channel of
  // the criteria; at the output times, or at every step for EXTENDED_SAMPLING channels.
  Recording rec(m);
  auto record = [&](const State& s, const Data& d) -> std::string {
    ++stamp;
    rec.BeginOutputRow(s.time);
    for (size_t i = 0; i < m.output_files.size(); ++i) {
      row.clear();
      for (const Channel& c : m.output_files[i].channels) row.push_back(value(s, d, c));
      rec.KeepFileRow(i, row);
      if (std::string err = histories[i].Append(s.time, row); !err.empty()) return err;
    }
    rec.KeepInjuryRow([&](const Channel& c) { return value(s, d, c); }, false);
    return std::string();
  };
  auto record_step = [&](const State& s, const Data& d) {
    if (!rec.has_extended()) return;
    ++stamp;
    rec.BeginStep(s.time);
    rec.KeepExtended([&](const Channel& c) { return value(s, d, c); });
  };

  // ---- The loop.
  State s = MakeInitialState(m);
  Data d;
  CalcDynamics(m, s, d);
  sum.initial = CalcEnergy(m, d);

  // ---- Initial contacts: every pair's distance in the CSV, the pairs at or below contact
  // in the log, a warning for each pair that starts too deep.
  sum.initial_contacts = CalcContactPairDistances(m, d.kin);
  sum.stored_initial = CalcStoredEnergy(m, d, sum.initial_contacts);
  if (!m.contact_pairs.empty()) {
    const std::string csv = base + ".contact_init.csv";
    if (std::string err =
            WriteFileAtomically(path(csv), FormatContactInit(m, sum.initial_contacts));
        !err.empty()) {
      log << "warning: " << err << "\n";
    } else {
      sum.files.push_back(csv);
    }
    log << DescribeInitialContacts(m, sum.initial_contacts, csv, sum.warnings);
  }
  const double out_step = m.output_step > 0 ? m.output_step : dt;
  const double ani_step = m.animation_step > 0 ? m.animation_step : out_step;
  long next_out = 0, next_ani = 0;
  double last_animated = -INFINITY, kinetic_max = sum.initial.kinetic, potential_swing = 0.0;
  const auto wall0 = std::chrono::steady_clock::now();
  auto wall = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  };
  double last_progress = 0.0;
  std::string stop;
  std::vector<bool> gimbal_reported(m.restraints.size(), false);
  std::vector<std::string> log_lines;
  while (true) {
    for (JointIndex j : BeginStep(m, s, d)) {
      sum.released.emplace_back(s.time, j);
      log << "t = " << s.time << " s: joint " << m.joint_path[j] << " released\n";
    }
    // A Cardan restraint at gimbal lock keeps a bounded torque; said once per restraint.
    for (int r : d.loads.gimbal_guarded) {
      if (gimbal_reported[r]) continue;
      gimbal_reported[r] = true;
      const Restraint& rs = m.restraints[r];
      log << "t = " << s.time << " s: warning: restraint " << rs.path << " (" << rs.loc.file << ":"
          << rs.loc.line
          << ") is at gimbal lock (its second Cardan angle within 0.6 degrees of +-90); its torque "
             "is held "
          << "bounded there\n";
    }
    record_step(s, d);
    // Record on the output grid (and the animation grid), within half a step.
    const bool at_out = s.time >= m.time_start + next_out * out_step - 0.5 * dt;
    const bool at_ani = s.time >= m.time_start + next_ani * ani_step - 0.5 * dt;
    if (at_out) {
      while (m.time_start + next_out * out_step <= s.time + 0.5 * dt) ++next_out;
      if (std::string err = record(s, d); !err.empty()) {
        stop = err;
        break;
      }
      // Energy balance: a run whose energy grows far beyond its work has blown up.
      const Energy e = CalcEnergy(m, d);
      kinetic_max = std::max(kinetic_max, e.kinetic);
      potential_swing = std::max(potential_swing, std::abs(e.potential - sum.initial.potential));
      // The energy check (run.h): counted at every output time, warned about once.
      const EnergyCheck check =
          CalcEnergyCheck(sum.initial, sum.stored_initial, e, s, potential_swing);
      const double error = check.error;
      if (check.failed() && s.energy_warnings++ == 0) {
        sum.warnings.push_back(EnergyWarning(m, d, check, s.time, opt.deck_path));
        log << FormatDiagnostic(sum.warnings.back()) << "\n";
      }
      const double scale = std::max({kinetic_max, potential_swing, std::abs(s.work_elements),
                                     std::abs(s.work_fields), std::abs(s.work_prescribed), 1.0});
      if (!std::isfinite(error) || std::abs(error) > 0.5 * scale) {
        std::ostringstream o;
        o << "energy blow-up at t = " << s.time << " s: the energy balance is off by " << error
          << " J (kinetic " << e.kinetic << " J)" << DescribeEnergyCarriers(m, d)
          << "; an element is too stiff for the time step (see the stability warnings)";
        stop = o.str();
        break;
      }
    }
    if (at_ani) {
      while (m.time_start + next_ani * ani_step <= s.time + 0.5 * dt) ++next_ani;
      if (std::string err = write_kinematics(s, d); !err.empty()) {
        stop = err;
        break;
      }
      last_animated = s.time;
    }
    if (s.time >= t_end - 0.5 * dt) {
      sum.completed = true;
      break;
    }
    if (opt.interrupt && opt.interrupt->load()) {
      stop = "interrupted at t = " + std::to_string(s.time) + " s";
      break;
    }
    if (std::string err = FinishStep(m, s, d); !err.empty()) {
      stop = err;
      break;
    }
    ++sum.steps;
    // No drift from summing the step; with a step that divides a second (1e-5 s) the
    // time is steps / (1/dt), the double nearest the decimal time, so files read 0.1681,
    // not 0.16810000000000003.
    s.time = m.time_start +
             (per_second > 0 ? static_cast<double>(sum.steps) / per_second : sum.steps * dt);
    if (opt.progress && (sum.steps & 255) == 0) {
      const double w = wall();
      if (w - last_progress >= 0.2) {
        last_progress = w;
        opt.progress(s.time, t_end, sum.steps, w);
      }
    }
  }
  // The final posture always ends the JNTPOS and kinematics files (when it is sound).
  if (s.q.allFinite() && s.time > last_animated + 0.5 * dt) {
    CalcDynamics(m, s, d);
    write_kinematics(s, d);
  }
  for (auto& h : histories) {
    if (std::string err = h.Close(); !err.empty() && stop.empty()) stop = err;
  }
  if (std::string err = jntpos.Close(); !err.empty() && stop.empty()) stop = err;
  if (std::string err = kinematics.Close(); !err.empty() && stop.empty()) stop = err;

  // ---- Filtering, injury criteria, PEAK and INJURY files.
  const double wall_post = wall();
  if (std::string err = rec.PostProcess(path, base, sum.files, log_lines);
      !err.empty() && stop.empty())
    stop = err;
  for (const std::string& line : log_lines) log << line << "\n";
  if (rec.has_work())
    log << "filtering and criteria: " << Fixed(wall() - wall_post, 3) << " s wall\n";

  // ---- Summary.
  sum.wall_seconds = wall();
  sum.end_time = s.time;
  sum.us_per_step = sum.steps ? 1e6 * sum.wall_seconds / sum.steps : 0.0;
  sum.stop_reason = stop;
  if (s.q.allFinite()) {
    CalcDynamics(m, s, d);
    sum.final = CalcEnergy(m, d);
  }
  sum.work_elements = s.work_elements;
  sum.work_dissipated = s.work_dissipated;
  sum.work_fields = s.work_fields;
  sum.work_prescribed = s.work_prescribed;
  sum.energy_warnings = s.energy_warnings;
  sum.energy_error = (sum.final.kinetic + sum.final.potential) -
                     (sum.initial.kinetic + sum.initial.potential) - sum.work_elements -
                     sum.work_fields - sum.work_prescribed;
  if (!m.joint_state_changes.empty()) {
    log << "released joints: " << sum.released.size();
    for (const auto& [t, j] : sum.released) log << " " << m.joint_name[j] << "@" << t;
    log << "\n";
  }
  if (sum.completed)
    log << "completed at t = " << s.time << " s\n";
  else
    log << "stopped: " << stop << "\n";
  log << "steps: " << sum.steps << ", wall time " << Fixed(sum.wall_seconds, 3) << " s, "
      << Fixed(sum.us_per_step, 2) << " us per step\n"
      << "energy [J]: kinetic " << sum.initial.kinetic << " -> " << sum.final.kinetic
      << ", potential " << sum.initial.potential << " -> " << sum.final.potential
      << ", elastic in restraints and contacts at the start " << sum.stored_initial << "\n"
      << "work [J]: restraints and contacts " << sum.work_elements << " (damping and friction "
      << sum.work_dissipated << "), time-varying fields " << sum.work_fields
      << ", prescribed motion " << sum.work_prescribed << "\n"
      << "energy balance error: " << sum.energy_error << " J\n";
  if (sum.energy_warnings > 0) {
    log << "energy check: off by more than " << 100.0 * kEnergyWarningFraction
        << " % of the work done at " << sum.energy_warnings
        << " output times (the first is warned about above)\n";
  }
  log << "files in " << opt.run_dir << ":";
  for (const std::string& f : sum.files) log << " " << f;
  log << "\n";
  log.Flush();
  return sum;
}

}  // namespace manikin::sim
