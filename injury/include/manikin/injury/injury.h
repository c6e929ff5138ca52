#pragma once
// After a run, or on any recorded signals: SAE J211 filtering of channels, the deck's
// INJURY.* criteria, and the PEAK and INJURY files (docs/file-formats.md, "Peak values",
// "Injury file"; docs/theory/injury.md). The same evaluation serves manikin-sim and
// manikin-injury, so a criterion computed on test data and on a simulation run is one
// implementation.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "manikin/core/diagnostics.h"
#include "manikin/core/time_history.h"
#include "manikin/injury/filter.h"

namespace manikin::injury {

inline constexpr double kStandardGravity =
    9.80665;  // [m/s^2] ISO 80000-3; 1 g for HIC and the 3 ms criteria

enum class InjuryKind {
  kHic,
  kContiguous3ms,
  kCumulative3ms,
  kVc,
  kLoadCell,
  kNij,
  kNkm,
  kNic,
  kFnic,
  kCti,
  kFfc
};

// One injury criterion as an INJURY.* element or manikin-injury's command line gives it:
// which criterion, its parameters, and the names of the signals it reads (in the order
// EvaluateInjury takes them).
struct Criterion {
  std::string name;
  std::string element;  // "INJURY.HIC", ...
  SourceLoc loc;
  InjuryKind kind = InjuryKind::kHic;
  std::vector<std::string> input_names;  // the OUTPUT_* elements' names
  int component = 3;                     // LOAD_CELL: 0..3 X Y Z R
  std::string option;                    // NIJ/NKM LOAD_CASE, FNIC COMPONENT
  std::string table_key;                 // INTERCEPTS or LIMIT_CURVE
  double window = 0.036;                 // [s] HIC
  double chest_depth = 0.0;              // [m] VC
  double scale = 1.0;                    // [-] VC
  double deform_const = 1.0;             // [-] VC
  double condyle_offset = 0.0;           // [m] NIJ, NKM, FNIC
  double time_end = 0.0;                 // [s] NIC (0: the whole run)
  double length = 0.2;                   // [m] NIC
};

// The filter of one recorded channel: its column (for messages), its SAE J211 class (0:
// unfiltered), and whether it is the resultant of the three channels before it.
struct ChannelFilter {
  TimeHistoryColumn column;
  int cfc = 0;
  bool resultant_of_previous = false;
};

// x sampled at the times `from`, linearly interpolated at the times `to` (exact where a
// time of `to` is one of `from`; held constant beyond the ends).
std::vector<double> Resample(std::span<const double> from, std::span<const double> x,
                             std::span<const double> to);

// Filters a list of channels recorded on one grid (`time`, uniform): each channel with
// cfc > 0 through FilterCfc, then every resultant channel (resultant_of_previous) replaced
// by the norm of its three (filtered) components. Other unfiltered channels are copied. Throws
// std::invalid_argument when a filtered channel's grid is not uniform or too coarse for its
// class, naming the channel.
std::vector<std::vector<double>> FilterChannels(const std::vector<ChannelFilter>& channels,
                                                const std::vector<std::vector<double>>& raw,
                                                std::span<const double> time,
                                                const CfcFilterOptions& options);

// One signal an injury criterion reads, filtered: its sample times [s] and its channels
// (vector outputs: X Y Z R; a distance: one channel).
struct InjurySignal {
  std::string name;    // the output's name (or the CSV columns')
  std::string filter;  // "CFC1000", "NONE", ...
  std::string unit;    // of the channels, e.g. "N"
  std::vector<double> time;
  std::vector<std::vector<double>> channels;
};

// One row of the PEAK file.
struct PeakValue {
  std::string criterion;  // the INJURY element's NAME, e.g. HIC15_inj
  std::string element;    // e.g. INJURY.HIC
  double value = 0.0;
  std::string unit;  // "-", "g", "m/s", "N", "m^2/s^2"
  double t1 = 0.0;   // [s] where the criterion has an interval or a time
  double t2 = 0.0;   // [s]
  bool has_times = true;
  std::string inputs;  // the signals it read, with their filters
  std::string note;    // e.g. the duration of a time-at-level maximum, the limit curve
};

// What one criterion produced: its PEAK row and the time histories it reports (INJURY
// file), on the time axis of its first input.
struct InjuryOutcome {
  PeakValue peak;
  std::vector<double> time;  // [s] of the histories
  std::vector<TimeHistoryColumn> columns;
  std::vector<std::vector<double>> histories;
};

// Fills in the table row a criterion uses when `injury.table_key` is empty (Nij and CTI:
// hybrid3_50m; Nkm: human_50m; FNIC: R94's tension, shear or extension-moment curve by
// `option`; FFC: R94's femur curve) and checks that the row exists. Throws
// std::invalid_argument naming the known rows when it does not. Criteria without a table
// are left alone.
void ResolveTableKey(Criterion& injury);

// Evaluates `injury` on its filtered inputs (as many as Injury::inputs describes, in that
// order). Throws std::invalid_argument with the criterion's name when the signals do not
// suit it (too short for a window, not uniform, not finite).
InjuryOutcome EvaluateInjury(const Criterion& injury, const std::vector<InjurySignal>& inputs);

// The PEAK file: readable text (<run>.peak) and CSV (<run>.peak.csv). `title` is the
// run's or the input file's name. Each is written to a temporary file and renamed, so a
// failed write leaves no half file. Returns "" or what failed.
std::string WritePeakFiles(const std::string& text_path, const std::string& csv_path,
                           const std::string& title, const std::vector<PeakValue>& peaks);

// The PEAK CSV as text (what WritePeakFiles writes to csv_path).
std::string FormatPeakCsv(const std::string& title, const std::vector<PeakValue>& peaks);

// The readable PEAK text (what WritePeakFiles writes to text_path).
std::string FormatPeakText(const std::string& title, const std::vector<PeakValue>& peaks);

// Signals from a file that need not come from Manikin (manikin-injury): a Manikin
// time-history file (columns named "signal:component", or "signal" when the component is
// empty), or a plain CSV: '#' comment lines, one header row of column names, optionally a
// second row of units (recognised by a first cell that is not a number), then rows of
// numbers; the delimiter is ',' or, when the header has none, ';' or a tab. Times are the
// column `time_column` ("" for the first column).
struct SignalTable {
  std::string path;
  std::vector<std::string> names;  // of the data columns (time excluded)
  std::vector<std::string> units;  // "" when the file gives none
  std::string time_unit;           // of the time column; "" when the file gives none
  int units_line = 0;              // line of the units row (0: none)
  std::vector<double> time;        // as in the file (no unit conversion)
  std::vector<std::vector<double>> columns;
  // Index of the column called `name`, or of the N-th data column for "#N" (1-based);
  // nullopt when there is none.
  std::optional<size_t> FindColumn(const std::string& name) const;
  // The column names for a message: the first twelve, and how many there are in all.
  std::string ColumnList() const;
};
// Reads a signal file, reporting the first problem as a diagnostic with the file, the line and
// (for a cell) the column: a cell that is not a finite number, a row with another number of
// cells than the header, times that do not increase, no data rows. nullopt after an error.
std::optional<SignalTable> ReadSignalTable(const std::string& path, Diagnostics& diag,
                                           const std::string& time_column = "");
std::optional<SignalTable> ParseSignalTable(const std::string& text, const std::string& path,
                                            Diagnostics& diag, const std::string& time_column = "");

// The physical quantities of a signal file's columns, and the unit spellings known for each
// (manikin-injury's --*-unit options and a file's units row): s, ms; m/s^2, g, mm/ms^2;
// m, mm; N, kN; N*m, N*mm, kN*m — each also in the usual other spellings (m/s2, m/s², G,
// Nm, N.m, N·m, Nmm, ...).
enum class Quantity { kTime, kAcceleration, kLength, kForce, kMoment };
// The factor that takes a value in `unit` to SI, or nullopt when `unit` is not a unit of `q`
// it knows.
std::optional<double> UnitFactorToSi(Quantity q, const std::string& unit);
// "s, ms" and so on: the main spellings of q's units, for messages.
std::string KnownUnits(Quantity q);
// The factor to SI of the time column (column == SIZE_MAX) or a data column of `table` as
// a `q`: the units row's unit when the file has one, else `option_unit` (the tool's
// --*-unit value, "" when not given), else SI. Reports (and returns nullopt) a unit it does
// not know, at the units row's line, and `option_unit` when it is given and differs from the
// file's.
std::optional<double> ColumnUnitFactor(const SignalTable& table, size_t column, Quantity q,
                                       const std::string& option, const std::string& option_unit,
                                       Diagnostics& diag);

// Reads a PEAK CSV (FormatPeakCsv's layout). Reports the file and line of the first
// malformed row; nullopt after an error.
std::optional<std::vector<PeakValue>> ReadPeakCsv(const std::string& path, Diagnostics& diag);
std::optional<std::vector<PeakValue>> ParsePeakCsv(const std::string& text,
                                                   const std::string& file_name, Diagnostics& diag);

}  // namespace manikin::injury
