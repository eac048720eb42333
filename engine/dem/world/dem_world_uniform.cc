// The uniform point path of DemWorld (dem_world.h, docs/dem-performance.md): every clump is
// one sphere of the one shape at its centre of mass, and the law is the fused one without
// rolling. Then a sphere's contact view is the state itself (centre = position, omega =
// body_rate, every reach the same 2 r), so the stages read and write the state arrays as
// flat runs of doubles, four coordinates at a time, with no per-sphere copy:
//
//   IntegrateUniform  first half kick and drift; the Verlet displacement check as a
//                     max-norm filter (exact per-sphere test only when it fires)
//   UniformRange      the list rows scanned without branches into a buffer of touching
//                     candidates, then UniformBatches (four pairs per vector lane group);
//                     wall contacts only for spheres that have a plate within reach
//   KickUniform       per-thread force buffers added, second half kick, NaN/domain checks;
//                     in a closed scene also the next step's first half kick and drift
//                     (ahead_*), which IntegrateUniform then only swaps in
//   UniformStep       on several threads, all of it in one parallel region
//
// Same model, same stage order, the same per-pair expressions as PointRow; the sums into a
// sphere's force come in another (fixed) order, so the last bits differ from the other
// point paths (tests/engine/dem/world/dem_point_path_test.cc compares them).
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/dem/contact/linear_coulomb_law.h"
#include "engine/dem/world/dem_world.h"
#include "engine/dem/world/vector_lanes.h"

