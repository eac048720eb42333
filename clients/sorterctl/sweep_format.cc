#include "clients/sorterctl/sweep_format.h"

#include <google/protobuf/descriptor.h>

#include <charconv>
#include <cmath>
#include <cstdio>

#include "clients/sorterctl/number_format.h"
#include "clients/sorterctl/text_table.h"

namespace sorter::cli {
namespace {

}  // namespace

std::string FormatSweepTable(const v1::SweepResult& result) {
  TextTable table({{"#"},
                   {"v_belt [m/s]"},
                   {"m_dot [g/s]"},
                   {"mixture", Align::kLeft},
                   {"model", Align::kLeft},
                   {"valves", Align::kLeft},
                   {"state", Align::kLeft},
                   {"TNR [%]"},
                   {"TPR [%]"},
                   {"lost rej/acc [%]"},
                   {"activations"},
                   {"narrowed [%]"},
                   {"v_p [m/s]"},
                   {"wall [s]"},
                   {"job", Align::kLeft}});
  int succeeded = 0;
  for (int i = 0; i < result.rows_size(); ++i) {
    const v1::SweepRow& r = result.rows(i);
    if (r.state() == "SUCCEEDED") ++succeeded;
    const std::string lost = std::isfinite(r.reject_lost_share()) || std::isfinite(r.accept_lost_share())
                                 ? Percent(r.reject_lost_share()) + "/" + Percent(r.accept_lost_share())
                                 : "-";
    const std::string job = r.child_job().rfind("jobs/", 0) == 0 ? r.child_job().substr(5) : r.child_job();
    table.AddRow({std::to_string(i), Fixed(r.belt_velocity(), 2), Fixed(r.mass_flow() * 1e3, 0),
                  r.mixture().empty() ? "-" : r.mixture(), r.model(), r.valve_mode(), r.state(),
                  RateWithInterval(r.tnr(), r.tnr_lo(), r.tnr_hi()), RateWithInterval(r.tpr(), r.tpr_lo(), r.tpr_hi()),
                  lost, r.activations() >= 0 ? std::to_string(r.activations()) : "-", Percent(r.narrowed_share()),
                  Fixed(r.measured_particle_velocity(), 3), Fixed(r.wall_time_seconds(), 1), job});
  }
  return "sweep (" + std::to_string(result.rows_size()) + " points, " + std::to_string(succeeded) + " succeeded)\n" +
         table.Render();
}

std::string FormatSweepCsv(const v1::SweepResult& result) {
  const google::protobuf::Descriptor* d = v1::SweepRow::descriptor();
  std::string out;
  for (int i = 0; i < d->field_count(); ++i) out += (i > 0 ? "," : "") + d->field(i)->name();
  out += '\n';
  for (const v1::SweepRow& row : result.rows()) {
    const google::protobuf::Reflection* r = row.GetReflection();
    for (int i = 0; i < d->field_count(); ++i) {
      const google::protobuf::FieldDescriptor* f = d->field(i);
      if (i > 0) out += ',';
      switch (f->cpp_type()) {
        case google::protobuf::FieldDescriptor::CPPTYPE_STRING: out += CsvText(r->GetString(row, f)); break;
        case google::protobuf::FieldDescriptor::CPPTYPE_DOUBLE: out += Shortest(r->GetDouble(row, f)); break;
        case google::protobuf::FieldDescriptor::CPPTYPE_INT64: out += std::to_string(r->GetInt64(row, f)); break;
        default: break;  // SweepRow holds only strings, doubles and int64
      }
    }
    out += '\n';
  }
  return out;
}

}  // namespace sorter::cli
