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
#include "run_checks.h"

namespace manikin::sim {

using namespace run_detail;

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
  // Each FE_MODEL as a node set, its quadrilaterals as two triangles each.
  for (const FeModel& fm : m.fe_models) {
    KinematicsNodeSet ns{fm.path, fm.nnodes, {}};
    for (int el = fm.first_element; el < fm.first_element + fm.nelements; ++el) {
      const std::array<int, 4>& n = m.fe_elements[el].node;
      auto local = [&](int i) { return n[i] - fm.first_node; };
      ns.triangles.push_back({local(0), local(1), local(2)});
      if (n[3] >= 0) ns.triangles.push_back({local(0), local(2), local(3)});
    }
    g.node_sets.push_back(std::move(ns));
  }
  for (const auto& [name, members] : m.surface_groups) {
    KinematicsSurfaceGroup group{name, {}};
    for (int s : members) group.surfaces.push_back(m.surfaces[s].path);
    g.groups.push_back(std::move(group));
  }
  return g;
}

// The raw samples a run keeps for post-processing (RunSimulation) and the post-processing
// itself: the filtered time-history files, the injury criteria, the PEAK and INJURY files.
class Recording {
 public:
  // `rows` and `steps`: how many output rows and steps the run expects (room reserved).
  Recording(const Model& m, size_t rows, size_t steps) : m_(m) {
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
    // Room for the whole run, so that keeping a row does not allocate.
    out_time_.reserve(rows);
    out_step_.reserve(rows);
    if (extended_) step_time_.reserve(steps);
    for (size_t i = 0; i < files_.size(); ++i) {
      if (!files_[i].kept) continue;
      const auto& ch = m.output_files[i].channels;
      for (size_t c = 0; c < ch.size(); ++c)
        (ch[c].extended ? files_[i].step[c] : files_[i].raw[c])
            .reserve(ch[c].extended ? steps : rows);
    }
    for (Slot& slot : slots_) slot.samples.reserve(slot.channel->extended ? steps : rows);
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
      const ComponentResult& r =
          d.loads.component[m.restraints[c.index].first_component + c.component];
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

namespace {

// The files a run writes as it goes (the time histories raw; the filtered columns replace
// them when the run ends).
struct RunFiles {
  std::vector<TimeHistoryWriter> histories;
  JntposWriter jntpos;
  KinematicsWriter kinematics;
};

// The run directory's path of a file name.
struct RunPaths {
  std::string dir;
  std::string operator()(const std::string& name) const {
    return (std::filesystem::path(dir) / name).string();
  }
};

// The log's header: what runs.
void WriteRunHeader(const Model& m, const RunOptions& opt, double t_end, Log& log) {
  log << "manikin-sim: " << opt.deck_path << "\n"
      << "model: " << m.nbody() << " bodies, " << m.njoint() << " joints, " << m.nv
      << " degrees of freedom, " << m.restraints.size() << " restraints ("
      << m.restraint_components.size() << " characteristics), " << m.surfaces.size()
      << " surfaces, " << m.contacts.size() << " contacts (" << m.contact_pairs.size()
      << " candidate pairs), " << m.sensors.size() << " sensors, " << m.switches.size()
      << " switches\n"
      << "analysis: t = " << m.time_start << " .. " << t_end << " s, step " << m.time_step << " s, "
      << (m.runge_kutta ? "RUNGE_KUTTA" : "EULER") << "\n";
  for (const std::string& r : opt.remarks) log << r << "\n";
}

// Opens the time histories, the JNTPOS and the kinematics file; "" or the first error.
std::string OpenRunFiles(const Model& m, const RunOptions& opt, const RunPaths& path, RunFiles& f,
                         std::vector<std::string>& files) {
  const std::string& base = m.run_name;
  f.histories.resize(m.output_files.size());
  for (size_t i = 0; i < m.output_files.size(); ++i) {
    // Written raw during the run (the filter row says NONE); the filtered columns replace
    // them when the run ends (PostProcess).
    std::vector<TimeHistoryColumn> cols;
    for (const Channel& c : m.output_files[i].channels) {
      cols.push_back(c.column);
      cols.back().filter = "NONE";
    }
    const std::string err = f.histories[i].Open(path(m.output_files[i].file_name()), cols);
    if (!err.empty()) return err;
    files.push_back(m.output_files[i].file_name());
  }
  if (std::string err = f.jntpos.Open(path(base + ".jntpos")); !err.empty()) return err;
  files.push_back(base + ".jntpos");
  if (std::string err = f.kinematics.Open(path(base + ".kin.h5"), opt.deck_path, base, Geometry(m));
      !err.empty())
    return err;
  files.push_back(base + ".kin.h5");
  return "";
}

// How many samples a grid of `step` [s] (the time step when 0) puts from the start to
// `t_end` [s]: room to reserve, at most 2^22.
size_t ExpectedCount(const Model& m, double t_end, double step) {
  const double h = step > 0 ? step : m.time_step;
  const double n = (t_end - m.time_start) / h + 2.0;
  return n > 0 && std::isfinite(n) ? static_cast<size_t>(std::min(n, 4194304.0)) : 0;
}

// What a run records at its output and animation times, and at every step for the
// EXTENDED_SAMPLING channels, into the files and the Recording kept for post-processing.
class RunRecorder {
 public:
  // `t_end` [s]: where the run is to end (room for its rows is reserved).
  RunRecorder(const Model& m, RunFiles& files, double t_end)
      : m_(m),
        files_(files),
        poses_(m.nbody()),
        nodes_(m.fe_nodes.size()),
        dof_stamp_(3 * m.njoint(), -1),
        dof_values_(3 * m.njoint()),
        constraint_stamp_(2 * m.njoint(), -1),
        constraint_load_(2 * m.njoint(), Vector6d::Zero()),
        rec_(m, ExpectedCount(m, t_end, m.output_step), ExpectedCount(m, t_end, m.time_step)),
        last_flush_(std::chrono::steady_clock::now()) {}

  // The poses into the kinematics file and the joints into the JNTPOS file.
  std::string WriteKinematics(const State& s, const Data& d) {
    for (BodyIndex b = 0; b < m_.nbody(); ++b)
      poses_[b] = Pose(m_.body_X_link[b] * d.kin.X_link_world[m_.body_link[b]]);
    // The facet nodes, in the order of the FE models (the file's node sets).
    for (size_t i = 0; i < m_.fe_nodes.size(); ++i) {
      const FeNode& n = m_.fe_nodes[i];
      Eigen::Vector3d x = n.p_L;
      if (n.link != kWorld) {
        const SpatialTransform& X = d.kin.X_link_world[n.link];
        x = X.r + X.E.transpose() * n.p_L;
      }
      nodes_[i] = {x.x(), x.y(), x.z()};
    }
    if (std::string err = files_.kinematics.Append(s.time, poses_, nodes_); !err.empty())
      return err;
    // The JNTPOS file follows the animation grid: a settling run is imported from its last
    // frame (or the one nearest a time), which needs no finer grid than the pictures. The
    // frame's joints, types and names are built once; each frame sets the values.
    if (jntpos_joint_.empty()) {
      jntpos_.joints = CalcJntposJoints(m_, s);
      for (JointIndex j = 0; j < m_.njoint(); ++j)
        if (!JointDofNames(m_.joint_type[j]).empty()) jntpos_joint_.push_back(j);
    } else {
      for (size_t k = 0; k < jntpos_joint_.size(); ++k) {
        CalcJointDofs(m_, s.q, s.v, jntpos_joint_[k], x_, nullptr);
        auto& dofs = jntpos_.joints[k].dofs;
        for (size_t i = 0; i < dofs.size(); ++i) dofs[i].second = x_[i];
      }
    }
    jntpos_.time = s.time;
    if (std::string err = files_.jntpos.Append(jntpos_); !err.empty()) return err;
    return FlushWhenDue();
  }

  // One row of every time-history file, and the criteria's inputs, at an output time.
  std::string Record(const State& s, const Data& d) {
    ++stamp_;
    rec_.BeginOutputRow(s.time);
    for (size_t i = 0; i < m_.output_files.size(); ++i) {
      row_.clear();
      for (const Channel& c : m_.output_files[i].channels) row_.push_back(Value(s, d, c));
      rec_.KeepFileRow(i, row_);
      if (std::string err = files_.histories[i].Append(s.time, row_); !err.empty()) return err;
    }
    rec_.KeepInjuryRow([&](const Channel& c) { return Value(s, d, c); }, false);
    return FlushWhenDue();
  }

  // The rows and frames reach the files in large blocks; at least once a second (wall
  // time) the time histories and the kinematics file are flushed, so that a run that dies
  // leaves its rows and frames up to about a second ago.
  std::string FlushWhenDue() {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_flush_ < std::chrono::seconds(1)) return "";
    last_flush_ = now;
    for (TimeHistoryWriter& h : files_.histories) {
      if (std::string err = h.Flush(); !err.empty()) return err;
    }
    return files_.kinematics.Flush();
  }

  // The EXTENDED_SAMPLING channels at every step.
  void RecordStep(const State& s, const Data& d) {
    if (!rec_.has_extended()) return;
    ++stamp_;
    rec_.BeginStep(s.time);
    rec_.KeepExtended([&](const Channel& c) { return Value(s, d, c); });
  }

  Recording& recording() { return rec_; }

 private:
  // A channel's value; a joint's D/R values, rates or accelerations are computed once per
  // record for all its columns (a joint with three DOFs has three columns per signal).
  double Value(const State& s, const Data& d, const Channel& c) {
    // A joint's constraint wrench, computed once per record for all its columns.
    if (c.source == ChannelSource::kProbe &&
        m_.probes[c.index].kind == SensorKind::kJointConstraint) {
      const Sensor& sn = m_.probes[c.index];
      const int key = 2 * sn.joint + (sn.child_side ? 1 : 0);
      if (constraint_stamp_[key] != stamp_) {
        constraint_stamp_[key] = stamp_;
        constraint_load_[key] = CalcJointConstraintLoad(m_, s, d, sn.joint, sn.child_side);
      }
      return CalcJointConstraintSignal(sn, constraint_load_[key]);
    }
    if (c.source != ChannelSource::kJointDof) return CalcChannelValue(m_, s, d, c);
    const int key = 3 * c.index + c.sub;
    if (dof_stamp_[key] != stamp_) {
      dof_stamp_[key] = stamp_;
      if (c.sub == 2)
        CalcJointDofAccelerations(m_, s.q, s.v, d.qdd, c.index, dof_values_[key]);
      else
        CalcJointDofs(m_, s.q, s.v, c.index, x_, &xd_), dof_values_[key] = c.sub == 0 ? x_ : xd_;
    }
    return dof_values_[key][c.component];
  }

  const Model& m_;
  RunFiles& files_;
  std::vector<double> row_;
  std::vector<KinematicsPose> poses_;
  std::vector<std::array<double, 3>> nodes_;  // facet node positions of a frame
  std::vector<int> dof_stamp_;
  std::vector<std::vector<double>> dof_values_;
  std::vector<double> x_, xd_;
  std::vector<int> constraint_stamp_;      // (2 njoint) the record of constraint_load_
  std::vector<Vector6d> constraint_load_;  // (2 njoint) [N*m; N] per joint and side
  JntposFrame jntpos_;                     // the JNTPOS frame, its values set per frame
  std::vector<JointIndex> jntpos_joint_;   // the joint of each of jntpos_.joints
  int stamp_ = 0;
  Recording rec_;
  std::chrono::steady_clock::time_point last_flush_;  // of the time histories and kinematics
};

// Initial contacts: every pair's distance in the CSV, the pairs at or below contact in the
// log, a warning for each pair that starts too deep; U0 into the summary.
void ReportInitialContacts(const Model& m, const Data& d, const RunPaths& path, Log& log,
                           RunSummary& sum) {
  sum.initial_contacts = CalcContactPairDistances(m, d.kin);
  sum.stored_initial = CalcStoredEnergy(m, d, sum.initial_contacts);
  if (m.contact_pairs.empty()) return;
  const std::string csv = m.run_name + ".contact_init.csv";
  if (std::string err = WriteFileAtomically(path(csv), FormatContactInit(m, sum.initial_contacts));
      !err.empty()) {
    log << "warning: " << err << "\n";
  } else {
    sum.files.push_back(csv);
  }
  log << DescribeInitialContacts(m, sum.initial_contacts, csv, sum.warnings);
}

// The energy terms tracked over the output times.
struct EnergyTracker {
  double kinetic_max = 0.0;      // [J]
  double potential_swing = 0.0;  // [J] max |V - V0|
};

// The energy check at an output time (run.h): warned about once; a balance off by more
// than half of the energy scale is a blow-up, described in the returned string.
std::string CheckEnergy(const Model& m, State& s, const Data& d, const RunOptions& opt,
                        EnergyTracker& et, RunSummary& sum, Log& log) {
  const Energy e = CalcEnergy(m, d);
  et.kinetic_max = std::max(et.kinetic_max, e.kinetic);
  et.potential_swing = std::max(et.potential_swing, std::abs(e.potential - sum.initial.potential));
  const EnergyCheck check =
      CalcEnergyCheck(sum.initial, sum.stored_initial, e, s, et.potential_swing);
  if (check.failed() && s.energy_warnings++ == 0) {
    sum.warnings.push_back(EnergyWarning(m, d, check, s.time, opt.deck_path));
    log << FormatDiagnostic(sum.warnings.back()) << "\n";
  }
  const double scale = std::max({et.kinetic_max, et.potential_swing, std::abs(s.work_elements),
                                 std::abs(s.work_fields), std::abs(s.work_prescribed), 1.0});
  if (std::isfinite(check.error) && std::abs(check.error) <= 0.5 * scale) return "";
  std::ostringstream o;
  o << "energy blow-up at t = " << s.time << " s: the energy balance is off by " << check.error
    << " J (kinetic " << e.kinetic << " J)" << DescribeEnergyCarriers(m, d)
    << "; an element is too stiff for the time step (see the stability warnings)";
  return o.str();
}

// What happens at the start of a step: released joints and gimbal locks into the log.
void LogStepEvents(const Model& m, const State& s, const Data& d,
                   const std::vector<JointIndex>& released, std::vector<bool>& gimbal_reported,
                   RunSummary& sum, Log& log) {
  for (JointIndex j : released) {
    sum.released.emplace_back(s.time, j);
    log << "t = " << s.time << " s: joint " << m.joint_path[j] << " released\n";
  }
  // A Cardan restraint at gimbal lock keeps a bounded torque; said once per restraint.
  for (int r : d.loads.gimbal_guarded) {
    if (gimbal_reported[r]) continue;
    gimbal_reported[r] = true;
    log << "t = " << s.time << " s: warning: restraint " << m.restraint_path[r] << " ("
        << FormatLoc(m.restraint_loc[r])
        << ") is at gimbal lock (its second Cardan angle within 0.6 degrees of +-90); its torque "
           "is held bounded there\n";
  }
}

// The loop: step, record on the output and animation grids, check the energy, until the
// end time, an interruption or a failure. Returns "" when the end was reached, else why not.
std::string RunLoop(const Model& m, const RunOptions& opt, double t_end, State& s, Data& d,
                    RunRecorder& recorder, RunSummary& sum, Log& log, double& last_animated) {
  const double dt = m.time_step;
  const double per_second =
      std::abs(1.0 / dt - std::round(1.0 / dt)) < 1e-9 / dt ? std::round(1.0 / dt) : 0.0;
  const double out_step = m.output_step > 0 ? m.output_step : dt;
  const double ani_step = m.animation_step > 0 ? m.animation_step : out_step;
  long next_out = 0, next_ani = 0;
  EnergyTracker et{sum.initial.kinetic, 0.0};
  const auto wall0 = std::chrono::steady_clock::now();
  double last_progress = 0.0;
  std::vector<bool> gimbal_reported(m.restraints.size(), false);
  while (true) {
    LogStepEvents(m, s, d, BeginStep(m, s, d), gimbal_reported, sum, log);
    recorder.RecordStep(s, d);
    // Record on the output grid (and the animation grid), within half a step.
    if (s.time >= m.time_start + next_out * out_step - 0.5 * dt) {
      while (m.time_start + next_out * out_step <= s.time + 0.5 * dt) ++next_out;
      if (std::string err = recorder.Record(s, d); !err.empty()) return err;
      if (std::string err = CheckEnergy(m, s, d, opt, et, sum, log); !err.empty()) return err;
    }
    if (s.time >= m.time_start + next_ani * ani_step - 0.5 * dt) {
      while (m.time_start + next_ani * ani_step <= s.time + 0.5 * dt) ++next_ani;
      if (std::string err = recorder.WriteKinematics(s, d); !err.empty()) return err;
      last_animated = s.time;
    }
    if (s.time >= t_end - 0.5 * dt) return "";
    if (opt.interrupt && opt.interrupt->load())
      return "interrupted at t = " + std::to_string(s.time) + " s";
    if (std::string err = FinishStep(m, s, d); !err.empty()) return err;
    ++sum.steps;
    // No drift from summing the step; with a step that divides a second (1e-5 s) the
    // time is steps / (1/dt), the double nearest the decimal time, so files read 0.1681,
    // not 0.16810000000000003.
    s.time = m.time_start +
             (per_second > 0 ? static_cast<double>(sum.steps) / per_second : sum.steps * dt);
    if (opt.progress && (sum.steps & 255) == 0) {
      const double w =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      if (w - last_progress >= 0.2) {
        last_progress = w;
        opt.progress(s.time, t_end, sum.steps, w);
      }
    }
  }
}

// The energy figures of the summary and the log's closing lines.
void WriteRunSummary(const Model& m, const RunOptions& opt, const State& s, RunSummary& sum,
                     Log& log) {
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
    log << "stopped: " << sum.stop_reason << "\n";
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
}

}  // namespace

RunSummary RunSimulation(const Model& m, const RunOptions& opt, std::ostream& out) {
  RunSummary sum;
  std::error_code ec;
  std::filesystem::create_directories(opt.run_dir, ec);
  const RunPaths path{opt.run_dir};
  const std::string& base = m.run_name;
  Log log(out, path(base + ".log"));
  if (!log.ok()) {
    sum.stop_reason = "cannot write the run log in '" + opt.run_dir + "'";
    return sum;
  }
  sum.files.push_back(base + ".log");
  const double t_end = opt.end_time.value_or(m.time_end);
  WriteRunHeader(m, opt, t_end, log);
  RunFiles files;
  if (std::string err = OpenRunFiles(m, opt, path, files, sum.files); !err.empty()) {
    sum.stop_reason = err;
    log << "error: " << err << "\n";
    return sum;
  }

  // The initial state, its energy and contacts; then the loop.
  RunRecorder recorder(m, files, t_end);
  State s = MakeInitialState(m);
  Data d;
  CalcDynamics(m, s, d);
  sum.initial = CalcEnergy(m, d);
  ReportInitialContacts(m, d, path, log, sum);
  const auto wall0 = std::chrono::steady_clock::now();
  auto wall = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  };
  double last_animated = -INFINITY;
  std::string stop = RunLoop(m, opt, t_end, s, d, recorder, sum, log, last_animated);
  sum.completed = stop.empty() && s.time >= t_end - 0.5 * m.time_step;

