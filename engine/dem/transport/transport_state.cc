#include "engine/dem/transport/transport_state.h"

#include <type_traits>

#include "engine/dem/transport/config_fingerprint.h"


namespace sorter::engine::dem {

static_assert(std::is_trivially_copyable_v<TransportPointSummary>, "points are written as plain values");

uint64_t TransportConfigFingerprint(const TransportStudyConfig& c) {
  StateWriter w("transport-config");
  // (The geometry's belt_velocity is overridden by each point's: c.belt_velocities.)
  WriteSceneGeometryFingerprint(c.geometry, &w);
  w.PodVector(c.belt_velocities);
  w.PodVector(c.mass_flows);
  w.Vector(c.materials, [](StateWriter& o, const TransportMaterial& m) {
    o.String(m.name);
    o.String(m.pair_code);
    o.Pod(m.mass_fraction);
    o.Vector(m.library.templates, [](StateWriter& t, const ClumpTemplate& tpl) {
      t.DenseVector(tpl.offsets);
      t.PodVector(tpl.radii);
    });
  });
  WriteDemSettingsFingerprint(c.dem, c.gravity, &w);
  w.Dense(c.feed_box.min);
  w.Dense(c.feed_box.max);
  for (double v : {c.duration, c.warmup, c.edge_x, c.histogram_max_velocity, c.occupancy_window_length,
                   c.occupancy_cell, c.sample_interval}) {
    w.Pod(v);
  }
  w.Pod<int32_t>(c.histogram_bins);
  w.Pod(c.seed);
  return StateChecksum(w.Finish());
}

void WriteTransportHeader(const TransportStateHeader& h, StateWriter* w) {
  WriteVersionedSection(w, "transport_study", kTransportStateVersion);
  w->Pod(h.point);
  w->Pod(h.point_count);
  w->Pod(h.step);
  w->Pod(h.step_count);
  w->Pod(h.time);
  w->Pod(h.threads);
  w->Pod(h.fingerprint);
}

EngineError ReadTransportHeader(StateReader* r, TransportStateHeader* h) {
  if (!ReadVersionedSection(r, "transport_study", "transport", kTransportStateVersion, &h->engine_version)) {
    return r->error();
  }
  h->version = kTransportStateVersion;
  if (!r->Pod(&h->point) || !r->Pod(&h->point_count) || !r->Pod(&h->step) || !r->Pod(&h->step_count) ||
      !r->Pod(&h->time) || !r->Pod(&h->threads) || !r->Pod(&h->fingerprint)) {
    return r->error();
  }
  return EngineError::Ok();
}

void WriteTransportRows(const TransportStudyResult& rows, StateWriter* w) {
  w->Section("transport_rows");
  w->Vector(rows.edge, [](StateWriter& o, const TransportEdgeStats& e) {
    o.Pod(e.belt_velocity);
    o.Pod(e.mass_flow);
    o.String(e.material);
    o.Pod<int64_t>(e.count);
    for (double v : {e.mass_flow_at_edge, e.mean_velocity, e.velocity_std, e.velocity_p05, e.velocity_p95,
                     e.mean_lateral_velocity, e.occupancy, e.slip}) {
      o.Pod(v);
    }
  });
  w->PodVector(rows.points);
  w->Vector(rows.histogram, [](StateWriter& o, const TransportHistogramBin& b) {
    o.Pod(b.belt_velocity);
    o.Pod(b.mass_flow);
    o.String(b.material);
    o.Pod(b.velocity_lo);
    o.Pod(b.velocity_hi);
    o.Pod<int64_t>(b.count);
    o.Pod(b.fraction);
  });
  w->Vector(rows.time_series, [](StateWriter& o, const TransportTimeSample& t) {
    o.Pod(t.belt_velocity);
    o.Pod(t.mass_flow);
    o.Pod(t.time);
    o.String(t.material);
    o.Pod<int64_t>(t.crossings);
    o.Pod(t.mean_velocity);
    o.Pod(t.occupancy);
    o.Pod<int64_t>(t.clumps_in_scene);
  });
}

bool ReadTransportRows(StateReader* r, TransportStudyResult* rows) {
  if (!r->Section("transport_rows")) return false;
  const bool edge_ok = r->Vector(&rows->edge, [](StateReader& in, TransportEdgeStats* e) {
    int64_t count = 0;
    const bool ok = in.Pod(&e->belt_velocity) && in.Pod(&e->mass_flow) && in.String(&e->material) && in.Pod(&count) &&
                    in.Pod(&e->mass_flow_at_edge) && in.Pod(&e->mean_velocity) && in.Pod(&e->velocity_std) &&
                    in.Pod(&e->velocity_p05) && in.Pod(&e->velocity_p95) && in.Pod(&e->mean_lateral_velocity) &&
                    in.Pod(&e->occupancy) && in.Pod(&e->slip);
    e->count = count;
    return ok;
  });
  if (!edge_ok || !r->PodVector(&rows->points)) return false;
  const bool histogram_ok = r->Vector(&rows->histogram, [](StateReader& in, TransportHistogramBin* b) {
    int64_t count = 0;
    const bool ok = in.Pod(&b->belt_velocity) && in.Pod(&b->mass_flow) && in.String(&b->material) &&
                    in.Pod(&b->velocity_lo) && in.Pod(&b->velocity_hi) && in.Pod(&count) && in.Pod(&b->fraction);
    b->count = count;
    return ok;
  });
  if (!histogram_ok) return false;
  return r->Vector(&rows->time_series, [](StateReader& in, TransportTimeSample* t) {
    int64_t crossings = 0, clumps = 0;
    const bool ok = in.Pod(&t->belt_velocity) && in.Pod(&t->mass_flow) && in.Pod(&t->time) &&
                    in.String(&t->material) && in.Pod(&crossings) && in.Pod(&t->mean_velocity) &&
                    in.Pod(&t->occupancy) && in.Pod(&clumps);
    t->crossings = crossings;
    t->clumps_in_scene = clumps;
    return ok;
  });
}

}  // namespace sorter::engine::dem
