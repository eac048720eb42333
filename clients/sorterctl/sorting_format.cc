#include "clients/sorterctl/sorting_format.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include <charconv>
#include <cmath>
#include <cstdio>

#include "clients/sorterctl/number_format.h"
#include "clients/sorterctl/text_table.h"

namespace sorter::cli {
namespace {

using google::protobuf::FieldDescriptor;

std::string CsvValue(const google::protobuf::Message& m, const FieldDescriptor* f) {
  const google::protobuf::Reflection* r = m.GetReflection();
  switch (f->cpp_type()) {
    case FieldDescriptor::CPPTYPE_STRING: return CsvText(r->GetString(m, f));
    case FieldDescriptor::CPPTYPE_DOUBLE: return Shortest(r->GetDouble(m, f));
    case FieldDescriptor::CPPTYPE_FLOAT: return Shortest(r->GetFloat(m, f));
    case FieldDescriptor::CPPTYPE_INT32: return std::to_string(r->GetInt32(m, f));
    case FieldDescriptor::CPPTYPE_INT64: return std::to_string(r->GetInt64(m, f));
    case FieldDescriptor::CPPTYPE_UINT32: return std::to_string(r->GetUInt32(m, f));
    case FieldDescriptor::CPPTYPE_UINT64: return std::to_string(r->GetUInt64(m, f));
    case FieldDescriptor::CPPTYPE_BOOL: return r->GetBool(m, f) ? "true" : "false";
    case FieldDescriptor::CPPTYPE_ENUM: return r->GetEnum(m, f)->name();
    case FieldDescriptor::CPPTYPE_MESSAGE: return "";
  }
  return "";
}

std::string CsvHeader(const google::protobuf::Descriptor* d) {
  std::string out;
  for (int i = 0; i < d->field_count(); ++i) out += (i > 0 ? "," : "") + d->field(i)->name();
  return out + "\n";
}

template <class Rows>
std::string CsvRows(const Rows& rows) {
  std::string out;
  for (const auto& row : rows) {
    const google::protobuf::Descriptor* d = row.GetDescriptor();
    for (int i = 0; i < d->field_count(); ++i) out += (i > 0 ? "," : "") + CsvValue(row, d->field(i));
    out += '\n';
  }
  return out;
}

std::string Count(int64_t n) { return std::to_string(n); }
std::string Millis(double seconds) { return Fixed(1e3 * seconds, 3); }

// The shadow predictions' per-model table and the tracker's diagnostics line.
std::string PredictionTables(const v1::SortingResult& result) {
  const std::string fired = result.summary().empty() ? "" : result.summary(0).model();
  TextTable table({{"model", Align::kLeft},
                   {"n"},
                   {"with truth"},
                   {"|dt| mean [ms]"},
                   {"rms [ms]"},
                   {"p95 [ms]"},
                   {"|dy| mean [mm]"},
                   {"rms [mm]"},
                   {"p95 [mm]"},
                   {"|dy| > pitch/2 [%]"}});
  for (const v1::SortingPredictionSummaryRow& p : result.prediction_summary()) {
    table.AddRow({p.model() + (p.model() == fired ? " *" : ""), Count(p.predictions()), Count(p.with_truth()),
                  Fixed(p.mean_abs_time_error_ms(), 3), Fixed(p.rms_time_error_ms(), 3),
                  Fixed(p.p95_abs_time_error_ms(), 3), Fixed(p.mean_abs_y_error_mm(), 3),
                  Fixed(p.rms_y_error_mm(), 3), Fixed(p.p95_abs_y_error_mm(), 3),
                  std::isfinite(p.y_error_over_half_pitch_share()) ? Percent(p.y_error_over_half_pitch_share()) : "-"});
  }
  std::string out = "sorting predictions (every model on the same particles, errors at x_A; * fired the valves)\n" +
                    table.Render();
  for (const v1::SortingPredictionSummaryRow& p : result.prediction_summary()) {
    if (p.model() != "tracking") continue;
    out += "\ntracker: " + Count(p.camera_particles()) + " particles seen, " + Count(p.tracks_started()) +
           " tracks started, " + Fixed(p.tracks_per_particle_mean(), 3) + " tracks per particle (max " +
           Count(p.tracks_per_particle_max()) + "), " + Count(p.fragmented_particles()) + " fragmented, " +
           Count(p.gate_misses()) + " gate misses, " + Count(p.association_errors()) + " association errors, " +
           Count(p.never_tracked()) + " never tracked\n";
  }
  return out;
}

}  // namespace

std::string FormatSortingTables(const v1::SortingResult& result) {
  std::string out;
  for (const v1::SortingSummaryRow& s : result.summary()) {
    std::string text;
    auto line = [&text](const std::string& key, const std::string& value) {
      text += "  " + key + std::string(key.size() < 14 ? 14 - key.size() : 1, ' ') + value + "\n";
    };
    line("model", s.model() + ", " + s.valve_mode() + " valves");
    line("belt velocity", Fixed(s.belt_velocity(), 2) + " m/s");
    line("mass flow", Fixed(1e3 * s.mass_flow(), 1) + " g/s");
    line("measured v_p", Fixed(s.measured_particle_velocity(), 3) + " m/s (mean edge velocity in the warm-up)");
    if (std::isfinite(s.line_scan_velocity()) && s.line_scan_velocity() > 0.0) {
      line("line-scan v", Fixed(s.line_scan_velocity(), 3) + " m/s");
    }
    line("arrangement", std::string(s.arrangement_optimised() ? "optimised" : "explicit") + ": nozzle x " +
                            Millis(s.nozzle_x()) + " mm, beta " + Fixed(s.jet_angle_deg(), 2) + " deg; reject x " +
                            Millis(s.reject_x()) + " mm, alpha " + Fixed(s.opening_angle_deg(), 2) +
                            " deg; accept x " + Millis(s.accept_x()) + " mm");
    line("activation", "x_A " + Millis(s.activation_x()) + " mm, dt " + Millis(s.activation_duration()) + " ms");
    line("particles", Count(s.inserted()) + " inserted");
    line("activations", Count(s.activations()) + " (narrowed " + Count(s.narrowed()) + " = " +
                            Percent(s.narrowed_share()) + " %, blocked " + Count(s.blocked()) + ", merged " +
                            Count(s.merged()) + ")");
    line("tracks", Count(s.tracks_started()) + " started, " + Count(s.tracks_dropped()) + " dropped");
    line("simulated", Fixed(s.simulated_time(), 3) + " s" +
                          (s.stopped_at_target() ? " (stopped: target interval width reached)" : "") + ", " +
                          Count(s.steps()) + " steps");
    line("wall", Fixed(s.wall_time_seconds(), 1) + " s, " + Fixed(1e-6 * s.sphere_steps_per_second(), 2) +
                     " Msphere-steps/s");
    line("nozzle log", Count(result.nozzle_log_rows()) + " rows (sorterctl activations JOB)");
    line("subsystems", std::string("feed inlet ") + (s.feed_inlet_built() ? "yes" : "no") + ", tracker " +
                           (s.tracker_built() ? "yes" : "no") + ", jets " +
                           (s.jets_built() ? "from t = " + Fixed(s.jets_built_at(), 3) + " s, " +
                                                 Fixed(s.fluid_seconds(), 2) + " s in drag"
                                           : std::string("never built (no valve fired)")));
    out += "sorting summary\n" + text;
  }
  if (!result.rates().empty()) {
    TextTable table({{"class", Align::kLeft},
                     {"rate", Align::kLeft},
                     {"n"},
                     {"correct"},
                     {"wrong"},
                     {"lost"},
                     {"in flight"},
                     {"rate [%] (95 % interval)"},
                     {"wrong [%]"},
                     {"lost [%]"},
                     {"mass recovery [%]"},
                     {"purity [%]"}});
    for (const v1::SortingRateRow& r : result.rates()) {
      const bool any = r.with_fate() > 0;
      table.AddRow({r.particle_class(), r.particle_class() == "reject" ? "TNR" : "TPR", Count(r.with_fate()),
                    Count(r.correct()), Count(r.wrong()), Count(r.lost()), Count(r.in_flight()),
                    RateWithInterval(r.rate(), r.rate_lo(), r.rate_hi()), any ? Percent(r.wrong_share()) : "-",
                    any ? Percent(r.lost_share()) : "-", any ? Percent(r.mass_recovery()) : "-",
                    std::isfinite(r.purity()) ? Percent(r.purity()) : "-"});
    }
    if (!out.empty()) out += "\n";
    out += "sorting rates\n" + table.Render();
  }
  if (!result.prediction_summary().empty()) {
    if (!out.empty()) out += "\n";
    out += PredictionTables(result);
  }
  if (const v1::SortingErrorBudget& b = result.error_budget(); b.sampled() > 0) {
    // The step's share of the error beside the rates' statistical one.
    out += "error budget: rates above carry their 95 % intervals; halving the step changed the fate of " +
           Count(b.fate_changes()) + " of " + Count(b.sampled()) + " particles flown again alone (" +
           RateWithInterval(b.fate_change_share(), b.fate_change_lo(), b.fate_change_hi()) + " %)";
    if (std::isfinite(b.mean_crossing_shift())) {
      out += ", opening crossings moved " + Millis(b.mean_crossing_shift()) + " mm on average (max " +
             Millis(b.max_crossing_shift()) + " mm)";
    }
    out += "; " + Count(b.interaction_changes()) + " fates differ alone from the full run (collisions in flight); " +
           Fixed(b.wall_time_seconds(), 2) + " s\n";
  }
  if (out.empty()) out = "(no sorting rows)\n";
  // Warnings last, where a reader of the tables ends up.
  for (const std::string& w : result.warnings()) out += "warning: " + w + "\n";
  return out;
}

std::string FormatSortingRatesCsv(const v1::SortingResult& result) {
  return CsvHeader(v1::SortingRateRow::descriptor()) + CsvRows(result.rates());
}

namespace {

// Column widths of the activations table; a window is "start .. end".
constexpr const char* kActivationsRow = "%6s  %9s  %11s  %21s  %21s  %7s  %s\n";

std::string ActivationsLine(const std::string& nozzle, const std::string& particle, const std::string& issued,
                            const std::string& requested, const std::string& effective, const std::string& dt,
                            const std::string& flags) {
  char buf[256];
  std::snprintf(buf, sizeof buf, kActivationsRow, nozzle.c_str(), particle.c_str(), issued.c_str(), requested.c_str(),
                effective.c_str(), dt.c_str(), flags.c_str());
  std::string line = buf;
  while (line.size() > 1 && line[line.size() - 2] == ' ') line.erase(line.size() - 2, 1);  // no trailing spaces
  return line;
}

}  // namespace

std::string ActivationsTableHeader() {
  return ActivationsLine("nozzle", "particle", "issued [ms]", "requested [ms]", "effective [ms]", "dt [ms]", "flags");
}

std::string FormatActivationsTableRows(const google::protobuf::RepeatedPtrField<v1::NozzleLogRow>& rows) {
  std::string out;
  for (const v1::NozzleLogRow& r : rows) {
    std::string flags;
    if (r.narrowed()) flags += "N";
    if (r.blocked()) flags += "B";
    if (r.merged()) flags += "M";
    const bool open = !r.blocked();
    out += ActivationsLine(std::to_string(r.nozzle()), std::to_string(r.particle()), Millis(r.issued_at()),
                           Millis(r.requested_start()) + " .. " + Millis(r.requested_end()),
                           open ? Millis(r.effective_start()) + " .. " + Millis(r.effective_end()) : "-",
                           open ? Millis(r.effective_end() - r.effective_start()) : "-", flags);
  }
  return out;
}

std::string ActivationsCsvHeader() { return CsvHeader(v1::NozzleLogRow::descriptor()); }

std::string FormatActivationsCsvRows(const google::protobuf::RepeatedPtrField<v1::NozzleLogRow>& rows) {
  return CsvRows(rows);
}

}  // namespace sorter::cli