namespace sorter::engine::dem {

using lanes::Any;
using lanes::Any2;
using lanes::Load;
using lanes::Load2;
using lanes::M2;
using lanes::M4;
using lanes::Select;
using lanes::Select2;
using lanes::Sqrt;
using lanes::Store;
using lanes::Store2;
using lanes::V2;
using lanes::V4;
using lanes::V4Lanes;
using Vec3 = contact_law::Vec3<V4Lanes>;

// Touching candidates of a range of list rows, in list order, as structure of arrays: the
// batch kernel loads four centre differences with one vector load each.
struct DemWorld::CandidatePairs {
  static constexpr int kCapacity = 256;  // a multiple of 4
  alignas(32) double dx[kCapacity + 4], dy[kCapacity + 4], dz[kCapacity + 4];  // centre i - centre j
  uint32_t k[kCapacity + 4];  // pair slot (its spheres: the list's entry)
  // UniformBatches' first passes: the unit normal (i - j), the overlap, and the pair's old
  // spring rotated into the new tangent plane.
  alignas(32) double nx[kCapacity + 4], ny[kCapacity + 4], nz[kCapacity + 4], delta[kCapacity + 4];
  alignas(32) double ex[kCapacity + 4], ey[kCapacity + 4], ez[kCapacity + 4];
};

namespace {

double* Flat(std::vector<Eigen::Vector3d>& v) { return v.empty() ? nullptr : v.data()->data(); }
const double* Flat(const std::vector<Eigen::Vector3d>& v) { return v.empty() ? nullptr : v.data()->data(); }

}  // namespace

double DemWorld::DriftLimit() const {
  // A sphere can have moved more than skin/2 only if one of its coordinates moved more than
  // skin / (2 sqrt 3); the 0.999 covers the rounding of the exact test's squared norm. So
  // the exact test (the same decision as before) runs only when this filter fires.
  return 0.999 * neighbours_.skin() / (2.0 * std::sqrt(3.0));
}

bool DemWorld::DriftUniform(size_t c0, size_t c1, const double* ref, double limit) {
  const double dt = model_.config().time_step;
  const double kv = shape_kick_v_[0], kw = shape_kick_w_[0];
  double* x = Flat(state_.position);
  double* v = Flat(state_.velocity);
  double* w = Flat(state_.body_rate);
  const double* f = Flat(state_.force);
  const double* t = Flat(state_.torque);
  const size_t end = 3 * c1;
  size_t i = 3 * c0;
  // The expressions of IntegratePoints (v += h F / m, w += h T / J, x += dt v): the same
  // bits. Two coordinates at a time (the baseline's vector width).
  V2 largest = {0.0, 0.0};
  for (; i + 2 <= end; i += 2) {
    const V2 vel = Load2(v + i) + kv * Load2(f + i);
    const V2 rate = Load2(w + i) + kw * Load2(t + i);
    const V2 pos = Load2(x + i) + dt * vel;
    Store2(v + i, vel), Store2(w + i, rate), Store2(x + i, pos);
    if (ref) {
      const V2 d = lanes::Abs2(pos - Load2(ref + i));
      largest = Select2(d > largest, d, largest);
    }
  }
  double tail = 0.0;
  for (; i < end; ++i) {
    v[i] += kv * f[i];
    w[i] += kw * t[i];
    x[i] += dt * v[i];
    if (ref) tail = std::max(tail, std::abs(x[i] - ref[i]));
  }
  return std::max({largest[0], largest[1], tail}) > limit;
}

void DemWorld::FinishDrift(bool check, bool far) {
  bool moved = !check;
  const size_t n = state_.size();
  for (size_t s = 0; check && far && !moved && s < n; ++s) moved = neighbours_.MovedTooFar(s, state_.position[s]);
  centres_valid_ = false;
  point_moved_ = moved;
}

bool DemWorld::DriftAhead() const {
  return uniform_ && sources_.empty() && forcings_.empty() && neighbours_.CanCheck(state_.size());
}

bool DemWorld::TakeAhead() {
  const size_t n = state_.size();
  if (!ahead_valid_ || ahead_position_.size() != n) return false;
  ahead_valid_ = false;
  state_.velocity.swap(ahead_velocity_);
  state_.body_rate.swap(ahead_rate_);
  state_.position.swap(ahead_position_);
  // The exact test (MovedTooFar) for the kick's candidates only: the others are below it.
  bool moved = !neighbours_.CanCheck(n);
  for (size_t p = 0; !moved && p < scratch_.size(); ++p) {
    for (size_t c : scratch_[p].ahead_candidates) moved = moved || neighbours_.MovedTooFar(c, state_.position[c]);
  }
  centres_valid_ = false;
  point_moved_ = moved;
  return true;
}

void DemWorld::IntegrateUniform() {
  if (TakeAhead()) return;
  const size_t n = state_.size();
  const bool check = neighbours_.CanCheck(n);
  const double* ref = check ? Flat(neighbours_.reference()) : nullptr;
  const double limit = DriftLimit();
  bool far = false;
  const int parts = step_threads_;
  const bool split = part_begin_.size() == static_cast<size_t>(parts) + 1 && part_begin_.back() == n;
#pragma omp parallel num_threads(parts) if (parts > 1) reduction(|| : far)
  {
    const size_t th = static_cast<size_t>(omp_get_thread_num()), nt = static_cast<size_t>(omp_get_num_threads());
    // The contact stage's split when it fits (each thread moves the clumps it kicks: they
    // stay in its core's cache), else an even one; the bits do not depend on it.
    const bool own = split && nt == static_cast<size_t>(parts);
    far = DriftUniform(own ? part_begin_[th] : n * th / nt, own ? part_begin_[th + 1] : n * (th + 1) / nt, ref, limit);
  }
  FinishDrift(check, far);
}

bool DemWorld::UniformStepReady() const {
  // The list and the split stay as they are unless the drift moves a sphere too far: then
  // the step can run as one parallel region (UniformStep).
  const size_t n = state_.size();
  const int parts = step_threads_;
  return uniform_ && parts > 1 && partition_valid_ && part_begin_.size() == static_cast<size_t>(parts) + 1 &&
         part_begin_.back() == n && plate_near_.size() == n && neighbours_.CanCheck(n);
}

void DemWorld::UniformStep() {
  // The drift, the contacts and the second half kick in one parallel region (one fork and
  // join a step less than IntegrateUniform and ContactStage apart). The same work and split
  // as those two, so the same bits. With the drift done ahead by the last kick (a closed
  // scene) the region is the contacts and the kick only, with no barrier. When the list
  // must be rebuilt (or the drift's filter fires), the neighbour and contact stages run as
  // usual instead.
  const size_t n = state_.size();
  const int parts = step_threads_;
  const double* ref = Flat(neighbours_.reference());
  const double limit = DriftLimit();
  const bool bounded = !model_.config().domain.empty();
  // With the drift done ahead by the last step's kick, the region starts at the contacts.
  const bool took_ahead = TakeAhead();
  if (took_ahead && point_moved_) {
    NeighbourStage();
    ContactStage();
    return;
  }
  PrepareContactStage();
  if (!walls_by_part_) ScatterWallHistory();
  if (part_done_size_ < static_cast<size_t>(parts)) {
    part_done_ = std::make_unique<PartFlag[]>(parts);
    part_done_size_ = static_cast<size_t>(parts);
  }
  const uint64_t tag = ++step_tag_;
  std::vector<uint8_t>& far_by_part = far_by_part_;
  far_by_part.assign(parts, 0);
  bool far = false;
#pragma omp parallel num_threads(parts)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    if (!took_ahead) {
      for (int p = t; p < parts; p += nt) far_by_part[p] = DriftUniform(part_begin_[p], part_begin_[p + 1], ref, limit);
#pragma omp barrier
    }
    const bool any = std::find(far_by_part.begin(), far_by_part.end(), 1) != far_by_part.end();
    if (!any) {  // every thread takes the same branch
      for (int p = t; p < parts; p += nt) {
        UniformPart(p, scratch_[p].wall_in);
        part_done_[p].done.store(tag, std::memory_order_release);
      }
      // No barrier: a part reads no clump a later part kicks, and a part kicks the clumps
      // an earlier part reaches only after that part's flag (KickUniform).
      for (int p = t; p < parts; p += nt) {
        KickUniform(part_begin_[p], part_begin_[p + 1], p + 1, bounded, &scratch_[p], tag);
        scratch_[p].wall_in.swap(scratch_[p].wall_out);  // the part's history for the next step
      }
    }
#pragma omp single nowait
    far = any;
  }
  if (!took_ahead) FinishDrift(/*check=*/true, far);
  if (far) {
    NeighbourStage();
    ContactStage();
    return;
  }
  FinishContactStage(static_cast<long long>(n), false);  // the wall history stays by part
}

