#include "clients/sorterctl/result_tables_format.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <vector>

#include "clients/sorterctl/calibration_format.h"
#include "clients/sorterctl/convergence_format.h"
#include "clients/sorterctl/sorting_format.h"
#include "clients/sorterctl/sweep_format.h"
#include "clients/sorterctl/text_table.h"
#include "clients/sorterctl/number_format.h"

namespace sorter::cli {
namespace {

using google::protobuf::FieldDescriptor;

std::string Scientific(double value, int digits) {
  if (!std::isfinite(value)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*e", digits, value);
  return buf;
}

std::string General(double value) {
  if (!std::isfinite(value)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", value);
  return buf;
}


std::string CsvValue(const google::protobuf::Message& m, const FieldDescriptor* f) {
  const google::protobuf::Reflection* r = m.GetReflection();
  switch (f->cpp_type()) {
    case FieldDescriptor::CPPTYPE_STRING:
      return CsvText(r->GetString(m, f));
    case FieldDescriptor::CPPTYPE_DOUBLE:
      return Shortest(r->GetDouble(m, f));
    case FieldDescriptor::CPPTYPE_FLOAT:
      return Shortest(r->GetFloat(m, f));
    case FieldDescriptor::CPPTYPE_INT32:
      return std::to_string(r->GetInt32(m, f));
    case FieldDescriptor::CPPTYPE_INT64:
      return std::to_string(r->GetInt64(m, f));
    case FieldDescriptor::CPPTYPE_UINT32:
      return std::to_string(r->GetUInt32(m, f));
    case FieldDescriptor::CPPTYPE_UINT64:
      return std::to_string(r->GetUInt64(m, f));
    case FieldDescriptor::CPPTYPE_BOOL:
      return r->GetBool(m, f) ? "true" : "false";
    case FieldDescriptor::CPPTYPE_ENUM:
      return r->GetEnum(m, f)->name();
    case FieldDescriptor::CPPTYPE_MESSAGE:
      return "";
  }
  return "";
}

// The proto field names of `d`, then one CSV line per row.
template <class Rows>
std::string RowsCsv(const google::protobuf::Descriptor* d, const Rows& rows) {
  std::string out;
  for (int i = 0; i < d->field_count(); ++i) out += (i > 0 ? "," : "") + d->field(i)->name();
  out += '\n';
  for (const auto& row : rows) {
    for (int i = 0; i < d->field_count(); ++i) {
      if (i > 0) out += ',';
      out += CsvValue(row, d->field(i));
    }
    out += '\n';
  }
  return out;
}

// Two decimals, where the adjustment and transport tables need them (Percent has one).
std::string Percent2(double fraction) { return Fixed(100.0 * fraction, 2); }

std::string Hits(const v1::AdjustmentRow& row) {
  return std::to_string(row.hits_timing()) + "/" + std::to_string(row.particle_count());
}

}  // namespace

std::string FormatAdjustmentTables(const v1::AdjustmentResult& result) {
  std::vector<std::string> materials;
  for (const v1::AdjustmentRow& row : result.rows()) {
    bool seen = false;
    for (const std::string& m : materials) seen = seen || m == row.material();
    if (!seen) materials.push_back(row.material());
  }

  std::string out;
  for (const std::string& material : materials) {
    TextTable table({{"v_belt [m/s]"},
                     {"v_p [m/s]"},
                     {"dalpha [deg]"},
                     {"dbeta [deg]"},
                     {"dx_c [mm]"},
                     {"dx_n [mm]"},
                     {"dt [ms]"},
                     {"tau [ms]"},
                     {"x_A [mm]"},
                     {"hits"}});
    for (const v1::AdjustmentRow& row : result.rows()) {
      if (row.material() != material) continue;
      table.AddRow({Fixed(row.belt_velocity(), 2), Fixed(row.particle_velocity(), 3),
                    Fixed(row.delta_alpha_deg(), 2), Fixed(row.delta_beta_deg(), 2),
                    Fixed(row.delta_x_c() * 1e3, 2), Fixed(row.delta_x_n() * 1e3, 2),
                    Fixed(row.activation_duration() * 1e3, 2), Fixed(row.activation_offset() * 1e3, 2),
                    Fixed(row.activation_x() * 1e3, 2), Hits(row)});
    }
    if (!out.empty()) out += "\n";
    out += "adjustment (" + material + ")\n" + table.Render();
  }
  return out;
}

std::string FormatWorkPrecisionTable(const v1::WorkPrecision& wp) {
  if (wp.rows().empty()) return "";
  TextTable table({{"", Align::kLeft},
                   {"integrator", Align::kLeft},
                   {"step [s]"},
                   {"tol"},
                   {"end-point error [m]"},
                   {"wall [us]"},
                   {"steps"},
                   {"order"}});
  bool any_seed = false;
  for (const v1::WorkPrecisionRow& row : wp.rows()) {
    any_seed = any_seed || row.seed_setting();
    table.AddRow({row.seed_setting() ? "*" : "", row.integrator(), row.time_step() > 0 ? General(row.time_step()) : "-",
                  row.tolerance() > 0 ? General(row.tolerance()) : "-", Scientific(row.end_point_error(), 3),
                  Fixed(row.wall_time_seconds() * 1e6, 1), std::to_string(row.steps()),
                  Fixed(row.observed_order(), 2)});
  }
  std::string out = "work-precision (" + wp.material() + " at " + Fixed(wp.belt_velocity(), 2) + " m/s)\n";
  out += table.Render();
  if (any_seed) out += "* = the seed's setting\n";
  return out;
}

std::string FormatTransportTables(const v1::TransportResult& result) {
  std::vector<double> flows;
  for (const v1::TransportEdgeRow& row : result.edge()) {
    if (std::find(flows.begin(), flows.end(), row.mass_flow()) == flows.end()) flows.push_back(row.mass_flow());
  }
  std::string out;
  for (double flow : flows) {
    TextTable table({{"v_belt [m/s]"},
                     {"material", Align::kLeft},
                     {"n"},
                     {"v_mean [m/s]"},
                     {"v_std [m/s]"},
                     {"v_p05 [m/s]"},
                     {"v_p95 [m/s]"},
                     {"|v_y| [m/s]"},
                     {"occ [%]"},
                     {"slip [%]"}});
    for (const v1::TransportEdgeRow& row : result.edge()) {
      if (row.mass_flow() != flow) continue;
      table.AddRow({Fixed(row.belt_velocity(), 2), row.material(), std::to_string(row.count()),
                    Fixed(row.mean_velocity(), 3), Fixed(row.velocity_std(), 3), Fixed(row.velocity_p05(), 3),
                    Fixed(row.velocity_p95(), 3), Fixed(row.mean_lateral_velocity(), 3), Percent2(row.occupancy()),
                    Percent2(row.slip())});
    }
    if (!out.empty()) out += "\n";
    out += "transport edge (" + General(flow * 1e3) + " g/s)\n" + table.Render();
  }
  if (!result.points().empty()) {
    TextTable table({{"v_belt [m/s]"},
                     {"m_dot [g/s]"},
                     {"occ [%]"},
                     {"occ_std [%]"},
                     {"inserted"},
                     {"crossed"},
                     {"lost"},
                     {"deferred"},
                     {"peak"},
                     {"steps"},
                     {"wall [s]"},
                     {"Msphere-steps/s"}});
    for (const v1::TransportPointRow& row : result.points()) {
      table.AddRow({Fixed(row.belt_velocity(), 2), General(row.mass_flow() * 1e3), Percent2(row.occupancy()),
                    Percent2(row.occupancy_std()), std::to_string(row.inserted()), std::to_string(row.crossed()),
                    std::to_string(row.lost()), std::to_string(row.inlet_deferred()),
                    std::to_string(row.peak_clumps()), std::to_string(row.steps()),
                    Fixed(row.wall_time_seconds(), 1), Fixed(row.sphere_steps_per_second() * 1e-6, 2)});
    }
    if (!out.empty()) out += "\n";
    out += "transport points\n" + table.Render();
  }
  if (out.empty()) out = "(no transport rows)\n";
  return out;
}

std::string FormatResultsText(const v1::Results& results) {
  std::string out = results.job();
  if (results.has_provenance()) {
    const v1::Provenance& p = results.provenance();
    char wall[32];
    std::snprintf(wall, sizeof wall, "%.1f", p.wall_time_seconds());
    out += ": engine " + p.engine_version() + " (" + p.git_commit() + "), seed " + std::to_string(p.seed()) + ", " +
           std::to_string(p.threads()) + " threads, " + wall + " s on " + p.host() + ", " + p.created_utc();
    if (!p.jet_source().empty()) {
      char jet[160];
      std::snprintf(jet, sizeof jet, "\njet: %s, u0 %.0f m/s from %.2f mm, momentum flux %.3f N per outlet",
                    p.jet_source().c_str(), p.jet_exit_velocity(), 1e3 * p.jet_source_diameter(),
                    p.jet_momentum_flux_per_outlet());
      out += jet;
    }
  }
  out += "\n\n";
  if (results.has_adjustment()) {
    out += FormatAdjustmentTables(results.adjustment());
    const std::string wp = FormatWorkPrecisionTable(results.adjustment().work_precision());
    if (!wp.empty()) out += "\n" + wp;
  } else if (results.has_transport()) {
    out += FormatTransportTables(results.transport());
  } else if (results.has_sweep()) {
    out += FormatSweepTable(results.sweep());
  } else if (results.has_sorting()) {
    out += FormatSortingTables(results.sorting());
  } else if (results.has_static_repose()) {
    out += FormatStaticReposeTables(results.static_repose());
  } else if (results.has_rotating_drum()) {
    out += FormatRotatingDrumTables(results.rotating_drum());
  } else if (results.has_plate_impact()) {
    out += FormatPlateImpactTables(results.plate_impact());
  } else if (results.has_calibration()) {
    out += FormatCalibrationTables(results.calibration());
  } else if (results.has_convergence()) {
    out += FormatConvergenceTables(results.convergence());
  } else {
    out += "(no result tables for this run kind)\n";
  }
  out += "\nHDF5: " + (results.result_path().empty() ? results.result_file() : results.result_path()) + "\n";
  return out;
}

std::string AdjustmentCsvHeader() {
  const google::protobuf::Descriptor* d = v1::AdjustmentRow::descriptor();
  std::string header;
  for (int i = 0; i < d->field_count(); ++i) {
    if (i > 0) header += ',';
    header += d->field(i)->name();
  }
  return header;
}

std::string FormatAdjustmentCsv(const v1::AdjustmentResult& result) {
  const google::protobuf::Descriptor* d = v1::AdjustmentRow::descriptor();
  std::string out = AdjustmentCsvHeader() + "\n";
  for (const v1::AdjustmentRow& row : result.rows()) {
    for (int i = 0; i < d->field_count(); ++i) {
      if (i > 0) out += ',';
      out += CsvValue(row, d->field(i));
    }
    out += '\n';
  }
  return out;
}

std::string FormatTransportEdgeCsv(const v1::TransportResult& result) {
  return RowsCsv(v1::TransportEdgeRow::descriptor(), result.edge());
}

std::string FormatResultsCsv(const v1::Results& results) {
  if (results.has_transport()) return FormatTransportEdgeCsv(results.transport());
  if (results.has_sweep()) return FormatSweepCsv(results.sweep());
  if (results.has_sorting()) return FormatSortingRatesCsv(results.sorting());
  if (results.has_convergence()) return RowsCsv(v1::ConvergenceRow::descriptor(), results.convergence().rows());
  return FormatAdjustmentCsv(results.adjustment());
}

}  // namespace sorter::cli
