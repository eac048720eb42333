#include "scenario/sorting_validation.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "engine/adjust/sorter_geometry_2d.h"
#include "engine/sorting/run/sorting_config.h"
#include "scenario/lift_validation.h"
#include "scenario/transport_validation.h"

namespace sorter::scenario {

// Snapshot frames of one sorting run (each up to a few MB at 500 g/s).
constexpr double kMaxSortingSnapshotFrames = 1e4;
namespace {

// The engine's config is the single source of defaults (header-only use).
const engine::sorting::SortingRunConfig& Defaults() {
  static const engine::sorting::SortingRunConfig d;
  return d;
}

// Display values to 1e-6, so that messages do not show rounding noise (2.15, not
// 2.1500000000000004).
std::string Rounded(double v) { return Num(std::round(v * 1e6) / 1e6); }
// A minimum rounded up to 1e-3, so that the value shown passes.
std::string RoundedUp(double v) { return Num(std::ceil(v * 1e3 - 1e-6) / 1e3); }

// One effective value: the given one (when present), else the default; `ok` is false when
// a given value is out of range, and the rules that depend on it are then skipped (its own
// range check reports it).
struct Value {
  double v = 0.0;
  bool ok = true;
};
Value Eff(bool has, double value, const Interval& range, double fallback) {
  if (!has) return {fallback, true};
  if (!range.Contains(value)) return {fallback, false};
  return {value, true};
}

std::string ScenarioPath(const std::string& run_path) { return run_path.substr(0, run_path.rfind('.')); }

std::string DefaultLibraryOf(const v1::TransportFeed& f) {
  return f.clump_library().empty() ? f.material() : f.clump_library();
}

const v1::Material* FindMaterial(const v1::Scenario& s, const std::string& name) {
  for (const v1::Material& m : s.materials()) {
    if (m.name() == name) return &m;
  }
  return nullptr;
}

// The feed a sorting run uses: its entries, or every scenario material by name (the
// transport rule). Each with the path to report it under.
struct FeedEntry {
  std::string path;
  std::string material, library;
};
std::vector<FeedEntry> EffectiveFeed(const std::string& p, const v1::SortingRun& run, const v1::Scenario& s) {
  std::vector<FeedEntry> out;
  const std::string fp = Field(p, "feed");
  if (run.feed_size() == 0) {
    for (const v1::Material& m : s.materials()) out.push_back({fp, m.name(), m.name()});
    return out;
  }
  for (int i = 0; i < run.feed_size(); ++i) {
    out.push_back({Field(Index(fp, i), "material"), run.feed(i).material(), DefaultLibraryOf(run.feed(i))});
  }
  return out;
}

bool IsFinite(const v1::Vector3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

std::string Names(const std::vector<FeedEntry>& feed) {
  std::string s;
  for (const FeedEntry& f : feed) s += (s.empty() ? "" : ", ") + f.material;
  return s;
}

void CheckScalars(Checker& c, const std::string& p, const v1::SortingRun& run, double* duration) {
  const auto& d = Defaults();
  if (run.has_belt_velocity()) c.Real(Field(p, "belt_velocity"), run.belt_velocity(), OC(0, 10), "m/s");
  if (run.has_mass_flow()) c.Real(Field(p, "mass_flow"), run.mass_flow(), CC(0, 5), "kg/s");
  bool duration_ok = true;
  if (run.has_duration()) duration_ok = c.Real(Field(p, "duration"), run.duration(), OC(0, 600), "s");
  *duration = duration_ok && run.has_duration() ? run.duration() : d.duration;
  if (run.has_warmup() || run.has_duration()) {
    const double warmup = run.has_warmup() ? run.warmup() : d.warmup;
    const std::string unit = run.has_warmup() ? "s" : "s (the default warmup " + Num(d.warmup) + " s needs a longer duration)";
    c.Real(Field(p, "warmup"), warmup, CO(0, *duration), unit.c_str());
  }
  if (run.has_rate_sample_interval()) {
    c.Real(Field(p, "rate_sample_interval"), run.rate_sample_interval(), CC(1e-3, *duration), "s (up to duration)");
  }
  if (run.has_recheck_sample()) c.Int(Field(p, "recheck_sample"), run.recheck_sample(), 0, 1000);
  if (run.has_snapshot_interval() && run.snapshot_interval() != 0.0 &&
      c.Real(Field(p, "snapshot_interval"), run.snapshot_interval(), OC(0, *duration), "s (up to duration)") &&
      *duration / run.snapshot_interval() > kMaxSortingSnapshotFrames) {
    c.Fail(Field(p, "snapshot_interval"), "at most " + Num(kMaxSortingSnapshotFrames) + " frames, got " +
                                              Num(std::ceil(*duration / run.snapshot_interval())));
  }
  if (run.has_target_interval_width()) {
    c.Real(Field(p, "target_interval_width"), run.target_interval_width(), CC(0, 1), "");
  }
  c.Enum(Field(p, "arrangement"), run.arrangement(), v1::ArrangementMode_descriptor(), false);
  c.Enum(Field(p, "drag_area"), run.drag_area(), v1::DragArea_descriptor(), false);
  c.Enum(Field(p, "containers"), run.containers(), v1::ContainerModel_descriptor(), false);
  if (run.containers() == v1::CONTAINER_MODEL_WALLED && run.arrangement() != v1::ARRANGEMENT_MODE_EXPLICIT) {
    c.Fail(Field(p, "containers"), "CONTAINER_MODEL_WALLED needs arrangement ARRANGEMENT_MODE_EXPLICIT: the walls are "
                                   "built before the warm-up that an optimised arrangement waits for");
  }
}

// Model and valve mode: required here (a sorting run's result depends on both too much for
// a silent default); unknown values are reported by the scenario-wide check.
void CheckSortingSettings(Checker& c, const std::string& sp, const v1::Scenario& s) {
  const std::string so = Field(sp, "sorting");
  auto allowed = [](const google::protobuf::EnumDescriptor* type) {
    std::string names;
    for (int i = 0; i < type->value_count(); ++i) {
      if (type->value(i)->number() == 0) continue;
      names += (names.empty() ? "" : ", ") + type->value(i)->name();
    }
    return names;
  };
  if (s.sorting().model() == v1::SORTING_MODEL_UNSPECIFIED) {
    c.Fail(Field(so, "model"), "required for a sorting run; allowed: " + allowed(v1::SortingModel_descriptor()));
  }
  if (s.sorting().valve_mode() == v1::VALVE_MODE_UNSPECIFIED) {
    c.Fail(Field(so, "valve_mode"), "required for a sorting run; allowed: " + allowed(v1::ValveMode_descriptor()));
  }
}

void CheckFeedClasses(Checker& c, const std::vector<FeedEntry>& feed, const v1::Scenario& s) {
  for (const FeedEntry& f : feed) {
    const v1::Material* m = FindMaterial(s, f.material);
    if (m == nullptr || m->particle_class() != v1::PARTICLE_CLASS_UNSPECIFIED) continue;
    c.Fail(f.path, "material \"" + f.material.substr(0, 80) +
                       "\" has no particle_class: a sorting run needs the class of every feed material "
                       "(PARTICLE_CLASS_ACCEPT or PARTICLE_CLASS_REJECT)");
  }
}

void CheckParticles(Checker& c, const std::string& p, const v1::SortingRun& run, const std::vector<FeedEntry>& feed,
                    bool mass_flow_zero) {
  const std::string pp = Field(p, "particles");
  if (mass_flow_zero && run.particles_size() == 0) {
    c.Fail(Field(p, "mass_flow"), "0 feeds nothing: give particles, or a mass flow in (0, 5] kg/s");
  }
  if (!c.MaxSize(pp, run.particles_size(), kMaxSortingParticles, "particles")) return;
  for (int i = 0; i < run.particles_size(); ++i) {
    const v1::SortingParticle& q = run.particles(i);
    const std::string path = Index(pp, i);
    const auto it = std::find_if(feed.begin(), feed.end(), [&](const FeedEntry& f) { return f.material == q.material(); });
    if (it == feed.end()) {
      c.Fail(Field(path, "material"), (q.material().empty() ? std::string("required: ") : std::string("must be ")) +
                                          "a feed material (" + Names(feed) + ")" +
                                          (q.material().empty() ? "" : ", got \"" + q.material().substr(0, 80) + "\""));
    } else if (const int n = BuiltinClumpTemplateCountForValidation(it->library); n > 0) {
      // Unknown libraries are reported on the feed entry.
      c.Int(Field(path, "template_index"), q.template_index(), 0, n - 1);
    }
    if (!IsFinite(q.position())) c.Fail(Field(path, "position"), "must be finite");
    if (!IsFinite(q.velocity())) c.Fail(Field(path, "velocity"), "must be finite");
  }
}

// The arrangement the geometry rules look at, and where its moving parts are named.
struct Arrangement {
  Value nozzle_x{0.0, false}, beta{0.0, false}, reject_x{0.0, false}, alpha{0.0, false};
  Value accept_x{0.0, false};  // only with EXPLICIT
  bool has_accept_x = false;
  std::string nozzle_x_path, reject_x_path, accept_x_path;
};

void CheckExplicitArrangement(Checker& c, const std::string& ep, const v1::SortingArrangement& a, Arrangement* out) {
  out->nozzle_x = {a.nozzle_x(), c.Real(Field(ep, "nozzle_x"), a.nozzle_x(), CC(-0.5, 1), "m")};
  out->beta = {a.jet_angle_deg(), c.Real(Field(ep, "jet_angle_deg"), a.jet_angle_deg(), CC(-90, 90), "deg")};
  out->reject_x = {a.reject_x(), c.Real(Field(ep, "reject_x"), a.reject_x(), CC(-0.5, 2), "m")};
  out->alpha = {a.opening_angle_deg(),
                c.Real(Field(ep, "opening_angle_deg"), a.opening_angle_deg(), OO(0, 180), "deg")};
  out->accept_x = {a.accept_x(), c.Real(Field(ep, "accept_x"), a.accept_x(), CC(-0.5, 3), "m")};
  c.Real(Field(ep, "activation_x"), a.activation_x(), CC(0, 1), "m");
  c.Real(Field(ep, "activation_duration"), a.activation_duration(), OC(0, 0.1), "s");
  out->has_accept_x = true;
  out->nozzle_x_path = Field(ep, "nozzle_x");
  out->reject_x_path = Field(ep, "reject_x");
  out->accept_x_path = Field(ep, "accept_x");
}

void CheckArrangementMode(Checker& c, const std::string& p, const std::string& sp, const v1::SortingRun& run,
                          const v1::Scenario& s, Arrangement* out) {
  const bool is_explicit = run.arrangement() == v1::ARRANGEMENT_MODE_EXPLICIT;
  const std::string ep = Field(p, "explicit_arrangement");
  if (is_explicit) {
    if (!run.has_explicit_arrangement()) {
      c.Fail(ep, "required with arrangement = ARRANGEMENT_MODE_EXPLICIT");
      out->has_accept_x = true;  // no geometry to check, and no accept rule of OPTIMISE either
    } else {
      CheckExplicitArrangement(c, ep, run.explicit_arrangement(), out);
    }
    if (run.has_adjustment()) {
      c.Fail(Field(p, "adjustment"), "optimiser settings apply only with arrangement = ARRANGEMENT_MODE_OPTIMISE");
    }
    return;
  }
  if (run.has_explicit_arrangement()) {
    c.Fail(ep, "only with arrangement = ARRANGEMENT_MODE_EXPLICIT (the optimiser starts from scenario.sorter)");
  }
  if (run.has_adjustment()) {
    const std::string ap = Field(p, "adjustment");
    if (run.adjustment().has_population()) c.Int(Field(ap, "population"), run.adjustment().population(), 4, 10000);
    if (run.adjustment().has_max_generations()) {
      c.Int(Field(ap, "max_generations"), run.adjustment().max_generations(), 1, 10000);
    }
    c.Enum(Field(ap, "representative_pairing"), run.adjustment().representative_pairing(),
           v1::RepresentativePairing_descriptor(), false);
    if (run.adjustment().has_clearance()) CheckClearance(c, Field(ap, "clearance"), run.adjustment().clearance());
    if (run.adjustment().has_opening_margin()) {
      CheckOpeningMargin(c, Field(ap, "opening_margin"), run.adjustment().opening_margin(), s);
    }
  }
  // The initial arrangement of scenario.sorter, which the optimiser moves.
  const auto& a = Defaults().arrangement;
  const v1::NozzleBar& nb = s.sorter().nozzle_bar();
  const v1::RejectContainer& rc = s.sorter().reject_container();
  const std::string nbp = Field(Field(sp, "sorter"), "nozzle_bar");
  const std::string rcp = Field(Field(sp, "sorter"), "reject_container");
  out->nozzle_x = Eff(nb.has_x(), nb.x(), CC(-0.5, 1), a.nozzle.x);
  out->beta = Eff(nb.has_jet_angle_deg(), nb.jet_angle_deg(), CC(-90, 90), a.nozzle.jet_angle_deg);
  out->reject_x = Eff(rc.has_x(), rc.x(), CC(-0.5, 2), a.reject.x);
  out->alpha = Eff(rc.has_opening_angle_deg(), rc.opening_angle_deg(), OO(0, 180), a.reject.opening_angle_deg);
  out->nozzle_x_path = Field(nbp, "x");
  out->reject_x_path = Field(rcp, "x");
}

void CheckDetection(Checker& c, const std::string& p, const v1::SortingRun& run, const v1::Scenario& s,
                    double belt_length, Value belt_velocity) {
  const auto& d = Defaults().detection;
  const v1::Detection& det = run.detection();
  const std::string dp = Field(p, "detection");
  const Value detect_x = Eff(det.has_detect_x(), det.detect_x(), CC(-belt_length, 0), d.detect_x);
  if (det.has_detect_x()) {
    c.Real(Field(dp, "detect_x"), det.detect_x(), CC(-belt_length, 0), "m (from -belt.length to the edge)");
  }
  const Value camera = Eff(det.has_camera_length(), det.camera_length(), OC(0, belt_length), d.camera_length);
  if (det.has_camera_length()) {
    c.Real(Field(dp, "camera_length"), det.camera_length(), OC(0, belt_length), "m (up to sorter.belt.length)");
  }
  const bool tracking = s.sorting().model() == v1::SORTING_MODEL_TRACKING;
  if (tracking && detect_x.ok && camera.ok && detect_x.v - camera.v < -belt_length) {
    c.Fail(Field(dp, "camera_length"), "the camera area [" + Rounded(detect_x.v - camera.v) + ", " + Num(detect_x.v) +
                                           "] m must lie on the belt (x >= " + Num(-belt_length) + " m)");
  }
  bool rate_ok = true;
  if (det.has_frame_rate()) rate_ok = c.Real(Field(dp, "frame_rate"), det.frame_rate(), CC(1, 1e5), "Hz");
  if (det.has_mean_particle_velocity()) {
    c.Real(Field(dp, "mean_particle_velocity"), det.mean_particle_velocity(), CC(0, 20), "m/s");
  }
  if (det.has_position_noise()) c.Real(Field(dp, "position_noise"), det.position_noise(), CC(0, 0.01), "m");
  if (det.has_misclassification()) c.Real(Field(dp, "misclassification"), det.misclassification(), CC(0, 0.5), "");
  if (det.has_tracking_measurement_sigma()) {
    c.Real(Field(dp, "tracking_measurement_sigma"), det.tracking_measurement_sigma(), CC(1e-6, 0.01), "m");
  }
  if (det.has_max_nozzles()) c.Int(Field(dp, "max_nozzles"), det.max_nozzles(), 1, 3);

  // Checked with permanently open nozzles too: the tracker runs on the camera regardless.
  if (!tracking || !rate_ok || !camera.ok || !belt_velocity.ok) return;
  const double rate = det.has_frame_rate() ? det.frame_rate() : d.frame_rate;
  const double minimum = TrackingMinimumFrameRate(belt_velocity.v, camera.v);
  // A relative tolerance so that the minimum the message shows, given back, passes.
  if (rate < minimum * (1.0 - 1e-9)) {
    c.Fail(Field(dp, "frame_rate"),
           std::string(det.has_frame_rate() ? "" : "the default ") + Num(rate) +
               " Hz is too low to see a particle twice in the " + Num(camera.v) + " m camera area at up to " +
               Rounded(TrackingMaxParticleVelocity(belt_velocity.v)) + " m/s; at least " + RoundedUp(minimum) +
               " Hz (2 v_max / camera_length, v_max = 1.5 belt_velocity + 0.5 m/s)");
  }
}

// The sorter parts the geometry rules need, effective; `ok` false when one is out of range.
struct SorterParts {
  double belt_length, belt_width;
  Value count, pitch, nozzle_z;
  Value reject_z, opening_length, reject_depth;
  Value accept_z, accept_width, accept_depth;
};

SorterParts EffectiveSorterParts(const v1::Sorter& s) {
  const auto& d = Defaults();
  SorterParts out{};
  out.belt_length = Eff(s.belt().has_length(), s.belt().length(), OC(0, 10), d.geometry.belt_length).v;
  out.belt_width = Eff(s.belt().has_width(), s.belt().width(), OC(0, 5), d.geometry.belt_width).v;
  const v1::NozzleBar& nb = s.nozzle_bar();
  out.count = Eff(nb.has_nozzle_count(), nb.nozzle_count(), CC(1, 1024), d.nozzle_count);
  out.pitch = Eff(nb.has_pitch(), nb.pitch(), OC(0, 0.1), d.nozzle_pitch);
  out.nozzle_z = Eff(nb.has_z(), nb.z(), CC(-1, 1), d.arrangement.nozzle.z);
  const v1::RejectContainer& rc = s.reject_container();
  out.reject_z = Eff(rc.has_z(), rc.z(), CC(-2, 1), d.arrangement.reject.z);
  out.opening_length = Eff(rc.has_opening_length(), rc.opening_length(), OC(0, 1), d.arrangement.reject.opening_length);
  out.reject_depth = Eff(rc.has_depth(), rc.depth(), OC(0, 2), d.arrangement.reject.depth);
  const v1::AcceptContainer& ac = s.accept_container();
  out.accept_z = Eff(ac.has_z(), ac.z(), CC(-3, 0), d.arrangement.accept.z);
  out.accept_width = Eff(ac.has_opening_width(), ac.opening_width(), OC(0, 2), d.arrangement.accept.opening_width);
  out.accept_depth = Eff(ac.has_depth(), ac.depth(), OC(0, 2), d.arrangement.accept.depth);
  return out;
}

engine::Quad BeltSlab(double belt_length) {
  return {Eigen::Vector2d(-belt_length, -kBeltSlabThickness), Eigen::Vector2d(0, -kBeltSlabThickness),
          Eigen::Vector2d(0, 0), Eigen::Vector2d(-belt_length, 0)};
}

void CheckNozzleBar(Checker& c, const std::string& sp, const SorterParts& g, const Arrangement& a,
                    const engine::Quad* reject) {
  const std::string nbp = Field(Field(sp, "sorter"), "nozzle_bar");
  if (g.count.ok && g.pitch.ok) {
    const double length = g.count.v * g.pitch.v;
    if (length < g.belt_width * (1.0 - 1e-12)) {
      const double needed = std::ceil(g.belt_width / g.pitch.v - 1e-9);
      c.Fail(Field(nbp, "nozzle_count"), Num(g.count.v) + " nozzles x " + Rounded(g.pitch.v) + " m pitch = " +
                                             Rounded(length) + " m do not cover the " + Num(g.belt_width) +
                                             " m belt width; at least " + Num(needed) + " nozzles at this pitch");
    }
  }
  if (!a.nozzle_x.ok || !g.nozzle_z.ok) return;
  const double x = a.nozzle_x.v, z = g.nozzle_z.v;
  // The jet must blow into the free flight: the engine's rule (sorting_setup.cc).
  if (!(x > 0.0)) {
    c.Fail(a.nozzle_x_path, Num(x) + " m puts the nozzle bar outside the domain: the outlet must lie downstream of "
                                     "the belt edge, x in (0, 1] m");
  }
  if (g.accept_z.ok && !(z < 0.0 && z > g.accept_z.v)) {
    c.Fail(Field(nbp, "z"), Num(z) + " m puts the nozzle bar outside the domain: the outlet must lie below the belt "
                                     "surface and above the accept opening, z in (" + Num(g.accept_z.v) + ", 0) m");
  }
  if (reject != nullptr && engine::SignedDistanceToQuad(Eigen::Vector2d(x, z), *reject) <= 0.0) {
    c.Fail(a.nozzle_x_path, "the nozzle outlet (x " + Num(x) + ", z " + Num(z) + ") m lies inside the reject container");
  }
}

void CheckContainers(Checker& c, const std::string& sp, const SorterParts& g, const Arrangement& a,
                     bool* reject_ok, engine::Quad* reject_quad) {
  const std::string belt = " (the belt slab x in [" + Num(-g.belt_length) + ", 0] m, z in [-0.01, 0] m)";
  const engine::Quad slab = BeltSlab(g.belt_length);
  *reject_ok = a.reject_x.ok && a.alpha.ok && g.reject_z.ok && g.opening_length.ok && g.reject_depth.ok;
  if (*reject_ok) {
    engine::RejectContainerPlacement r;
    r.x = a.reject_x.v;
    r.z = g.reject_z.v;
    r.opening_angle_deg = a.alpha.v;
    r.opening_length = g.opening_length.v;
    r.depth = g.reject_depth.v;
    *reject_quad = engine::RejectContainerQuad(r);
    if (engine::QuadGap(*reject_quad, slab) <= 0.0) {
      c.Fail(a.reject_x_path, "the reject container (pivot x " + Num(r.x) + ", z " + Num(r.z) + " m, opening " +
                                  Num(r.opening_angle_deg) + " deg) intersects the belt" + belt);
    }
  }
  if (!g.accept_z.ok || !g.accept_width.ok || !g.accept_depth.ok) return;
  const std::string acp = Field(Field(sp, "sorter"), "accept_container");
  if (!a.has_accept_x) {
    if (!(g.accept_z.v < -kBeltSlabThickness)) {
      c.Fail(Field(acp, "z"), "with an optimised arrangement the accept opening must lie below the belt slab "
                              "(z < -0.01 m), so that no accept x the optimiser picks intersects the belt; got " +
                                  Num(g.accept_z.v));
    }
    return;
  }
  if (!a.accept_x.ok) return;
  engine::AcceptContainerPlacement ap;
  ap.z = g.accept_z.v;
  ap.opening_width = g.accept_width.v;
  ap.depth = g.accept_depth.v;
  const engine::Quad accept = engine::AcceptContainerQuad(ap, a.accept_x.v);
  if (engine::QuadGap(accept, slab) <= 0.0) {
    c.Fail(a.accept_x_path, "the accept container (x in [" + Rounded(a.accept_x.v - 0.5 * ap.opening_width) + ", " +
                                Rounded(a.accept_x.v + 0.5 * ap.opening_width) + "] m, z in [" +
                                Rounded(ap.z - ap.depth) + ", " + Num(ap.z) + "] m) intersects the belt" + belt);
  } else if (*reject_ok && engine::QuadGap(accept, *reject_quad) <= 0.0) {
    c.Fail(a.accept_x_path, "the accept container intersects the reject container");
  }
}

}  // namespace

double TrackingMaxParticleVelocity(double belt_velocity) { return 1.5 * belt_velocity + 0.5; }

double TrackingMinimumFrameRate(double belt_velocity, double camera_length) {
  return 2.0 * TrackingMaxParticleVelocity(belt_velocity) / camera_length;
}

int BuiltinClumpTemplateCountForValidation(const std::string& library) {
  static const std::map<std::string, int> counts = {{"brick", 15}, {"sand_lime_brick", 14}};
  const auto it = counts.find(library);
  return it == counts.end() ? 0 : it->second;
}

void CheckSortingRun(Checker& c, const std::string& p, const v1::SortingRun& run, const v1::Scenario& s) {
  const std::string sp = ScenarioPath(p);

  // Feed, pair table, DEM settings, feed box and chute: exactly a transport run's rules,
  // reported under this run's paths (every other TransportRun field is absent, so only
  // these four are checked).
  v1::TransportRun as_transport;
  *as_transport.mutable_feed() = run.feed();
  if (run.has_dem()) *as_transport.mutable_dem() = run.dem();
  if (run.has_feed_box()) *as_transport.mutable_feed_box() = run.feed_box();
  CheckTransport(c, p, as_transport, s);

  double duration = 0.0;
  CheckScalars(c, p, run, &duration);
  CheckSortingSettings(c, sp, s);
  const std::vector<FeedEntry> feed = EffectiveFeed(p, run, s);
  CheckFeedClasses(c, feed, s);
  const Value mass_flow = Eff(run.has_mass_flow(), run.mass_flow(), CC(0, 5), Defaults().mass_flow);
  CheckParticles(c, p, run, feed, mass_flow.ok && mass_flow.v == 0.0);

  const SorterParts g = EffectiveSorterParts(s.sorter());
  const Value belt_velocity =
      Eff(run.has_belt_velocity(), run.belt_velocity(), OC(0, 10), Defaults().geometry.belt_velocity);
  CheckDetection(c, p, run, s, g.belt_length, belt_velocity);

  Arrangement a;
  CheckArrangementMode(c, p, sp, run, s, &a);
  bool reject_ok = false;
  engine::Quad reject{};
  CheckContainers(c, sp, g, a, &reject_ok, &reject);
  CheckNozzleBar(c, sp, g, a, reject_ok ? &reject : nullptr);
}

}  // namespace sorter::scenario