void DemWorld::UniformRange(size_t begin, size_t end, const std::vector<WallHistory>& walls, Eigen::Vector3d* force,
                            Eigen::Vector3d* torque, ThreadScratch* scratch) {
  scratch->wall_out.clear();
  scratch->contacts = 0;
  const WallHistory* cursor = WallHistoryFrom(begin, end, walls);
  const double* x = Flat(state_.position);
  const SpherePair* pp = neighbours_.pairs().data();
  const uint32_t* offsets = neighbours_.offsets().data();
  uint8_t* touching = pair_touching_.data();
  const double reach = 2.0 * model_.config().shapes[0].radii[0];
  const double reach2 = reach * reach;
  CandidatePairs buffer;
  int count = 0;
  size_t contacts = 0;
  // The part's rows as one run of entries (no loop per row: its exit, after a varying
  // number of entries, would be mispredicted once per sphere).
  const uint32_t k_end = offsets[end];
  for (uint32_t k = offsets[begin]; k < k_end; ++k) {
    // No branch on the outcome (touching or not is a coin toss in a dense bed): every
    // entry is written at `count`, which moves on only for a touching one.
    const SpherePair pair = pp[k];
    const double* xa = x + 3 * static_cast<size_t>(pair.i);
    const double* xb = x + 3 * static_cast<size_t>(pair.j);
    const double dx = xa[0] - xb[0], dy = xa[1] - xb[1], dz = xa[2] - xb[2];
    const bool in = dx * dx + dy * dy + dz * dz < reach2;
    // (Four stores per entry: the store port, not the arithmetic, bounds this loop.)
    buffer.k[count] = k, buffer.dx[count] = dx, buffer.dy[count] = dy, buffer.dz[count] = dz;
    touching[k] &= static_cast<uint8_t>(in);  // apart: no spring; touching: the batch reads it
    count += in;
    if (count == CandidatePairs::kCapacity) {
      UniformBatches(&buffer, count, force, torque, &contacts);
      count = 0;
    }
  }
  if (count > 0) UniformBatches(&buffer, count, force, torque, &contacts);
  // The part's spheres with a wall within reach (wall_spheres_, in sphere order).
  const WallHistory* last = walls.data() + walls.size();
  const auto first_wall = std::lower_bound(wall_spheres_.begin(), wall_spheres_.end(), static_cast<uint32_t>(begin));
  for (auto it = first_wall; it != wall_spheres_.end() && *it < end; ++it) {
    WallContacts(*it, cursor, last, force, torque, scratch);
  }
  scratch->contacts += contacts;
}

