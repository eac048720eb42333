#include "storage/result_tables.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/reflection.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>

#include "storage/result_file.h"

namespace sorter::storage {
namespace {

namespace pb = google::protobuf;

constexpr int kFormatVersion = 1;

// Units of result fields, by field name; dimensionless when absent.
const std::map<std::string, std::string>& Units() {
  static const std::map<std::string, std::string> units = {
      {"belt_velocity", "m/s"},       {"particle_velocity", "m/s"},   {"delta_alpha_deg", "deg"},
      {"delta_beta_deg", "deg"},      {"delta_x_c", "m"},             {"delta_x_n", "m"},
      {"alpha_deg", "deg"},           {"beta_deg", "deg"},            {"x_c", "m"},
      {"x_n", "m"},                   {"activation_duration", "s"},   {"activation_offset", "s"},
      {"edge_x", "m"},                {"activation_x", "m"},          {"accept_x", "m"},
      {"term_distance", "m"},         {"term_crossing", "m"},         {"term_angle", "deg"}, {"deflection_angle_deg", "deg"},
      {"mass", "kg"},                 {"projection_area_min", "m^2"}, {"projection_area_max", "m^2"},
      {"time_step", "s"},             {"end_point_error", "m"},       {"wall_time_seconds", "s"},
      // transport (transport.proto)
      {"mass_flow", "kg/s"},          {"mass_flow_at_edge", "kg/s"},  {"mean_velocity", "m/s"},
      {"velocity_std", "m/s"},        {"velocity_p05", "m/s"},        {"velocity_p95", "m/s"},
      {"mean_lateral_velocity", "m/s"}, {"velocity_lo", "m/s"},       {"velocity_hi", "m/s"},
      {"time", "s"},                  {"sphere_steps_per_second", "1/s"},
      // scene (scene.proto); "time" is above
      {"kinetic_energy", "J"},        {"potential_energy", "J"},      {"position_x", "m"},
      {"position_y", "m"},            {"position_z", "m"},            {"velocity_x", "m/s"},
      {"velocity_y", "m/s"},          {"velocity_z", "m/s"},          {"angular_velocity_x", "rad/s"},
      {"angular_velocity_y", "rad/s"}, {"angular_velocity_z", "rad/s"}, {"simulated_time", "s"},
      // sorting (sorting.proto); "time", "mass", "mass_flow" and the arrangement's x and
      // activation fields are above
      {"measured_particle_velocity", "m/s"}, {"line_scan_velocity", "m/s"}, {"nozzle_x", "m"},
      {"nozzle_z", "m"},              {"jet_angle_deg", "deg"},       {"reject_x", "m"},
      {"reject_z", "m"},              {"opening_angle_deg", "deg"},   {"edge_velocity", "m/s"},
      {"jets_built_at", "s"},         {"fluid_seconds", "s"},         {"mean_crossing_shift", "m"},
      {"max_crossing_shift", "m"},
      // sorting shadow predictions (SortingPredictionRow, SortingPredictionSummaryRow)
      {"detect_time", "s"},           {"predicted_time", "s"},        {"predicted_y", "m"},
      {"true_time", "s"},             {"true_y", "m"},                {"time_error", "s"},
      {"y_error", "m"},               {"mean_abs_time_error_ms", "ms"}, {"rms_time_error_ms", "ms"},
      {"p95_abs_time_error_ms", "ms"}, {"mean_abs_y_error_mm", "mm"}, {"rms_y_error_mm", "mm"},
      {"p95_abs_y_error_mm", "mm"},
      // sorting step profile (SortingStageRow)
      {"seconds", "s"},               {"per_step_us", "us"},
      // calibration kinds (calibration.proto); "simulated_time" is above
      {"angle_deg", "deg"},           {"mean_angle_deg", "deg"},      {"std_angle_deg", "deg"},
      {"angle_std_deg", "deg"},       {"centroid_angle_deg", "deg"},  {"mean_centroid_angle_deg", "deg"},
      {"foot_radius", "m"},           {"lift_end_time", "s"},         {"radius", "m"},
      {"height", "m"},                {"speed_rpm", "rpm"},           {"critical_speed_rpm", "rpm"},
      {"end_time", "s"},
  };
  return units;
}

std::string UnitsOf(const std::string& field) {
  auto it = Units().find(field);
  return it == Units().end() ? "1" : it->second;
}

// One column per scalar field of `descriptor`; repeated/message fields are not columns.
template <class RepeatedRows>
Table RowsToTable(const pb::Descriptor* descriptor, const RepeatedRows& rows) {
  Table table;
  for (int f = 0; f < descriptor->field_count(); ++f) {
    const pb::FieldDescriptor* field = descriptor->field(f);
    if (field->is_repeated() || field->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) continue;
    if (field->cpp_type() == pb::FieldDescriptor::CPPTYPE_STRING) {
      TextColumn col{field->name(), "", {}};
      for (const auto& row : rows) col.values.push_back(row.GetReflection()->GetString(row, field));
      table.text.push_back(std::move(col));
      continue;
    }
    NumericColumn col{field->name(), UnitsOf(field->name()), "", {}};
    for (const auto& row : rows) {
      const pb::Reflection* r = row.GetReflection();
      double v = 0.0;
      switch (field->cpp_type()) {
        case pb::FieldDescriptor::CPPTYPE_DOUBLE: v = r->GetDouble(row, field); break;
        case pb::FieldDescriptor::CPPTYPE_FLOAT: v = r->GetFloat(row, field); break;
        case pb::FieldDescriptor::CPPTYPE_INT32: v = r->GetInt32(row, field); break;
        case pb::FieldDescriptor::CPPTYPE_INT64: v = static_cast<double>(r->GetInt64(row, field)); break;
        case pb::FieldDescriptor::CPPTYPE_UINT32: v = r->GetUInt32(row, field); break;
        case pb::FieldDescriptor::CPPTYPE_UINT64: v = static_cast<double>(r->GetUInt64(row, field)); break;
        case pb::FieldDescriptor::CPPTYPE_BOOL: v = r->GetBool(row, field) ? 1.0 : 0.0; break;
        case pb::FieldDescriptor::CPPTYPE_ENUM: v = r->GetEnumValue(row, field); break;
        default: break;
      }
      col.values.push_back(v);
    }
    table.numeric.push_back(std::move(col));
  }
  return table;
}

// Fills `rows` from a table; columns without a field of that name are ignored, so newer
// files with extra columns still read.
template <class Row>
Status TableToRows(const Table& table, pb::RepeatedPtrField<Row>* rows) {
  const size_t n = table.rows();
  for (size_t i = 0; i < n; ++i) rows->Add();
  const pb::Descriptor* descriptor = Row::descriptor();
  for (const NumericColumn& col : table.numeric) {
    const pb::FieldDescriptor* field = descriptor->FindFieldByName(col.name);
    if (!field || field->is_repeated()) continue;
    for (size_t i = 0; i < n; ++i) {
      Row& row = (*rows)[static_cast<int>(i)];
      const pb::Reflection* r = row.GetReflection();
      const double v = col.values[i];
      switch (field->cpp_type()) {
        case pb::FieldDescriptor::CPPTYPE_DOUBLE: r->SetDouble(&row, field, v); break;
        case pb::FieldDescriptor::CPPTYPE_FLOAT: r->SetFloat(&row, field, static_cast<float>(v)); break;
        case pb::FieldDescriptor::CPPTYPE_INT32: r->SetInt32(&row, field, static_cast<int32_t>(std::llround(v))); break;
        case pb::FieldDescriptor::CPPTYPE_INT64: r->SetInt64(&row, field, std::llround(v)); break;
        case pb::FieldDescriptor::CPPTYPE_UINT32: r->SetUInt32(&row, field, static_cast<uint32_t>(std::llround(v))); break;
        case pb::FieldDescriptor::CPPTYPE_UINT64: r->SetUInt64(&row, field, static_cast<uint64_t>(std::llround(v))); break;
        case pb::FieldDescriptor::CPPTYPE_BOOL: r->SetBool(&row, field, v != 0.0); break;
        case pb::FieldDescriptor::CPPTYPE_ENUM: r->SetEnumValue(&row, field, static_cast<int>(std::llround(v))); break;
        default: break;
      }
    }
  }
  for (const TextColumn& col : table.text) {
    const pb::FieldDescriptor* field = descriptor->FindFieldByName(col.name);
    if (!field || field->is_repeated() || field->cpp_type() != pb::FieldDescriptor::CPPTYPE_STRING) continue;
    for (size_t i = 0; i < n; ++i) {
      Row& row = (*rows)[static_cast<int>(i)];
      row.GetReflection()->SetString(&row, field, col.values[i]);
    }
  }
  return Status::Ok();
}

#define RETURN_IF_ERROR(expr)          \
  do {                                 \
    Status _s = (expr);                \
    if (!_s.ok()) return _s;           \
  } while (0)

std::string BaseName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

Status WriteResultFile(const std::string& final_path, const std::string& job_id, const std::string& run_kind,
                       const std::string& scenario_json, const v1::Results& results) {
  ResultFileWriter w;
  RETURN_IF_ERROR(w.Create(final_path));
  RETURN_IF_ERROR(w.SetStringAttribute("/", "format", "sorter-result"));
  RETURN_IF_ERROR(w.SetNumberAttribute("/", "format_version", kFormatVersion));
  RETURN_IF_ERROR(w.SetStringAttribute("/", "job_id", job_id));
  RETURN_IF_ERROR(w.SetStringAttribute("/", "run_kind", run_kind));
  RETURN_IF_ERROR(w.WriteText("/scenario", scenario_json));
  const v1::Provenance& p = results.provenance();
  RETURN_IF_ERROR(w.SetStringAttribute("/provenance", "engine_version", p.engine_version()));
  RETURN_IF_ERROR(w.SetStringAttribute("/provenance", "git_commit", p.git_commit()));
  // Seeds may exceed 2^53: exact as a string, convenient as a number.
  RETURN_IF_ERROR(w.SetStringAttribute("/provenance", "seed_decimal", std::to_string(p.seed())));
  RETURN_IF_ERROR(w.SetNumberAttribute("/provenance", "seed", static_cast<double>(p.seed())));
  RETURN_IF_ERROR(w.SetNumberAttribute("/provenance", "threads", p.threads()));
  RETURN_IF_ERROR(w.SetNumberAttribute("/provenance", "wall_time_seconds", p.wall_time_seconds()));
  RETURN_IF_ERROR(w.SetStringAttribute("/provenance", "created_utc", p.created_utc()));
  RETURN_IF_ERROR(w.SetStringAttribute("/provenance", "host", p.host()));
  if (!p.jet_source().empty()) {  // runs with a jet only
    RETURN_IF_ERROR(w.SetStringAttribute("/provenance", "jet_source", p.jet_source()));
    RETURN_IF_ERROR(w.SetNumberAttribute("/provenance", "jet_exit_velocity", p.jet_exit_velocity()));
    RETURN_IF_ERROR(w.SetNumberAttribute("/provenance", "jet_source_diameter", p.jet_source_diameter()));
    RETURN_IF_ERROR(
        w.SetNumberAttribute("/provenance", "jet_momentum_flux_per_outlet", p.jet_momentum_flux_per_outlet()));
  }

  if (results.has_adjustment()) {
    const v1::AdjustmentResult& a = results.adjustment();
    RETURN_IF_ERROR(w.WriteTable("/adjustment/table", RowsToTable(v1::AdjustmentRow::descriptor(), a.rows())));
    RETURN_IF_ERROR(
        w.WriteTable("/adjustment/particles", RowsToTable(v1::RepresentativeParticleRow::descriptor(), a.particles())));
    const v1::WorkPrecision& wp = a.work_precision();
    RETURN_IF_ERROR(w.WriteTable("/adjustment/work_precision",
                                 RowsToTable(v1::WorkPrecisionRow::descriptor(), wp.rows())));
    RETURN_IF_ERROR(w.SetStringAttribute("/adjustment/work_precision", "material", wp.material()));
    RETURN_IF_ERROR(w.SetNumberAttribute("/adjustment/work_precision", "belt_velocity", wp.belt_velocity()));
    RETURN_IF_ERROR(w.SetNumberAttribute("/adjustment/work_precision", "particle_velocity", wp.particle_velocity()));
    RETURN_IF_ERROR(
        w.SetNumberAttribute("/adjustment/work_precision", "reference_uncertainty", wp.reference_uncertainty()));
  }
  if (results.has_transport()) {
    const v1::TransportResult& t = results.transport();
    RETURN_IF_ERROR(w.WriteTable("/transport/edge", RowsToTable(v1::TransportEdgeRow::descriptor(), t.edge())));
    RETURN_IF_ERROR(w.WriteTable("/transport/points", RowsToTable(v1::TransportPointRow::descriptor(), t.points())));
    RETURN_IF_ERROR(
        w.WriteTable("/transport/histogram", RowsToTable(v1::TransportHistogramRow::descriptor(), t.histogram())));
    RETURN_IF_ERROR(
        w.WriteTable("/transport/time_series", RowsToTable(v1::TransportTimeRow::descriptor(), t.time_series())));
  }
  if (results.has_scene()) {
    const v1::SceneResult& sc = results.scene();
    RETURN_IF_ERROR(w.WriteTable("/scene/samples", RowsToTable(v1::SceneSampleRow::descriptor(), sc.samples())));
    RETURN_IF_ERROR(w.WriteTable("/scene/particles", RowsToTable(v1::SceneParticleRow::descriptor(), sc.particles())));
    RETURN_IF_ERROR(w.WriteTable("/scene/removed", RowsToTable(v1::SceneRemovedRow::descriptor(), sc.removed())));
    RETURN_IF_ERROR(w.SetNumberAttribute("/scene", "steps", static_cast<double>(sc.steps())));
    RETURN_IF_ERROR(w.SetNumberAttribute("/scene", "simulated_time", sc.simulated_time()));
    RETURN_IF_ERROR(w.SetNumberAttribute("/scene", "snapshot_frames", static_cast<double>(sc.snapshot_frames())));
  }
  if (results.has_sorting()) {
    // The nozzle log is not here: storage/nozzle_log_file.h appends it to this file.
    const v1::SortingResult& so = results.sorting();
    RETURN_IF_ERROR(w.WriteTable("/sorting/summary", RowsToTable(v1::SortingSummaryRow::descriptor(), so.summary())));
    RETURN_IF_ERROR(w.WriteTable("/sorting/rates", RowsToTable(v1::SortingRateRow::descriptor(), so.rates())));
    RETURN_IF_ERROR(
        w.WriteTable("/sorting/rate_series", RowsToTable(v1::SortingRateSampleRow::descriptor(), so.rate_series())));
    RETURN_IF_ERROR(w.WriteTable("/sorting/fates", RowsToTable(v1::ParticleFateRow::descriptor(), so.fates())));
    RETURN_IF_ERROR(w.SetNumberAttribute("/sorting", "nozzle_log_rows", static_cast<double>(so.nozzle_log_rows())));
    if (so.has_error_budget()) {
      pb::RepeatedPtrField<v1::SortingErrorBudget> budget;
      *budget.Add() = so.error_budget();
      RETURN_IF_ERROR(w.WriteTable("/sorting/error_budget", RowsToTable(v1::SortingErrorBudget::descriptor(), budget)));
    }
    if (!so.warnings().empty()) {
      Table warnings;
      warnings.text.push_back({"warning", "a condition the run completed under", {}});
      for (const std::string& text : so.warnings()) warnings.text.back().values.push_back(text);
      RETURN_IF_ERROR(w.WriteTable("/sorting/warnings", warnings));
    }
    if (!so.step_profile().empty()) {
      RETURN_IF_ERROR(
          w.WriteTable("/sorting/step_profile", RowsToTable(v1::SortingStageRow::descriptor(), so.step_profile())));
    }
    if (!so.prediction_summary().empty()) {
      RETURN_IF_ERROR(w.WriteTable("/sorting/prediction_summary", RowsToTable(v1::SortingPredictionSummaryRow::descriptor(),
                                                                               so.prediction_summary())));
      RETURN_IF_ERROR(
          w.WriteTable("/sorting/predictions", RowsToTable(v1::SortingPredictionRow::descriptor(), so.predictions())));
    }
  }
  if (results.has_sweep()) {
    RETURN_IF_ERROR(w.WriteTable("/sweep/table", RowsToTable(v1::SweepRow::descriptor(), results.sweep().rows())));
  }
  if (results.has_static_repose()) {
    const v1::StaticReposeResult& x = results.static_repose();
    RETURN_IF_ERROR(w.WriteTable("/static_repose/runs", RowsToTable(v1::StaticReposeRunRow::descriptor(), x.runs())));
    RETURN_IF_ERROR(
        w.WriteTable("/static_repose/profile", RowsToTable(v1::StaticReposeProfileRow::descriptor(), x.profile())));
    RETURN_IF_ERROR(
        w.WriteTable("/static_repose/summary", RowsToTable(v1::StaticReposeSummaryRow::descriptor(), x.summary())));
  }
  if (results.has_rotating_drum()) {
    const v1::RotatingDrumResult& x = results.rotating_drum();
    RETURN_IF_ERROR(
        w.WriteTable("/rotating_drum/points", RowsToTable(v1::RotatingDrumPointRow::descriptor(), x.points())));
    RETURN_IF_ERROR(
        w.WriteTable("/rotating_drum/speeds", RowsToTable(v1::RotatingDrumSpeedRow::descriptor(), x.speeds())));
    RETURN_IF_ERROR(
        w.WriteTable("/rotating_drum/summary", RowsToTable(v1::RotatingDrumSummaryRow::descriptor(), x.summary())));
  }
  if (results.has_plate_impact()) {
    const v1::PlateImpactResult& x = results.plate_impact();
    RETURN_IF_ERROR(w.WriteTable("/plate_impact/runs", RowsToTable(v1::PlateImpactRunRow::descriptor(), x.runs())));
    RETURN_IF_ERROR(
        w.WriteTable("/plate_impact/summary", RowsToTable(v1::PlateImpactSummaryRow::descriptor(), x.summary())));
  }
  if (results.has_calibration()) {
    const v1::CalibrationResult& x = results.calibration();
    RETURN_IF_ERROR(w.WriteTable("/calibration/pairs", RowsToTable(v1::CalibrationPairRow::descriptor(), x.pairs())));
    RETURN_IF_ERROR(w.WriteTable("/calibration/stages", RowsToTable(v1::CalibrationStageRow::descriptor(), x.stages())));
    RETURN_IF_ERROR(
        w.WriteTable("/calibration/parameters", RowsToTable(v1::CalibrationParameterRow::descriptor(), x.parameters())));
    RETURN_IF_ERROR(w.WriteTable("/calibration/verification",
                                 RowsToTable(v1::CalibrationVerificationRow::descriptor(), x.verification())));
    RETURN_IF_ERROR(w.WriteTable("/calibration/sensitivity",
                                 RowsToTable(v1::CalibrationSensitivityRow::descriptor(), x.sensitivity())));
    RETURN_IF_ERROR(
        w.WriteTable("/calibration/summary", RowsToTable(v1::CalibrationSummaryRow::descriptor(), x.summary())));
  }
  if (results.has_convergence()) {
    const v1::ConvergenceResult& x = results.convergence();
    RETURN_IF_ERROR(w.WriteTable("/convergence/table", RowsToTable(v1::ConvergenceRow::descriptor(), x.rows())));
    RETURN_IF_ERROR(w.WriteTable("/convergence/orders", RowsToTable(v1::ConvergenceOrderRow::descriptor(), x.orders())));
    RETURN_IF_ERROR(w.SetStringAttribute("/convergence", "subject", x.subject()));
    RETURN_IF_ERROR(w.SetStringAttribute("/convergence", "reference", x.reference()));
    RETURN_IF_ERROR(w.SetNumberAttribute("/convergence", "reference_uncertainty", x.reference_uncertainty()));
  }
  return w.Commit();
}

Status ReadResultFile(const std::string& path, v1::Results* out, std::string* scenario_json) {
  ResultFileReader r;
  RETURN_IF_ERROR(r.Open(path));
  std::string format;
  RETURN_IF_ERROR(r.ReadStringAttribute("/", "format", &format));
  if (format != "sorter-result") return Status::Corruption(path + ": not a sorter result file");
  double version = 0;
  RETURN_IF_ERROR(r.ReadNumberAttribute("/", "format_version", &version));
  if (version > kFormatVersion) {
    return Status::FailedPrecondition(path + ": format_version " + std::to_string(static_cast<int>(version)) +
                                      " is newer than this build reads");
  }
  v1::Results results;
  std::string job_id;
  RETURN_IF_ERROR(r.ReadStringAttribute("/", "job_id", &job_id));
  results.set_job("jobs/" + job_id);
  results.set_result_file(BaseName(path));
  if (scenario_json) RETURN_IF_ERROR(r.ReadText("/scenario", scenario_json));

  v1::Provenance* p = results.mutable_provenance();
  std::string text, seed;
  double number = 0;
  RETURN_IF_ERROR(r.ReadStringAttribute("/provenance", "engine_version", &text));
  p->set_engine_version(text);
  RETURN_IF_ERROR(r.ReadStringAttribute("/provenance", "git_commit", &text));
  p->set_git_commit(text);
  RETURN_IF_ERROR(r.ReadStringAttribute("/provenance", "seed_decimal", &seed));
  char* end = nullptr;
  errno = 0;
  const unsigned long long seed_value = std::strtoull(seed.c_str(), &end, 10);
  if (seed.empty() || errno != 0 || *end != '\0') {
    return Status::Corruption(path + ": /provenance seed_decimal is not a decimal number");
  }
  p->set_seed(seed_value);
  RETURN_IF_ERROR(r.ReadNumberAttribute("/provenance", "threads", &number));
  p->set_threads(static_cast<int32_t>(number));
  RETURN_IF_ERROR(r.ReadNumberAttribute("/provenance", "wall_time_seconds", &number));
  p->set_wall_time_seconds(number);
  // The jet's attributes exist only for runs with a jet (and files written since they do).
  if (r.ReadStringAttribute("/provenance", "jet_source", &text).ok()) {
    p->set_jet_source(text);
    RETURN_IF_ERROR(r.ReadNumberAttribute("/provenance", "jet_exit_velocity", &number));
    p->set_jet_exit_velocity(number);
    RETURN_IF_ERROR(r.ReadNumberAttribute("/provenance", "jet_source_diameter", &number));
    p->set_jet_source_diameter(number);
    RETURN_IF_ERROR(r.ReadNumberAttribute("/provenance", "jet_momentum_flux_per_outlet", &number));
    p->set_jet_momentum_flux_per_outlet(number);
  }
  RETURN_IF_ERROR(r.ReadStringAttribute("/provenance", "created_utc", &text));
  p->set_created_utc(text);
  RETURN_IF_ERROR(r.ReadStringAttribute("/provenance", "host", &text));
  p->set_host(text);

  std::string kind;
  RETURN_IF_ERROR(r.ReadStringAttribute("/", "run_kind", &kind));
  if (kind == "adjustment") {
    v1::AdjustmentResult* a = results.mutable_adjustment();
    Table table;
    RETURN_IF_ERROR(r.ReadTable("/adjustment/table", &table));
    RETURN_IF_ERROR(TableToRows(table, a->mutable_rows()));
    RETURN_IF_ERROR(r.ReadTable("/adjustment/particles", &table));
    RETURN_IF_ERROR(TableToRows(table, a->mutable_particles()));
    v1::WorkPrecision* wp = a->mutable_work_precision();
    RETURN_IF_ERROR(r.ReadTable("/adjustment/work_precision", &table));
    RETURN_IF_ERROR(TableToRows(table, wp->mutable_rows()));
    RETURN_IF_ERROR(r.ReadStringAttribute("/adjustment/work_precision", "material", &text));
    wp->set_material(text);
    RETURN_IF_ERROR(r.ReadNumberAttribute("/adjustment/work_precision", "belt_velocity", &number));
    wp->set_belt_velocity(number);
    RETURN_IF_ERROR(r.ReadNumberAttribute("/adjustment/work_precision", "particle_velocity", &number));
    wp->set_particle_velocity(number);
    RETURN_IF_ERROR(r.ReadNumberAttribute("/adjustment/work_precision", "reference_uncertainty", &number));
    wp->set_reference_uncertainty(number);
  } else if (kind == "transport") {
    v1::TransportResult* t = results.mutable_transport();
    Table table;
    RETURN_IF_ERROR(r.ReadTable("/transport/edge", &table));
    RETURN_IF_ERROR(TableToRows(table, t->mutable_edge()));
    RETURN_IF_ERROR(r.ReadTable("/transport/points", &table));
    RETURN_IF_ERROR(TableToRows(table, t->mutable_points()));
    RETURN_IF_ERROR(r.ReadTable("/transport/histogram", &table));
    RETURN_IF_ERROR(TableToRows(table, t->mutable_histogram()));
    RETURN_IF_ERROR(r.ReadTable("/transport/time_series", &table));
    RETURN_IF_ERROR(TableToRows(table, t->mutable_time_series()));
  } else if (kind == "scene") {
    v1::SceneResult* sc = results.mutable_scene();
    Table table;
    RETURN_IF_ERROR(r.ReadTable("/scene/samples", &table));
    RETURN_IF_ERROR(TableToRows(table, sc->mutable_samples()));
    RETURN_IF_ERROR(r.ReadTable("/scene/particles", &table));
    RETURN_IF_ERROR(TableToRows(table, sc->mutable_particles()));
    RETURN_IF_ERROR(r.ReadTable("/scene/removed", &table));
    RETURN_IF_ERROR(TableToRows(table, sc->mutable_removed()));
    RETURN_IF_ERROR(r.ReadNumberAttribute("/scene", "steps", &number));
    sc->set_steps(static_cast<int64_t>(number));
    RETURN_IF_ERROR(r.ReadNumberAttribute("/scene", "simulated_time", &number));
    sc->set_simulated_time(number);
    RETURN_IF_ERROR(r.ReadNumberAttribute("/scene", "snapshot_frames", &number));
    sc->set_snapshot_frames(static_cast<int64_t>(number));
  } else if (kind == "sorting") {
    v1::SortingResult* so = results.mutable_sorting();
    Table table;
    RETURN_IF_ERROR(r.ReadTable("/sorting/summary", &table));
    RETURN_IF_ERROR(TableToRows(table, so->mutable_summary()));
    RETURN_IF_ERROR(r.ReadTable("/sorting/rates", &table));
    RETURN_IF_ERROR(TableToRows(table, so->mutable_rates()));
    RETURN_IF_ERROR(r.ReadTable("/sorting/rate_series", &table));
    RETURN_IF_ERROR(TableToRows(table, so->mutable_rate_series()));
    RETURN_IF_ERROR(r.ReadTable("/sorting/fates", &table));
    RETURN_IF_ERROR(TableToRows(table, so->mutable_fates()));
    RETURN_IF_ERROR(r.ReadNumberAttribute("/sorting", "nozzle_log_rows", &number));
    so->set_nozzle_log_rows(static_cast<int64_t>(number));
    // Both are optional: a run without a recheck or warnings (or a file written before they
    // existed) has no such table.
    std::vector<std::string> groups;
    RETURN_IF_ERROR(r.ListGroups("/sorting", &groups));
    auto has = [&groups](const char* name) { return std::find(groups.begin(), groups.end(), name) != groups.end(); };
    if (has("error_budget")) {
      RETURN_IF_ERROR(r.ReadTable("/sorting/error_budget", &table));
      pb::RepeatedPtrField<v1::SortingErrorBudget> budget;
      RETURN_IF_ERROR(TableToRows(table, &budget));
      if (!budget.empty()) *so->mutable_error_budget() = budget[0];
    }
    if (has("warnings")) {
      RETURN_IF_ERROR(r.ReadTable("/sorting/warnings", &table));
      if (const TextColumn* w = table.FindText("warning")) {
        for (const std::string& text : w->values) so->add_warnings(text);
      }
    }
    if (has("step_profile")) {  // absent in files that predate it
      RETURN_IF_ERROR(r.ReadTable("/sorting/step_profile", &table));
      RETURN_IF_ERROR(TableToRows(table, so->mutable_step_profile()));
    }
    // Shadow predictions: absent when the run had them off (or the file predates them).
    if (has("prediction_summary")) {
      RETURN_IF_ERROR(r.ReadTable("/sorting/prediction_summary", &table));
      RETURN_IF_ERROR(TableToRows(table, so->mutable_prediction_summary()));
      RETURN_IF_ERROR(r.ReadTable("/sorting/predictions", &table));
      RETURN_IF_ERROR(TableToRows(table, so->mutable_predictions()));
    }
  } else if (kind == "sweep") {
    Table table;
    RETURN_IF_ERROR(r.ReadTable("/sweep/table", &table));
    RETURN_IF_ERROR(TableToRows(table, results.mutable_sweep()->mutable_rows()));
  } else if (kind == "static_repose") {
    v1::StaticReposeResult* x = results.mutable_static_repose();
    Table table;
    RETURN_IF_ERROR(r.ReadTable("/static_repose/runs", &table));
    RETURN_IF_ERROR(TableToRows(table, x->mutable_runs()));
    RETURN_IF_ERROR(r.ReadTable("/static_repose/profile", &table));
    RETURN_IF_ERROR(TableToRows(table, x->mutable_profile()));
    RETURN_IF_ERROR(r.ReadTable("/static_repose/summary", &table));
    RETURN_IF_ERROR(TableToRows(table, x->mutable_summary()));
  } else if (kind == "rotating_drum") {
    v1::RotatingDrumResult* x = results.mutable_rotating_drum();
    Table table;
    RETURN_IF_ERROR(r.ReadTable("/rotating_drum/points", &table));
    RETURN_IF_ERROR(TableToRows(table, x->mutable_points()));
    RETURN_IF_ERROR(r.ReadTable("/rotating_drum/speeds", &table));
    RETURN_IF_ERROR(TableToRows(table, x->mutable_speeds()));
    RETURN_IF_ERROR(r.ReadTable("/rotating_drum/summary", &table));
    RETURN_IF_ERROR(TableToRows(table, x->mutable_summary()));
  } else if (kind == "plate_impact") {
    v1::PlateImpactResult* x = results.mutable_plate_impact();
    Table table;
    RETURN_IF_ERROR(r.ReadTable("/plate_impact/runs", &table));
    RETURN_IF_ERROR(TableToRows(table, x->mutable_runs()));
    RETURN_IF_ERROR(r.ReadTable("/plate_impact/summary", &table));
    RETURN_IF_ERROR(TableToRows(table, x->mutable_summary()));
  } else if (kind == "calibration") {
    v1::CalibrationResult* x = results.mutable_calibration();
    Table table;
    RETURN_IF_ERROR(r.ReadTable("/calibration/pairs", &table));
    RETURN_IF_ERROR(TableToRows(table, x->mutable_pairs()));
    RETURN_IF_ERROR(r.ReadTable("/calibration/stages", &table));
    RETURN_IF_ERROR(TableToRows(table, x->mutable_stages()));
    RETURN_IF_ERROR(r.ReadTable("/calibration/parameters", &table));
    RETURN_IF_ERROR(TableToRows(table, x->mutable_parameters()));
    RETURN_IF_ERROR(r.ReadTable("/calibration/verification", &table));
    RETURN_IF_ERROR(TableToRows(table, x->mutable_verification()));
    RETURN_IF_ERROR(r.ReadTable("/calibration/sensitivity", &table));
    RETURN_IF_ERROR(TableToRows(table, x->mutable_sensitivity()));
    RETURN_IF_ERROR(r.ReadTable("/calibration/summary", &table));
    RETURN_IF_ERROR(TableToRows(table, x->mutable_summary()));
  } else if (kind == "convergence") {
    v1::ConvergenceResult* x = results.mutable_convergence();
    Table table;
    RETURN_IF_ERROR(r.ReadTable("/convergence/table", &table));
    RETURN_IF_ERROR(TableToRows(table, x->mutable_rows()));
    RETURN_IF_ERROR(r.ReadTable("/convergence/orders", &table));
    RETURN_IF_ERROR(TableToRows(table, x->mutable_orders()));
    RETURN_IF_ERROR(r.ReadStringAttribute("/convergence", "subject", &text));
    x->set_subject(text);
    RETURN_IF_ERROR(r.ReadStringAttribute("/convergence", "reference", &text));
    x->set_reference(text);
    RETURN_IF_ERROR(r.ReadNumberAttribute("/convergence", "reference_uncertainty", &number));
    x->set_reference_uncertainty(number);
  } else {
    return Status::FailedPrecondition(path + ": run kind '" + kind + "' is not known to this build");
  }
  *out = std::move(results);
  return Status::Ok();
}

}  // namespace sorter::storage