  // The final posture always ends the JNTPOS and kinematics files (when it is sound).
  if (s.q.allFinite() && s.time > last_animated + 0.5 * m.time_step) {
    CalcDynamics(m, s, d);
    recorder.WriteKinematics(s, d);
  }
  for (auto& h : files.histories) {
    if (std::string err = h.Close(); !err.empty() && stop.empty()) stop = err;
  }
  if (std::string err = files.jntpos.Close(); !err.empty() && stop.empty()) stop = err;
  if (std::string err = files.kinematics.Close(); !err.empty() && stop.empty()) stop = err;

  // Filtering, injury criteria, PEAK and INJURY files.
  const double wall_post = wall();
  std::vector<std::string> log_lines;
  if (std::string err = recorder.recording().PostProcess(path, base, sum.files, log_lines);
      !err.empty() && stop.empty())
    stop = err;
  for (const std::string& line : log_lines) log << line << "\n";
  if (recorder.recording().has_work())
    log << "filtering and criteria: " << Fixed(wall() - wall_post, 3) << " s wall\n";

  // The summary.
  sum.wall_seconds = wall();
  sum.end_time = s.time;
  sum.us_per_step = sum.steps ? 1e6 * sum.wall_seconds / sum.steps : 0.0;
  sum.stop_reason = stop;
  if (s.q.allFinite()) {
    CalcDynamics(m, s, d);
    sum.final = CalcEnergy(m, d);
  }
  WriteRunSummary(m, opt, s, sum, log);
  return sum;
}

}  // namespace manikin::sim