// PointRow's expressions for the one shape, four candidate pairs per lane group: lane l of
// group q is candidate q + l. The last group's missing lanes repeat its first and are not
// stored.
//
// Two versions (function multiversioning, chosen once at load time by the CPU): AVX2, where
// each lane group is one register (the baseline's SSE2 needs two and spills), and the
// x86-64 baseline. Both do the same IEEE operations (no FMA: -ffp-contract=off and no "fma"
// target), so both give the same bits.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void DemWorld::UniformBatches(CandidatePairs* c, int count, Eigen::Vector3d* force, Eigen::Vector3d* torque,
                              size_t* contacts) {
  const PairKernel& kc = shape_kernel_[0];
  const double dt = model_.config().time_step;
  const double* vel = Flat(state_.velocity);
  const double* rate = Flat(state_.body_rate);
  const double ra = model_.config().shapes[0].radii[0];
  uint8_t* touching = pair_touching_.data();
  double* spring = Flat(pair_xi_);
  const SpherePair* pp = neighbours_.pairs().data();
  double* fo = force->data();
  double* to = torque->data();
  for (int l = count; l % 4 != 0; ++l) {
    const int first = count & ~3;
    c->k[l] = c->k[first];
    c->dx[l] = c->dx[first], c->dy[l] = c->dy[first], c->dz[l] = c->dz[first];
  }
  const V4 zero = {0.0, 0.0, 0.0, 0.0};
  const size_t last = state_.size() - 1;
  auto add_row = [last](double* base, size_t clump, V4 row) __attribute__((always_inline)) {
    double* p = base + 3 * clump;
    if (clump < last) {
      Store(p, Load(p) + row);
    } else {
      p[0] += row[0], p[1] += row[1], p[2] += row[2];
    }
  };
  // Three passes: the normals, the rotated springs, then the forces. Each of the first two
  // is a root and a division per lane group, independent from group to group, so the CPU
  // overlaps them; in one pass each group would wait for its root, division, second
  // division and second root in a row.
  const V4 reach = ra + V4{ra, ra, ra, ra};
  for (int q = 0; q < count; q += 4) {
    const V4 dx = Load(c->dx + q), dy = Load(c->dy + q), dz = Load(c->dz + q);
    const V4 dist = Sqrt(dx * dx + dy * dy + dz * dz);
    const V4 inv = 1.0 / dist;
    Store(c->delta + q, reach - dist);
    Store(c->nx + q, dx * inv), Store(c->ny + q, dy * inv), Store(c->nz + q, dz * inv);
  }
  for (int q = 0; q < count; q += 4) {
    const uint32_t* K = c->k + q;
    const double *o0 = spring + 3 * size_t{K[0]}, *o1 = spring + 3 * size_t{K[1]}, *o2 = spring + 3 * size_t{K[2]},
                 *o3 = spring + 3 * size_t{K[3]};
    // A slot's spring means something only while its pair touched (else it may be stale).
    const M4 carried = {-static_cast<long long>(touching[K[0]]), -static_cast<long long>(touching[K[1]]),
                        -static_cast<long long>(touching[K[2]]), -static_cast<long long>(touching[K[3]])};
    const V4 ox = Select(carried, V4{o0[0], o1[0], o2[0], o3[0]}, zero);
    const V4 oy = Select(carried, V4{o0[1], o1[1], o2[1], o3[1]}, zero);
    const V4 oz = Select(carried, V4{o0[2], o1[2], o2[2], o3[2]}, zero);
    const V4 nx = Load(c->nx + q), ny = Load(c->ny + q), nz = Load(c->nz + q);
    // The old spring rotated into the tangent plane, its length kept (zero stays zero).
    const Vec3 e = contact_law::RotateSpring<V4Lanes>({ox, oy, oz}, {nx, ny, nz});
    Store(c->ex + q, e.x), Store(c->ey + q, e.y), Store(c->ez + q, e.z);
  }
  size_t n_contacts = 0;
  for (int q = 0; q < count; q += 4) {
    const uint32_t* K = c->k + q;
    const uint32_t I[4] = {pp[K[0]].i, pp[K[1]].i, pp[K[2]].i, pp[K[3]].i};
    const uint32_t J[4] = {pp[K[0]].j, pp[K[1]].j, pp[K[2]].j, pp[K[3]].j};
    const double *vi0 = vel + 3 * size_t{I[0]}, *vi1 = vel + 3 * size_t{I[1]}, *vi2 = vel + 3 * size_t{I[2]},
                 *vi3 = vel + 3 * size_t{I[3]};
    const double *vj0 = vel + 3 * size_t{J[0]}, *vj1 = vel + 3 * size_t{J[1]}, *vj2 = vel + 3 * size_t{J[2]},
                 *vj3 = vel + 3 * size_t{J[3]};
    const double *wi0 = rate + 3 * size_t{I[0]}, *wi1 = rate + 3 * size_t{I[1]}, *wi2 = rate + 3 * size_t{I[2]},
                 *wi3 = rate + 3 * size_t{I[3]};
    const double *wj0 = rate + 3 * size_t{J[0]}, *wj1 = rate + 3 * size_t{J[1]}, *wj2 = rate + 3 * size_t{J[2]},
                 *wj3 = rate + 3 * size_t{J[3]};
    const V4 vix = {vi0[0], vi1[0], vi2[0], vi3[0]}, viy = {vi0[1], vi1[1], vi2[1], vi3[1]},
             viz = {vi0[2], vi1[2], vi2[2], vi3[2]};
    const V4 vjx = {vj0[0], vj1[0], vj2[0], vj3[0]}, vjy = {vj0[1], vj1[1], vj2[1], vj3[1]},
             vjz = {vj0[2], vj1[2], vj2[2], vj3[2]};
    const V4 wix = {wi0[0], wi1[0], wi2[0], wi3[0]}, wiy = {wi0[1], wi1[1], wi2[1], wi3[1]},
             wiz = {wi0[2], wi1[2], wi2[2], wi3[2]};
    const V4 wjx = {wj0[0], wj1[0], wj2[0], wj3[0]}, wjy = {wj0[1], wj1[1], wj2[1], wj3[1]},
             wjz = {wj0[2], wj1[2], wj2[2], wj3[2]};
    const V4 delta = Load(c->delta + q);
    const M4 overlap = delta > zero;
    const V4 nx = Load(c->nx + q), ny = Load(c->ny + q), nz = Load(c->nz + q);
    const V4 ai = ra - 0.5 * delta, aj = ra - 0.5 * delta;
    const V4 sx = ai * wix + aj * wjx, sy = ai * wiy + aj * wjy, sz = ai * wiz + aj * wjz;
    const V4 vrx = (vix - vjx) - (sy * nz - sz * ny);
    const V4 vry = (viy - vjy) - (sz * nx - sx * nz);
    const V4 vrz = (viz - vjz) - (sx * ny - sy * nx);
    const V4 v_n = vrx * nx + vry * ny + vrz * nz;
    const V4 vtx = vrx - v_n * nx, vty = vry - v_n * ny, vtz = vrz - v_n * nz;
    const V4 f_n = contact_law::LinearNormalForce<V4Lanes>(kc.k_n, kc.gamma_n, delta, v_n);
    Vec3 e{Load(c->ex + q), Load(c->ey + q), Load(c->ez + q)}, f_t;
    contact_law::CoulombSpring<V4Lanes>(kc.k_t, kc.gamma_t, kc.mu * f_n, {vtx, vty, vtz}, dt, &e, &f_t);
    const V4 ex = e.x, ey = e.y, ez = e.z, ftx = f_t.x, fty = f_t.y, ftz = f_t.z;
    const V4 fx = f_n * nx + ftx, fy = f_n * ny + fty, fz = f_n * nz + ftz;
    const V4 mx = ny * ftz - nz * fty, my = nz * ftx - nx * ftz, mz = nx * fty - ny * ftx;
    const V4 tix = -ai * mx, tiy = -ai * my, tiz = -ai * mz, tjx = -aj * mx, tjy = -aj * my, tjz = -aj * mz;
    // Back to one row per pair (x, y, z and a fourth lane of -0.0, which leaves any
    // value it is added to as it was), so that each sum into a buffer is one four-double
    // load, add and store; the fourth lane lands on the next clump's x and changes nothing
    // there (the last clump, which has no next one, takes three scalar sums). -F is added
    // rather than F subtracted (the same IEEE result).
    const V4 pad = {-0.0, -0.0, -0.0, -0.0};
    V4 f_row[4], nf_row[4], ti_row[4], tj_row[4];
    lanes::Transpose(fx, fy, fz, pad, f_row);
    lanes::Transpose(-fx, -fy, -fz, pad, nf_row);
    lanes::Transpose(tix, tiy, tiz, pad, ti_row);
    lanes::Transpose(tjx, tjy, tjz, pad, tj_row);
    const int lanes_used = std::min(4, count - q);
#pragma GCC unroll 4
    for (int l = 0; l < lanes_used; ++l) {  // (unrolled: the lanes are read from registers)
      const size_t k = K[l];
      if (!overlap[l]) {  // touching by the squared test, not by the exact one
        touching[k] = 0;
        continue;
      }
      double* e = spring + 3 * k;
      e[0] = ex[l], e[1] = ey[l], e[2] = ez[l];
      touching[k] = 1;
      add_row(fo, I[l], f_row[l]), add_row(fo, J[l], nf_row[l]);
      add_row(to, I[l], ti_row[l]), add_row(to, J[l], tj_row[l]);
      ++n_contacts;
    }
  }
  *contacts += n_contacts;
}

