#include "engine/sorting/valves/valve_bank.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <string>

namespace sorter::engine::sorting {

EngineError ValveBank::Build(const ValveBankConfig& config, ValveBank* out) {
  if (EngineError e = ValidateValveBankConfig(config); !e.ok()) return e;
  ValveBank bank;
  bank.config_ = config;
  if (config.mode == ValveMode::kLagged) {
    bank.lead_ = config.open_lag;
    bank.close_ramp_ = config.close_lag;
    bank.gap_ = config.close_lag + config.open_lag;
    bank.merge_ = config.lagged_overlap == LaggedOverlap::kMerge;
  }
  bank.nozzles_.resize(static_cast<size_t>(config.nozzle_count));
  bank.counters_.open_time.assign(static_cast<size_t>(config.nozzle_count), 0.0);
  *out = std::move(bank);
  return EngineError::Ok();
}

EngineError ValveBank::Command(int nozzle, uint32_t particle, double start, double end, double issued_at) {
  if (nozzle < 0 || nozzle >= nozzle_count())
    return EngineError::Invalid("valve_command.nozzle: must be in [0, " + std::to_string(nozzle_count() - 1) + "]");
  if (!std::isfinite(start)) return EngineError::Invalid("valve_command.requested_start: must be finite");
  if (!std::isfinite(end)) return EngineError::Invalid("valve_command.requested_end: must be finite");
  if (!std::isfinite(issued_at)) return EngineError::Invalid("valve_command.issued_at: must be finite");
  if (end < start) return EngineError::Invalid("valve_command.requested_end: must be >= requested_start");
  if (any_command_ && issued_at < last_issued_at_)
    return EngineError::Invalid("valve_command.issued_at: must not be earlier than the previous command's");
  any_command_ = true;
  last_issued_at_ = issued_at;

  ValveCommand c;
  c.nozzle = nozzle;
  c.particle = particle;
  c.requested_start = start;
  c.requested_end = end;
  c.issued_at = issued_at;
  Schedule(nozzles_[static_cast<size_t>(nozzle)], &c);

  ++counters_.commands;
  if (c.blocked) ++counters_.blocked;
  else ++counters_.activations;
  if (c.narrowed) ++counters_.narrowed;
  if (c.merged) ++counters_.merged;
  log_.push_back(c);
  return EngineError::Ok();
}

void ValveBank::Schedule(Nozzle& nz, ValveCommand* c) {
  std::vector<ValveWindow>& w = nz.windows;
  const double s = c->requested_start, e = c->requested_end, t_issue = c->issued_at;
  double& open_time = counters_.open_time[static_cast<size_t>(c->nozzle)];

  // [i0, i1): the windows that are not closed and overlap or touch the request (rule 2).
  // Everything before i0 ends before max(s, t_issue); everything from i1 on starts after e.
  const double reach = std::max(s, t_issue);
  const auto first = std::partition_point(w.begin() + static_cast<std::ptrdiff_t>(nz.head), w.end(),
                                          [reach](const ValveWindow& x) { return x.end < reach; });
  size_t i0 = static_cast<size_t>(first - w.begin());
  size_t i1 = i0;
  if (merge_) {
    while (i1 < w.size() && w[i1].start <= e) ++i1;
  } else {
    // Narrow/block (rule 3 only): prev is the last window that starts at or before the
    // earliest start the valve can reach, next the first after it, overlapping or not.
    const double earliest = std::max(s, t_issue + lead_);
    const auto next = std::partition_point(w.begin() + static_cast<std::ptrdiff_t>(nz.head), w.end(),
                                           [earliest](const ValveWindow& x) { return x.start <= earliest; });
    i0 = i1 = static_cast<size_t>(next - w.begin());
  }

  // Limits from rule 1 and from the neighbours' gaps (rule 3).
  double lowest_start = t_issue + lead_;
  if (i0 > nz.head) lowest_start = std::max(lowest_start, w[i0 - 1].end + gap_);
  else if (nz.forgot_any) lowest_start = std::max(lowest_start, nz.forgotten_end + gap_);
  const double highest_end = i1 < w.size() ? w[i1].start - gap_ : std::numeric_limits<double>::infinity();

  if (i1 > i0) {
    // Fuse. The fused windows already respect the neighbours' gaps, so the limits can
    // only stop an extension, never shrink what was scheduled.
    const double lo = w[i0].start, hi = w[i1 - 1].end;
    const double a = s < lo ? std::min(lo, std::max(s, lowest_start)) : lo;
    const double b = e > hi ? std::max(hi, std::min(e, highest_end)) : hi;
    double fused_time = 0.0;
    for (size_t k = i0; k < i1; ++k) fused_time += w[k].end - w[k].start;
    open_time += (b - a) - fused_time;
    counters_.openings -= static_cast<long long>(i1 - i0) - 1;
    w[i0] = ValveWindow{a, b};
    w.erase(w.begin() + static_cast<std::ptrdiff_t>(i0 + 1), w.begin() + static_cast<std::ptrdiff_t>(i1));
    c->merged = true;
    c->effective_start = std::max(s, a);
    c->effective_end = std::min(e, b);
  } else {
    const double a = std::max(s, lowest_start);
    const double b = std::min(e, highest_end);
    if (a > b) {
      c->blocked = true;
      c->effective_start = std::numeric_limits<double>::quiet_NaN();
      c->effective_end = std::numeric_limits<double>::quiet_NaN();
      return;
    }
    w.insert(w.begin() + static_cast<std::ptrdiff_t>(i0), ValveWindow{a, b});
    open_time += b - a;
    ++counters_.openings;
    c->effective_start = a;
    c->effective_end = b;
  }
  c->narrowed = c->effective_start > s || c->effective_end < e;
}

double ValveBank::OpeningFraction(int nozzle, double t) const {
  assert(nozzle >= 0 && nozzle < nozzle_count());
  const Nozzle& nz = nozzles_[static_cast<size_t>(nozzle)];
  // The first retained window whose closing ramp has not ended by t is the only one that
  // can be non-zero at t (windows are at least `gap` apart).
  const double close_ramp = close_ramp_;
  const auto it = std::partition_point(nz.windows.begin() + static_cast<std::ptrdiff_t>(nz.head), nz.windows.end(),
                                       [t, close_ramp](const ValveWindow& x) { return x.end + close_ramp < t; });
  if (it == nz.windows.end()) return 0.0;
  return WindowStrength(*it, lead_, close_ramp_, t);
}

bool ValveBank::AnyOpen(double t) const {
  for (int n = 0; n < nozzle_count(); ++n)
    if (OpeningFraction(n, t) > 0.0) return true;
  return false;
}

void ValveBank::Fractions(double t, std::vector<double>* out) const {
  out->resize(nozzles_.size());
  for (int n = 0; n < nozzle_count(); ++n) (*out)[static_cast<size_t>(n)] = OpeningFraction(n, t);
}

void ValveBank::Forget(double t) {
  // Compact a nozzle's vector once the dropped prefix is both long and most of it, so
  // each window is moved O(1) times on average.
  constexpr size_t kCompactAfter = 16;
  for (Nozzle& nz : nozzles_) {
    std::vector<ValveWindow>& w = nz.windows;
    while (nz.head < w.size() && w[nz.head].end + close_ramp_ < t) {
      nz.forgotten_end = w[nz.head].end;
      nz.forgot_any = true;
      ++nz.head;
    }
    if (nz.head >= kCompactAfter && 2 * nz.head >= w.size()) {
      w.erase(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(nz.head));
      nz.head = 0;
    }
  }
}

std::span<const ValveWindow> ValveBank::Windows(int nozzle) const {
  assert(nozzle >= 0 && nozzle < nozzle_count());
  const Nozzle& nz = nozzles_[static_cast<size_t>(nozzle)];
  return std::span<const ValveWindow>(nz.windows).subspan(nz.head);
}

namespace {

void SaveCommand(StateWriter& w, const ValveCommand& c) {
  w.Pod<int32_t>(c.nozzle);
  w.Pod(c.particle);
  w.Pod(c.requested_start);
  w.Pod(c.requested_end);
  w.Pod(c.effective_start);
  w.Pod(c.effective_end);
  w.Bool(c.narrowed);
  w.Bool(c.blocked);
  w.Bool(c.merged);
  w.Pod(c.issued_at);
}

bool LoadCommand(StateReader& r, ValveCommand* c) {
  int32_t nozzle = 0;
  if (!r.Pod(&nozzle)) return false;
  c->nozzle = nozzle;
  return r.Pod(&c->particle) && r.Pod(&c->requested_start) && r.Pod(&c->requested_end) &&
         r.Pod(&c->effective_start) && r.Pod(&c->effective_end) && r.Bool(&c->narrowed) && r.Bool(&c->blocked) &&
         r.Bool(&c->merged) && r.Pod(&c->issued_at);
}

}  // namespace

void ValveBank::SaveState(StateWriter* w) const {
  w->Section("valve_bank");
  w->Size(nozzles_.size());
  w->Pod(lead_);
  w->Pod(close_ramp_);
  w->Pod(gap_);
  for (const Nozzle& nz : nozzles_) {
    w->Vector(nz.windows, [](StateWriter& o, const ValveWindow& x) {
      o.Pod(x.start);
      o.Pod(x.end);
    });
    w->Size(nz.head);
    w->Pod(nz.forgotten_end);
    w->Bool(nz.forgot_any);
  }
  w->Vector(log_, SaveCommand);
  w->Pod<int64_t>(counters_.commands);
  w->Pod<int64_t>(counters_.activations);
  w->Pod<int64_t>(counters_.narrowed);
  w->Pod<int64_t>(counters_.blocked);
  w->Pod<int64_t>(counters_.merged);
  w->Pod<int64_t>(counters_.openings);
  w->PodVector(counters_.open_time);
  w->Pod(last_issued_at_);
  w->Bool(any_command_);
}

EngineError ValveBank::LoadState(StateReader* r) {
  size_t count = 0;
  double lead = 0.0, close_ramp = 0.0, gap = 0.0;
  if (!r->Section("valve_bank") || !r->Size(&count) || !r->Pod(&lead) || !r->Pod(&close_ramp) || !r->Pod(&gap)) {
    return r->error();
  }
  if (count != nozzles_.size() || lead != lead_ || close_ramp != close_ramp_ || gap != gap_) {
    r->Fail("the valve bank state belongs to another valve configuration");
    return r->error();
  }
  std::vector<Nozzle> nozzles(count);
  for (Nozzle& nz : nozzles) {
    if (!r->Vector(
            &nz.windows, [](StateReader& in, ValveWindow* x) { return in.Pod(&x->start) && in.Pod(&x->end); },
            2 * sizeof(double)) ||
        !r->Size(&nz.head) || !r->Pod(&nz.forgotten_end) || !r->Bool(&nz.forgot_any)) {
      return r->error();
    }
    if (nz.head > nz.windows.size()) {
      r->Fail("a nozzle's retained windows start past its schedule");
      return r->error();
    }
  }
  std::vector<ValveCommand> log;
  ValveCounters counters;
  int64_t v[6] = {};
  double last_issued_at = 0.0;
  bool any_command = false;
  if (!r->Vector(&log, LoadCommand, 4) || !r->Pod(&v[0]) || !r->Pod(&v[1]) || !r->Pod(&v[2]) || !r->Pod(&v[3]) ||
      !r->Pod(&v[4]) || !r->Pod(&v[5]) || !r->PodVector(&counters.open_time) || !r->Pod(&last_issued_at) ||
      !r->Bool(&any_command)) {
    return r->error();
  }
  if (counters.open_time.size() != count) {
    r->Fail("the valve bank's open times do not match its nozzles");
    return r->error();
  }
  for (const ValveCommand& c : log) {
    if (c.nozzle < 0 || static_cast<size_t>(c.nozzle) >= count) {
      r->Fail("a logged command names nozzle " + std::to_string(c.nozzle));
      return r->error();
    }
  }
  counters.commands = v[0];
  counters.activations = v[1];
  counters.narrowed = v[2];
  counters.blocked = v[3];
  counters.merged = v[4];
  counters.openings = v[5];
  nozzles_ = std::move(nozzles);
  log_ = std::move(log);
  counters_ = std::move(counters);
  last_issued_at_ = last_issued_at;
  any_command_ = any_command;
  return EngineError::Ok();
}

}  // namespace sorter::engine::sorting
