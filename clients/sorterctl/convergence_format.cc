#include "clients/sorterctl/convergence_format.h"

#include <cmath>
#include <cstdio>

#include "clients/sorterctl/number_format.h"
#include "clients/sorterctl/text_table.h"

namespace sorter::cli {
namespace {

// Errors and steps span many decades: three significant digits in e-notation.
std::string Sci(double v) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string Interval(const v1::ConvergenceRow& r) {
  if (!std::isfinite(r.interval_lo()) || !std::isfinite(r.interval_hi())) return "-";
  return "[" + Percent(r.interval_lo()) + ", " + Percent(r.interval_hi()) + "]";
}

}  // namespace

std::string FormatConvergenceTables(const v1::ConvergenceResult& result) {
  TextTable table({{"quantity", Align::kLeft},
                   {"integrator", Align::kLeft},
                   {"step [s]"},
                   {"tol"},
                   {"value"},
                   {"reference"},
                   {"error"},
                   {"unit", Align::kLeft},
                   {"95% [%]"},
                   {"wall [ms]"},
                   {"steps"},
                   {"order"}});
  for (const v1::ConvergenceRow& r : result.rows()) {
    table.AddRow({r.quantity(), r.integrator(), Sci(r.time_step()), r.tolerance() > 0 ? Sci(r.tolerance()) : "-",
                  std::isfinite(r.value()) ? Shortest(r.value()) : "-", Shortest(r.reference()), Sci(r.error()),
                  r.unit(), Interval(r), Fixed(r.wall_time_seconds() * 1e3, 3), std::to_string(r.steps()),
                  Fixed(r.observed_order(), 2)});
  }
  TextTable orders({{"quantity", Align::kLeft},
                    {"integrator", Align::kLeft},
                    {"fitted"},
                    {"formal"},
                    {"rows"},
                    {"smooth", Align::kLeft},
                    {"note", Align::kLeft}});
  for (const v1::ConvergenceOrderRow& o : result.orders()) {
    orders.AddRow({o.quantity(), o.integrator(), Fixed(o.fitted_order(), 2), Fixed(o.formal_order(), 0),
                   std::to_string(o.rows_fitted()), o.smooth() ? "yes" : "no", o.note()});
  }
  std::string out = "convergence " + result.subject() + " (reference: " + result.reference();
  if (result.reference_uncertainty() > 0) out += ", uncertainty " + Sci(result.reference_uncertainty());
  out += ")\n";
  out += table.empty() ? "(no rows)\n" : table.Render();
  if (!orders.empty()) out += "\nobserved orders\n" + orders.Render();
  return out;
}

}  // namespace sorter::cli