void DemWorld::KickUniform(size_t c0, size_t c1, int buffers, bool bounded, ThreadScratch* scratch, uint64_t wait_tag) {
  const size_t clumps = state_.size();
  const double kv = shape_kick_v_[0], kw = shape_kick_w_[0];
  double* f = Flat(state_.force);
  double* t = Flat(state_.torque);
  double* v = Flat(state_.velocity);
  double* w = Flat(state_.body_rate);
  const double* x = Flat(state_.position);
  const double* part_f = Flat(thread_force_);
  const double* part_t = Flat(thread_torque_);
  const geometry::Aabb& domain = model_.config().domain;
  const Eigen::Vector3d& weight = shape_weight_[0];
  const double inf = std::numeric_limits<double>::infinity();
  // The next step's first half kick and drift (DriftUniform's expressions), ahead.
  const bool ahead = ahead_position_.size() == clumps && DriftAhead();
  const double dt = model_.config().time_step;
  double* av = ahead ? Flat(ahead_velocity_) : nullptr;
  double* aw = ahead ? Flat(ahead_rate_) : nullptr;
  double* ax = ahead ? Flat(ahead_position_) : nullptr;
  const double* ref = ahead ? Flat(neighbours_.reference()) : nullptr;
  // The Verlet test on the positions ahead, per clump: a clump whose squared displacement
  // is within 0.1 % of the limit (which covers the rounding of another summation order)
  // is a candidate, and only candidates get the exact test (TakeAhead). Unlike the drift's
  // per-coordinate filter, which fires on a third of the 5k bed's steps, this one leaves
  // the serial exact scan to the steps that really rebuild.
  const double near2 = 0.999 * 0.25 * neighbours_.skin() * neighbours_.skin();
  std::vector<size_t>& candidates = scratch->ahead_candidates;
  candidates.clear();
  V2 disp[3];
  // Two clumps are 6 coordinates, three lane pairs whose constants repeat: x y | z x | y z.
  V2 lo[3], hi[3], g[3];
  for (int q = 0; q < 6; ++q) {
    lo[q / 2][q % 2] = bounded ? domain.min[q % 3] : -inf;
    hi[q / 2][q % 2] = bounded ? domain.max[q % 3] : inf;
    g[q / 2][q % 2] = weight[q % 3];
  }
  // The remove stage's checks as running accumulators: the sum of every value times zero
  // (zero iff all are finite: inf * 0 and NaN * 0 are NaN) and the smallest and largest
  // coordinate of each lane. Only when they flag something is the range scanned clump by
  // clump (CheckPoint) for the first bad clump and whether one left the domain.
  const V2 zero = {0.0, 0.0};
  V2 finite = zero;
  V2 low[3] = {{inf, inf}, {inf, inf}, {inf, inf}}, high[3] = {{-inf, -inf}, {-inf, -inf}, {-inf, -inf}};
  // Lane pair q (coordinates 2q, 2q + 1) of clumps c, c + 1.
  auto lane_pair = [&](size_t c, int q) __attribute__((always_inline)) {
    const size_t i = 3 * c + 2 * static_cast<size_t>(q);
    // The weight and the parts' buffers in part order, then the kick: KickPoint's
    // expressions. An earlier part's buffer only up to its reach (beyond it, no partner of
    // the part and the entries not zeroed); the own buffer (the last) covers the own clumps.
    V2 force, torque;
    if (buffers == 0) {
      force = Load2(f + i), torque = Load2(t + i);
    } else {
      force = g[q], torque = zero;
      for (int p = 0; p < buffers; ++p) {
        if (p + 1 < buffers && c + 2 > part_reach_[p]) continue;
        force += Load2(part_f + 3 * (static_cast<size_t>(p) * clumps) + i);
        torque += Load2(part_t + 3 * (static_cast<size_t>(p) * clumps) + i);
      }
      Store2(f + i, force), Store2(t + i, torque);
    }
    const V2 vel = Load2(v + i) + kv * force, spin = Load2(w + i) + kw * torque;
    Store2(v + i, vel), Store2(w + i, spin);
    const V2 pos = Load2(x + i);
    if (ahead) {
      const V2 vel_ahead = vel + kv * force, spin_ahead = spin + kw * torque;
      const V2 pos_ahead = pos + dt * vel_ahead;
      Store2(av + i, vel_ahead), Store2(aw + i, spin_ahead), Store2(ax + i, pos_ahead);
      disp[q] = pos_ahead - Load2(ref + i);
    }
    finite += pos * 0.0 + vel * 0.0 + spin * 0.0;
    low[q] = __builtin_ia32_minpd(pos, low[q]);
    high[q] = __builtin_ia32_maxpd(pos, high[q]);
  };
  // The odd clump at a segment's end, scalar.
  auto single = [&](size_t c) {
    if (buffers > 0) {
      state_.force[c] = weight;
      state_.torque[c] = Eigen::Vector3d::Zero();
      for (int p = 0; p < buffers; ++p) {
        if (p + 1 < buffers && c >= part_reach_[p]) continue;
        state_.force[c] += thread_force_[static_cast<size_t>(p) * clumps + c];
        state_.torque[c] += thread_torque_[static_cast<size_t>(p) * clumps + c];
      }
    }
    state_.velocity[c] += kv * state_.force[c];
    state_.body_rate[c] += kw * state_.torque[c];
    double moved2 = 0.0;
    for (int q = 0; ahead && q < 3; ++q) {
      const size_t i = 3 * c + static_cast<size_t>(q);
      av[i] = v[i] + kv * f[i];
      aw[i] = w[i] + kw * t[i];
      ax[i] = x[i] + dt * av[i];
      moved2 += (ax[i] - ref[i]) * (ax[i] - ref[i]);
    }
    if (ahead && moved2 > near2) candidates.push_back(c);
  };
  // After the three lane pairs of clumps c, c + 1 (x y | z x | y z): their candidacy.
  auto check_ahead = [&](size_t c) __attribute__((always_inline)) {
    if (!ahead) return;
    const V2 s0 = disp[0] * disp[0], s1 = disp[1] * disp[1], s2 = disp[2] * disp[2];
    if (s0[0] + s0[1] + s1[0] > near2) candidates.push_back(c);
    if (s1[1] + s2[0] + s2[1] > near2) candidates.push_back(c + 1);
  };
  // With an earlier part's buffer to add (it sits in the other core's cache), the clumps
  // beyond its reach go first, and while they are kicked the earlier part's buffer lines
  // of the rest are fetched (one line of each array per pair of clumps), so that those
  // transfers overlap work instead of stalling the kick. The order of the clumps changes
  // nothing else (each is kicked and checked on its own).
  size_t split = c0;
  const char* fetch_f = nullptr;
  const char* fetch_t = nullptr;
  size_t fetch_bytes = 0;
  // Earlier parts are all done (no waiting, or every flag already up).
  auto earlier_done = [&] {
    for (int q = 0; wait_tag != 0 && q + 1 < buffers; ++q) {
      if (part_done_[q].done.load(std::memory_order_acquire) != wait_tag) return false;
    }
    return true;
  };
  if (buffers > 1) {
    size_t reach = 0;  // the farthest any earlier part's partners reach
    for (int q = 0; q + 1 < buffers; ++q) reach = std::max(reach, part_reach_[q]);
    reach = std::min(c1, reach);
    if (reach > c0) {
      split = std::min(c1, c0 + ((reach - c0 + 1) & ~size_t{1}));  // an even count of clumps before it
      const size_t earlier = static_cast<size_t>(buffers - 2) * clumps;
      fetch_f = reinterpret_cast<const char*>(part_f + 3 * (earlier + c0));
      fetch_t = reinterpret_cast<const char*>(part_t + 3 * (earlier + c0));
      // (Lines still being written by the earlier part are not worth fetching yet.)
      fetch_bytes = earlier_done() ? (split - c0) * 3 * sizeof(double) : 0;
    }
  }
  std::vector<size_t>& odd = scratch->odd_clumps;
  odd.clear();
  size_t fetched = 0;
  size_t c = split;
  for (; c + 2 <= c1; c += 2) {
    if (fetched < fetch_bytes) {
      __builtin_prefetch(fetch_f + fetched), __builtin_prefetch(fetch_t + fetched);
      fetched += 64;
    }
    lane_pair(c, 0), lane_pair(c, 1), lane_pair(c, 2);
    check_ahead(c);
  }
  if (c < c1) single(c), odd.push_back(c);
  while (split > c0 && !earlier_done()) __builtin_ia32_pause();
  for (c = c0; c + 2 <= split; c += 2) lane_pair(c, 0), lane_pair(c, 1), lane_pair(c, 2), check_ahead(c);
  if (c < split) single(c), odd.push_back(c);
  bool flagged = Any2(finite != zero);
  for (int q = 0; q < 3; ++q) flagged = flagged || Any2(low[q] < lo[q]) || Any2(high[q] > hi[q]);
  long long first_bad = static_cast<long long>(clumps);
  bool outside = false;
  // Every clump when flagged, else the odd ones (not in the accumulators).
  auto check = [&](size_t k) {
    const int r = CheckPoint(k, bounded);
    if (r == 1) first_bad = std::min(first_bad, static_cast<long long>(k));
    if (r == 2) outside = true;
  };
  if (flagged) {
    for (size_t k = c0; k < c1; ++k) check(k);
  } else {
    for (size_t k : odd) check(k);
  }
  scratch->first_bad = first_bad;
  scratch->outside = outside;
}

void DemWorld::PrepareAhead() {
  const size_t n = state_.size();
  if (!DriftAhead()) return;
  ahead_velocity_.resize(n);
  ahead_rate_.resize(n);
  ahead_position_.resize(n);
}

void DemWorld::FinishAhead() {
  ahead_valid_ = DriftAhead() && ahead_position_.size() == state_.size();
}

}  // namespace sorter::engine::dem
