// The contact stage of DemWorld (dem_world.h): history carried with the Verlet list, the
// work split between threads, the fused sphere-sphere kernel and the wall contacts.
#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "engine/dem/contact/linear_coulomb_law.h"
#include "engine/dem/contact/tangential_coulomb.h"
#include "engine/dem/world/dem_world.h"

namespace sorter::engine::dem {
namespace {

uint32_t WallFeature(int wall, int triangle) {
  return (static_cast<uint32_t>(wall & 0x3ff) << 20) | (static_cast<uint32_t>(triangle + 1) & 0xfffff);
}

using Lanes = contact_law::ScalarLanes;
using Vec3 = contact_law::Vec3<Lanes>;

inline Vec3 Components(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

struct PairForce {
  Eigen::Vector3d force;     // on i; j gets -force
  Eigen::Vector3d torque_i;  // about i's com
  Eigen::Vector3d torque_j;  // about j's com
};

}  // namespace

// ContactLaw::ComputeSphereSphere for the linear spring-dashpot normal and the Coulomb
// spring tangential model, inlined. The law itself (the normal force, the spring's rotation,
// step and cap) is the one copy in linear_coulomb_law.h that the sub-models call too; what
// the fused kernels write themselves is the contact geometry (the expressions of
// SphereSphereGeometry, contact_geometry.cc, in the same order) and the constants that
// depend only on the two shapes (m_eff, k_n, gamma_n, k_t, gamma_t), precomputed by
// MakePairKernel with the sub-models' expressions. So the forces are bit-identical to the
// sub-model calls (dem_point_path_test compares the paths). They leave out what these
// models do not read (the rolling inertias unless the rolling model is called) and the
// call overhead; a scene with another normal or tangential model takes the sub-model calls
// (fused_ is off).
[[gnu::noinline]] static void FusedRolling(const ContactSide& i, const ContactSide& j, double dt, const ContactLaw& law,
                                           const PairCoefficients& coef, const NormalResult& normal,
                                           const TangentialResult& tangential, const Eigen::Vector3d& n, double delta,
                                           const Eigen::Vector3d& contact_point, const Eigen::Vector3d& lever_i,
                                           const Eigen::Vector3d& lever_j, const Eigen::Vector3d& v_rel, double v_n,
                                           const Eigen::Vector3d& v_t, double m_eff, const Eigen::Vector3d& xi,
                                           PairForce* out) {
  ContactGeometry g;
  g.n = n;
  g.delta = delta;
  g.contact_point = contact_point;
  g.lever_i = lever_i;
  g.lever_j = lever_j;
  g.v_rel = v_rel;
  g.v_n = v_n;
  g.v_t = v_t;
  g.omega_rel = i.omega - j.omega;
  g.m_eff = m_eff;
  SetPairInertias(i, j, &g);
  g.dt = dt;
  g.wall = false;
  ContactState state;
  state.xi = xi;
  const Eigen::Vector3d t = law.rolling().Compute(g, coef, normal, tangential, &state);
  out->torque_i += t;
  out->torque_j -= t;
}

DemWorld::PairKernel DemWorld::MakePairKernel(double m_eff, const PairConstants& pc) {
  // The expressions (and order) of the normal and tangential models' Prepare/Compute.
  PairKernel k;
  k.m_eff = m_eff;
  k.k_n = k.m_eff * pc.k_n_per_mass;
  k.gamma_n = k.m_eff * pc.gamma_n_per_mass;
  k.k_t = k.k_n * pc.k_t_ratio;
  k.gamma_t = contact_law::LinearTangentialDamping(pc.damping_ratio, k.m_eff, k.k_t);
  k.mu = pc.mu;
  k.rolling = pc.rolling;
  return k;
}

void DemWorld::TransferPairHistory() {
  // The old and the new list are both sorted by pair key: each thread takes a slice of
  // the new list, finds where it starts in the old one, and walks both.
  pair_key_.swap(old_pair_key_);
  pair_touching_.swap(old_pair_touching_);
  pair_xi_.swap(old_pair_xi_);
  pair_rolling_.swap(old_pair_rolling_);
  const std::vector<SpherePair>& pairs = neighbours_.pairs();
  const size_t count = pairs.size();
  pair_key_.resize(count);
  pair_touching_.resize(count);
  pair_xi_.resize(count);
  if (!fused_) pair_rolling_.resize(count);
#pragma omp parallel num_threads(step_threads_) if (step_threads_ > 1 && count > 8192)
  {
    const size_t t = omp_get_thread_num(), nt = omp_get_num_threads();
    const size_t begin = count * t / nt, end = count * (t + 1) / nt;
    for (size_t k = begin; k < end; ++k) pair_key_[k] = PairKey(sphere_key_[pairs[k].i], sphere_key_[pairs[k].j]);
    size_t o = begin < end ? std::lower_bound(old_pair_key_.begin(), old_pair_key_.end(), pair_key_[begin]) -
                                 old_pair_key_.begin()
                           : 0;
    for (size_t k = begin; k < end; ++k) {
      while (o < old_pair_key_.size() && old_pair_key_[o] < pair_key_[k]) ++o;
      const bool carried = o < old_pair_key_.size() && old_pair_key_[o] == pair_key_[k] && old_pair_touching_[o];
      pair_touching_[k] = carried;
      if (!carried) continue;
      pair_xi_[k] = old_pair_xi_[o];
      if (!fused_) pair_rolling_[k] = old_pair_rolling_[o];
    }
  }
  partition_valid_ = false;
}

void DemWorld::PartitionSpheres() {
  // Cut the spheres into contiguous ranges of about equal work. A sphere's cost: its
  // integration, its list row (each entry a distance test, and a pair that touches a
  // contact computed: measured ~5 times a test), and the plates within its reach
  // (plate_near_; touching ones again weighed as contacts). On the 5k bed with 2 threads
  // counting entries alone gave the lower part ~2.3 times the contact work of the upper.
  // "Touching" is judged on the centres of the last list build, so the split depends
  // only on the list and its reference centres (both restored from a checkpoint):
  // deterministic, and a resumed run splits as the uninterrupted one did.
  constexpr double kSphere = 2.0, kEntry = 1.0, kContact = 5.0;
  const std::vector<uint32_t>& offsets = neighbours_.offsets();
  const std::vector<SpherePair>& pairs = neighbours_.pairs();
  const std::vector<Eigen::Vector3d>& reference = neighbours_.reference();
  const size_t n = sphere_radius_.size();
  const int parts = step_threads_;
  part_begin_.assign(parts + 1, n);
  part_begin_[0] = 0;
  if (parts == 1) {
    partition_valid_ = true;
    return;
  }
  const bool walls = plate_near_.size() == n;
  const bool geometry = reference.size() == n;
  std::vector<double> cost(n, kSphere);
  double total = 0.0;
  for (size_t s = 0; s < n; ++s) {
    for (uint32_t k = offsets[s]; k < offsets[s + 1]; ++k) {
      const uint32_t j = pairs[k].j;
      const double reach = sphere_radius_[s] + sphere_radius_[j];
      const bool touching = geometry && (reference[s] - reference[j]).squaredNorm() < reach * reach;
      cost[s] += kEntry + (touching ? kContact : 0.0);
    }
    const uint32_t near = walls ? plate_near_[s] : 0u;
    for (size_t w = 0; w < plate_view_.size() && w < 32; ++w) {
      if (!(near >> w & 1u)) continue;
      const PlateView& pv = plate_view_[w];
      const bool touching = geometry && std::abs((reference[s] - pv.centre).dot(pv.normal)) < sphere_radius_[s];
      cost[s] += kEntry + (touching ? kContact : 0.0);
    }
    total += cost[s];
  }
  // The first sphere whose cost before it reaches each part's share.
  double before = 0.0;
  int t = 1;
  for (size_t s = 0; s < n && t < parts; ++s) {
    while (t < parts && before >= total * t / parts) part_begin_[t++] = s;
    before += cost[s];
  }
  if (uniform_ && parts == 2 && n > 2) {
    // The uniform path on two threads: the upper part also pays for its clumps within the
    // lower part's reach. Their centres and velocities were read by the other core, and
    // their forces come partly from its buffer, so the upper part's drift and kick wait
    // for those lines (5k bed, measured: ~8.5 us a step more for ~300 such clumps, ~28 ns
    // each, where a cost unit is ~3 ns). The cut minimises the larger of the two parts.
    constexpr double kBoundary = 9.0;
    double lower = 0.0, best = total;
    size_t reach = 0;  // one past the farthest partner of the rows before the cut
    for (size_t cut = 1; cut < n; ++cut) {
      lower += cost[cut - 1];
      for (uint32_t k = offsets[cut - 1]; k < offsets[cut]; ++k) reach = std::max<size_t>(reach, pairs[k].j + 1);
      const double upper = total - lower + kBoundary * static_cast<double>(reach > cut ? reach - cut : 0);
      const double larger = std::max(lower, upper);
      if (larger < best) best = larger, part_begin_[1] = cut;
    }
  }
  // How far each part's partners reach (the uniform path's buffers: KickUniform), two
  // clumps beyond the last partner so that a pair of clumps is wholly inside or outside.
  part_reach_.assign(parts, n);
  for (int p = 0; p < parts; ++p) {
    size_t reach = part_begin_[p + 1];
    for (uint32_t k = offsets[part_begin_[p]]; k < offsets[part_begin_[p + 1]]; ++k) {
      reach = std::max<size_t>(reach, pairs[k].j + 1);
    }
    part_reach_[p] = std::min(n, reach + 2);
  }
  partition_valid_ = true;
}

// (Defined here, next to their caller in the contact stage, so that they inline.)
int DemWorld::CheckPoint(size_t c, bool bounded) const {
  // Finite iff every value times zero is zero (inf * 0 and NaN * 0 are NaN); the remove
  // stage's checks on the state the step leaves (Integrate's check_clump; a non-finite
  // force or torque has just made the velocity or the spin non-finite).
  const Eigen::Vector3d& x = state_.position[c];
  const Eigen::Vector3d z = x * 0.0 + state_.velocity[c] * 0.0 + state_.body_rate[c] * 0.0;
  if (!(z.x() == 0.0 && z.y() == 0.0 && z.z() == 0.0)) return 1;
  return bounded && !model_.config().domain.Contains(x) ? 2 : 0;
}

int DemWorld::KickPoint(size_t c, bool bounded) {
  const int sh = state_.shape[c];
  state_.velocity[c] += shape_kick_v_[sh] * state_.force[c];
  state_.body_rate[c] += shape_kick_w_[sh] * state_.torque[c];
  return CheckPoint(c, bounded);
}

void DemWorld::PrepareContactStage() {
  const size_t clumps = state_.size();
  const int parts = step_threads_;
  // Uniform path on several threads: every part has a buffer of its own (UniformPart).
  const size_t buffers = static_cast<size_t>(uniform_ && parts > 1 ? parts : parts - 1);
  thread_force_.resize(buffers * clumps);
  thread_torque_.resize(buffers * clumps);
  scratch_.resize(parts);
  for (ThreadScratch& sc : scratch_) sc.first_bad = static_cast<long long>(clumps), sc.outside = false;
  PrepareAhead();
}

void DemWorld::UniformPart(int p, const std::vector<WallHistory>& walls) {
  // Part p's buffer, zeroed from its first sphere to its farthest partner: a half list's
  // partners come after the row's sphere, so the part writes nothing outside. The state's
  // force, velocities and position of a part's clumps are then written by its own thread
  // only (KickUniform sums the buffers into them, the drift takes the same split): they
  // stay in that core's cache.
  const size_t clumps = state_.size();
  const size_t first = part_begin_[p];
  Eigen::Vector3d* force = &thread_force_[static_cast<size_t>(p) * clumps];
  Eigen::Vector3d* torque = &thread_torque_[static_cast<size_t>(p) * clumps];
  std::fill(force + first, force + part_reach_[p], Eigen::Vector3d::Zero());
  std::fill(torque + first, torque + part_reach_[p], Eigen::Vector3d::Zero());
  UniformRange(first, part_begin_[p + 1], walls, force, torque, &scratch_[p]);
}

void DemWorld::ContactStage() {
  GatherWallHistory();
  PrepareContactStage();
  const size_t clumps = state_.size();
  const int parts = step_threads_;
  // Every part zeroes its own buffer (part 0: the state, with gravity) and sums its
  // contacts into it; after the one barrier the buffers are added in part order.
  auto run_part = [&](int p) {
    if (uniform_ && parts > 1) {
      UniformPart(p, wall_history_);
      return;
    }
    Eigen::Vector3d* force = p == 0 ? state_.force.data() : &thread_force_[(p - 1) * clumps];
    Eigen::Vector3d* torque = p == 0 ? state_.torque.data() : &thread_torque_[(p - 1) * clumps];
    if (p == 0) {
      for (size_t c = 0; c < clumps; ++c) {
        force[c] = shape_weight_[state_.shape[c]];  // mass * gravity
        torque[c] = Eigen::Vector3d::Zero();
      }
    } else {
      std::fill(force, force + clumps, Eigen::Vector3d::Zero());
      std::fill(torque, torque + clumps, Eigen::Vector3d::Zero());
    }
    const size_t begin = part_begin_[p], end = part_begin_[p + 1];
    switch (kernel_) {
      case StepKernel::kUniform:
        UniformRange(begin, end, wall_history_, force, torque, &scratch_[p]);
        break;
      case StepKernel::kPointSpheres:
        if (shape_kernel_.size() == 1) {
          PointRange<true>(begin, end, force, torque, &scratch_[p]);
        } else {
          PointRange<false>(begin, end, force, torque, &scratch_[p]);
        }
        break;
      case StepKernel::kFusedClumps:
        ContactRange<true>(begin, end, force, torque, &scratch_[p]);
        break;
      case StepKernel::kSubModels:
        ContactRange<false>(begin, end, force, torque, &scratch_[p]);
        break;
    }
  };
  // Point path: the second half kick (and the remove stage's checks) of each clump as soon
  // as its force is complete, in the same pass (KickPoint; IntegrateSecondHalf is empty).
  const bool kick = all_point_;
  const bool bounded = !model_.config().domain.empty();
  long long first_bad = static_cast<long long>(clumps);
  bool outside = false;
  if (parts == 1) {
    run_part(0);
    if (uniform_) {
      KickUniform(0, clumps, 0, bounded, &scratch_[0]);
    } else if (kick) {
      for (size_t c = 0; c < clumps; ++c) {
        const int r = KickPoint(c, bounded);
        if (r == 1) first_bad = std::min(first_bad, static_cast<long long>(c));
        if (r == 2) outside = true;
      }
    }
  } else {
#pragma omp parallel num_threads(parts)
    {
      const int t = omp_get_thread_num(), nt = omp_get_num_threads();
      for (int p = t; p < parts; p += nt) run_part(p);
#pragma omp barrier
      if (uniform_) {
        // Each part kicks its own clumps, with the buffers of the parts up to it.
        for (int p = t; p < parts; p += nt) KickUniform(part_begin_[p], part_begin_[p + 1], p + 1, bounded, &scratch_[p]);
      } else {
#pragma omp for schedule(static) nowait reduction(min : first_bad) reduction(|| : outside)
        for (size_t c = 0; c < clumps; ++c) {
          for (int p = 1; p < parts; ++p) {
            state_.force[c] += thread_force_[(p - 1) * clumps + c];
            state_.torque[c] += thread_torque_[(p - 1) * clumps + c];
          }
          if (kick) {
            const int r = KickPoint(c, bounded);
            if (r == 1) first_bad = std::min(first_bad, static_cast<long long>(c));
            if (r == 2) outside = true;
          }
        }
      }
    }
  }
  FinishContactStage(first_bad, outside);
}

void DemWorld::FinishContactStage(long long first_bad, bool outside) {
  if (uniform_) {  // KickUniform's findings, by part
    for (const ThreadScratch& sc : scratch_) {
      first_bad = std::min(first_bad, sc.first_bad);
      outside = outside || sc.outside;
    }
  }
  if (all_point_) {
    first_bad_ = first_bad;
    outside_ = outside;
  }
  if (uniform_) FinishAhead();
  contact_count_ = 0;
  for (const ThreadScratch& s : scratch_) contact_count_ += s.contacts;
  // UniformStep leaves each part's wall history with the part (its wall_in) for the next
  // such step: no serial copy every step (~4 us of the ~150 a 5k step takes).
  if (walls_by_part_) return;
  // The parts' wall contacts, in part order, are in sphere order: key-sorted.
  if (scratch_.size() == 1) {
    wall_history_.swap(scratch_[0].wall_out);  // one part: no copy
    return;
  }
  next_wall_history_.clear();
  for (const ThreadScratch& s : scratch_) {
    next_wall_history_.insert(next_wall_history_.end(), s.wall_out.begin(), s.wall_out.end());
  }
  wall_history_.swap(next_wall_history_);
}

void DemWorld::GatherWallHistory() {
  if (!walls_by_part_) return;
  wall_history_ = WholeWallHistory();
  for (ThreadScratch& s : scratch_) s.wall_in.clear();
  walls_by_part_ = false;
}

std::vector<DemWorld::WallHistory> DemWorld::WholeWallHistory() const {
  if (!walls_by_part_) return wall_history_;
  std::vector<WallHistory> whole;
  for (const ThreadScratch& s : scratch_) whole.insert(whole.end(), s.wall_in.begin(), s.wall_in.end());
  return whole;
}

void DemWorld::ScatterWallHistory() {
  // Part p's spheres have the keys from sphere_key_[part_begin_[p]] on (keys grow with the
  // index), so its entries are one run of the key-sorted history.
  const size_t parts = part_begin_.size() - 1, n = sphere_key_.size();
  auto start_of = [&](size_t s) { return s < n ? WallHistoryFrom(s, n) : wall_history_.data() + wall_history_.size(); };
  for (size_t p = 0; p < parts; ++p) {
    scratch_[p].wall_in.assign(start_of(part_begin_[p]), start_of(part_begin_[p + 1]));
  }
  wall_history_.clear();
  walls_by_part_ = true;
}

template <bool kFused>
void DemWorld::ContactRange(size_t begin, size_t end, Eigen::Vector3d* force, Eigen::Vector3d* torque,
                            ThreadScratch* scratch) {
  const double dt = model_.config().time_step;
  const ContactLaw& law = model_.law();
  const std::vector<SpherePair>& pairs = neighbours_.pairs();
  const std::vector<uint32_t>& offsets = neighbours_.offsets();
  scratch->wall_out.clear();
  scratch->contacts = 0;
  const WallHistory* last = wall_history_.data() + wall_history_.size();
  const WallHistory* cursor = WallHistoryFrom(begin, end);
  size_t contacts = 0;
  for (size_t a = begin; a < end; ++a) {
    if constexpr (kFused) {
      FusedRow(a, force, torque, &contacts);
      WallContacts(a, cursor, last, force, torque, scratch);
      continue;
    }
    const ContactSide si = Side(a);
    const uint32_t ci = sphere_owner_[a];
    for (uint32_t k = offsets[a]; k < offsets[a + 1]; ++k) {
      const uint32_t b = pairs[k].j;
      // Cheap rejection: clearly apart by more than any rounding of the exact test.
      const double reach = si.radius + sphere_hot_[b].radius;
      if ((si.centre - sphere_hot_[b].centre).squaredNorm() > reach * reach * (1.0 + 1e-9)) {
        pair_touching_[k] = 0;
        continue;
      }
      const ContactSide sj = Side(b);
      const PairCoefficients& coef = model_.Pair(sphere_material_[a], sphere_material_[b]);
      const uint32_t cj = sphere_owner_[b];
      ContactState st;
      if (pair_touching_[k]) {
        st.xi = pair_xi_[k];
        st.rolling_torque = pair_rolling_[k].torque;
        st.rolling_angle = pair_rolling_[k].angle;
      }
      const auto f = law.ComputeSphereSphere(si, sj, dt, coef, &st);
      if (!f) {
        pair_touching_[k] = 0;
        continue;
      }
      pair_xi_[k] = st.xi;
      pair_rolling_[k] = {st.rolling_torque, st.rolling_angle};
      force[ci] += f->force_i;
      torque[ci] += f->torque_i;
      force[cj] += f->force_j;
      torque[cj] += f->torque_j;
      pair_touching_[k] = 1;
      ++contacts;
    }
    WallContacts(a, cursor, last, force, torque, scratch);
  }
  scratch->contacts += contacts;
}

const DemWorld::WallHistory* DemWorld::WallHistoryFrom(size_t begin, size_t end) const {
  return WallHistoryFrom(begin, end, wall_history_);
}

const DemWorld::WallHistory* DemWorld::WallHistoryFrom(size_t begin, size_t end,
                                                       const std::vector<WallHistory>& history) const {
  const WallHistory* last = history.data() + history.size();
  if (begin >= end) return last;
  return std::lower_bound(history.data(), last, sphere_key_[begin],
                          [](const WallHistory& h, uint64_t key) { return h.sphere_key < key; });
}

ContactSide DemWorld::Side(size_t s) const {
  if (uniform_) {
    // Sphere s is clump s, at its centre of mass; body_rate is the world rate (Append).
    ContactSide side;
    side.centre = state_.position[s];
    side.radius = sphere_radius_[s];
    side.com = state_.position[s];
    side.velocity = state_.velocity[s];
    side.omega = state_.body_rate[s];
    side.mass = shape_mass_[0];
    side.inertia = shape_inertia_[0];
    return side;
  }
  const SphereHot& h = sphere_hot_[s];
  const SphereKin& k = sphere_kin_[s];
  ContactSide side;
  side.centre = h.centre;
  side.radius = h.radius;
  side.com = k.com;
  side.velocity = k.velocity;
  side.omega = k.omega;
  side.mass = shape_mass_[k.shape];
  side.inertia = shape_inertia_[k.shape];
  return side;
}

// ContactLaw::ComputeSphereSphere for the linear spring-dashpot normal and the Coulomb
// spring tangential model, inlined (see FusedRolling above): the same expressions in the
// same order, on the split sphere view. Sphere i's force and torque are summed in
// registers over the row (the same additions in the same order: no partner of a row is
// of the row's clump).
void DemWorld::FusedRow(size_t a, Eigen::Vector3d* force, Eigen::Vector3d* torque, size_t* contacts) {
  const double dt = model_.config().time_step;
  const std::vector<SpherePair>& pairs = neighbours_.pairs();
  const std::vector<uint32_t>& offsets = neighbours_.offsets();
  const size_t materials = static_cast<size_t>(model_.material_count());
  const size_t shape_count = model_.config().shapes.size();
  const SphereHot& hi = sphere_hot_[a];
  const SphereKin& ki = sphere_kin_[a];
  const uint32_t ci = ki.owner;
  const size_t shape_row = static_cast<size_t>(ki.shape) * shape_count;
  const uint32_t k_end = offsets[a + 1];
  uint32_t k = offsets[a];
  Eigen::Vector3d acc_f = force[ci], acc_t = torque[ci];
  size_t n_contacts = 0;
  const SpherePair* pp = pairs.data();
  uint8_t* touching = pair_touching_.data();
  Eigen::Vector3d* pxi = pair_xi_.data();
  for (; k < k_end; ++k) {
    const uint32_t b = pp[k].j;
    const SphereHot& hj = sphere_hot_[b];
    const Eigen::Vector3d d = hi.centre - hj.centre;
    const double reach = hi.radius + hj.radius;
    // Cheap rejection: clearly apart by more than any rounding of the exact test.
    if (d.squaredNorm() > reach * reach * (1.0 + 1e-9)) {
      touching[k] = 0;
      continue;
    }
    const double dist = d.norm();
    const double delta = hi.radius + hj.radius - dist;
    if (delta <= 0.0) {
      touching[k] = 0;
      continue;
    }
    const SphereKin& kj = sphere_kin_[b];
    PairKernel local;
    const PairKernel* kc;
    if (!shape_kernel_.empty()) {
      kc = &shape_kernel_[shape_row + kj.shape];
    } else {
      local = MakePairKernel(EffectiveMass(shape_mass_[ki.shape], shape_mass_[kj.shape]),
                             pair_constants_[sphere_material_[a] * materials + sphere_material_[b]]);
      kc = &local;
    }
    const Eigen::Vector3d n = d / dist;
    const Eigen::Vector3d contact_point = hi.centre - (hi.radius - 0.5 * delta) * n;
    const Eigen::Vector3d lever_i = contact_point - ki.com;
    const Eigen::Vector3d lever_j = contact_point - kj.com;
    const Eigen::Vector3d vel_j_at_c = kj.velocity + kj.omega.cross(lever_j);
    const Eigen::Vector3d vel_i_at_c = ki.velocity + ki.omega.cross(lever_i);
    const Eigen::Vector3d v_rel = vel_i_at_c - vel_j_at_c;
    const double v_n = v_rel.dot(n);
    const Eigen::Vector3d v_t = v_rel - v_n * n;
    NormalResult normal;
    normal.k_n = kc->k_n;
    normal.gamma_n = kc->gamma_n;
    normal.force = contact_law::LinearNormalForce<Lanes>(kc->k_n, kc->gamma_n, delta, v_n);

    TangentialResult tangential;
    tangential.k_t = kc->k_t;
    Vec3 spring = touching[k] ? contact_law::RotateSpring<Lanes>(Components(pxi[k]), Components(n)) : Vec3{0.0, 0.0, 0.0};
    Vec3 f_t;
    tangential.sliding = contact_law::CoulombSpring<Lanes>(kc->k_t, kc->gamma_t, kc->mu * normal.force, Components(v_t),
                                                           dt, &spring, &f_t);
    const Eigen::Vector3d xi(spring.x, spring.y, spring.z), f(f_t.x, f_t.y, f_t.z);
    pxi[k] = xi;
    tangential.force = f;

    const Eigen::Vector3d fc = normal.force * n + f;
    PairForce out;
    out.force = fc;
    out.torque_i = lever_i.cross(fc);
    out.torque_j = lever_j.cross(-fc);
    if (kc->rolling) {
      const ContactSide si = Side(a), sj = Side(b);
      FusedRolling(si, sj, dt, model_.law(), model_.Pair(sphere_material_[a], sphere_material_[b]), normal,
                   tangential, n, delta, contact_point, lever_i, lever_j, v_rel, v_n, v_t, kc->m_eff, xi, &out);
    }
    const uint32_t cj = kj.owner;
    acc_f += out.force;
    acc_t += out.torque_i;
    force[cj] += -out.force;
    torque[cj] += out.torque_j;
    touching[k] = 1;
    ++n_contacts;
  }
  force[ci] = acc_f;
  torque[ci] = acc_t;
  *contacts += n_contacts;
}

void DemWorld::WallContacts(size_t s, const WallHistory*& cursor, const WallHistory* last, Eigen::Vector3d* force,
                            Eigen::Vector3d* torque, ThreadScratch* scratch) const {
  const DemModelConfig& cfg = model_.config();
  // No plate within reach until the next list build, and no mesh: nothing to do (the
  // history cursor catches up at the next sphere that has a wall to test).
  const uint32_t near = plate_near_[s];
  if (near == 0 && cfg.walls.meshes.empty()) return;
  const Eigen::Vector3d& centre = SphereCentre(s);
  const double radius = sphere_radius_[s];
  const uint32_t c = sphere_owner_[s];
  const uint64_t key = sphere_key_[s];
  // This sphere's wall contacts of the last step (the history is sorted by sphere key).
  while (cursor != last && cursor->sphere_key < key) ++cursor;
  const WallHistory* mine = cursor;
  while (cursor != last && cursor->sphere_key == key) ++cursor;
  const WallHistory* mine_end = cursor;
  auto apply = [&](const geometry::WallContact& wc, const Eigen::Vector3d& surface_velocity) {
    const uint32_t feature = WallFeature(wc.wall.value, wc.triangle);
    ContactState st;
    for (const WallHistory* h = mine; h != mine_end; ++h) {
      if (h->feature == feature) {
        st = h->state;
        break;
      }
    }
    ContactWall wall;
    wall.point = wc.point;
    wall.normal = wc.normal;
    wall.surface_velocity = surface_velocity;
    const auto f = model_.law().ComputeSphereWall(
        Side(s), wall, cfg.time_step, model_.Pair(sphere_material_[s], model_.WallMaterial(wc.wall.value)), &st);
    if (!f) return;
    force[c] += f->force_i;
    torque[c] += f->torque_i;
    scratch->wall_out.push_back({key, feature, st});
    ++scratch->contacts;
  };
  geometry::WallContact wc;
  const bool point = fused_ && (uniform_ || point_sphere_[sphere_kin_[s].shape]);
  for (size_t w = 0; w < plate_view_.size(); ++w) {
    if (w < 32 && !(near >> w & 1u)) continue;
    const PlateView& pv = plate_view_[w];
    // Farther from the plate's plane than a radius: no contact (cheap test first).
    if (std::abs((centre - pv.centre).dot(pv.normal)) >= radius) continue;
    if (point && FusedPlateContact(s, w, mine, mine_end, force, torque, scratch)) continue;
    const geometry::Plate& plate = cfg.walls.plates[w];
    if (geometry::SpherePlateContact(centre, radius, plate, &wc)) apply(wc, plate.properties.surface_velocity);
  }
  for (const auto& mesh : cfg.walls.meshes) {
    scratch->mesh_contacts.clear();
    geometry::SphereMeshContacts(centre, radius, mesh, &scratch->mesh_contacts);
    for (const auto& m : scratch->mesh_contacts) apply(m, mesh.properties.surface_velocity);
  }
}

bool DemWorld::FusedPlateContact(size_t s, size_t w, const WallHistory* mine, const WallHistory* mine_end,
                                 Eigen::Vector3d* force, Eigen::Vector3d* torque, ThreadScratch* scratch) const {
  const PlateView& pv = plate_view_[w];
  // The sphere as the contact view has it, or (uniform path) as the state does.
  const Eigen::Vector3d& centre = SphereCentre(s);
  const double radius = sphere_radius_[s];
  const size_t shape = uniform_ ? 0 : sphere_kin_[s].shape;
  const Eigen::Vector3d& velocity = uniform_ ? state_.velocity[s] : sphere_kin_[s].velocity;
  const Eigen::Vector3d& omega = uniform_ ? state_.body_rate[s] : sphere_kin_[s].omega;
  const PairKernel& kc = plate_kernel_[shape * plate_view_.size() + w];
  if (kc.rolling) return false;
  // Scalar code on purpose: the same expressions as the Eigen form of ComputeSphereWall,
  // without its temporaries (this runs for every sphere on a wall, every step).
  const double dx = centre.x() - pv.centre.x(), dy = centre.y() - pv.centre.y(), dz = centre.z() - pv.centre.z();
  // Only a centre that projects strictly inside the plate: the closest point is then the
  // projection and the contact normal the plate's (SpherePlateContact); rims take the
  // general path.
  const double du = dx * pv.u.x() + dy * pv.u.y() + dz * pv.u.z();
  const double dv = dx * pv.v.x() + dy * pv.v.y() + dz * pv.v.z();
  if (!(std::abs(du) < pv.half_u && std::abs(dv) < pv.half_v)) return false;
  const double h = dx * pv.normal.x() + dy * pv.normal.y() + dz * pv.normal.z();
  // One-sided: only the face pushes, out along +n, for a centre less than a radius deep.
  // Two-sided: from the side the centre is on.
  const bool front = pv.one_sided || h >= 0.0;
  const double sign = front ? 1.0 : -1.0;
  const double nx = sign * pv.normal.x(), ny = sign * pv.normal.y(), nz = sign * pv.normal.z();
  const double height = front ? h : -h;
  const double delta = radius - height;
  if (!(delta > 0.0)) return true;  // no contact (and none on the general path either)
  // SphereWallGeometry and ContactLaw::Compute for a point sphere (com = centre): the
  // lever is -a n, a = r - delta / 2.
  const double a = radius - 0.5 * delta;
  const double wx = omega.x(), wy = omega.y(), wz = omega.z();
  const double vrx = velocity.x() - a * (wy * nz - wz * ny) - pv.surface_velocity.x();
  const double vry = velocity.y() - a * (wz * nx - wx * nz) - pv.surface_velocity.y();
  const double vrz = velocity.z() - a * (wx * ny - wy * nx) - pv.surface_velocity.z();
  const double v_n = vrx * nx + vry * ny + vrz * nz;
  const double vtx = vrx - v_n * nx, vty = vry - v_n * ny, vtz = vrz - v_n * nz;
  const double f_n = contact_law::LinearNormalForce<Lanes>(kc.k_n, kc.gamma_n, delta, v_n);
  const Eigen::Vector3d* old = nullptr;
  for (const WallHistory* p = mine; p != mine_end; ++p) {
    if (p->feature == pv.feature) {
      old = &p->state.xi;
      break;
    }
  }
  const Vec3 n{nx, ny, nz};
  Vec3 spring = old ? contact_law::RotateSpring<Lanes>(Components(*old), n) : Vec3{0.0, 0.0, 0.0};
  Vec3 f_t;
  contact_law::CoulombSpring<Lanes>(kc.k_t, kc.gamma_t, kc.mu * f_n, {vtx, vty, vtz}, model_.config().time_step, &spring,
                                    &f_t);
  const double ex = spring.x, ey = spring.y, ez = spring.z, fx = f_t.x, fy = f_t.y, fz = f_t.z;
  const uint32_t c = sphere_owner_[s];
  double* fo = force[c].data();
  double* to = torque[c].data();
  fo[0] += f_n * nx + fx, fo[1] += f_n * ny + fy, fo[2] += f_n * nz + fz;
  to[0] += -a * (ny * fz - nz * fy), to[1] += -a * (nz * fx - nx * fz), to[2] += -a * (nx * fy - ny * fx);
  WallHistory& out = scratch->wall_out.emplace_back();
  out.sphere_key = sphere_key_[s];
  out.feature = pv.feature;
  out.state.xi = Eigen::Vector3d(ex, ey, ez);
  ++scratch->contacts;
  return true;
}

template <bool kOneShape>
void DemWorld::PointRange(size_t begin, size_t end, Eigen::Vector3d* force, Eigen::Vector3d* torque,
                          ThreadScratch* scratch) {
  scratch->wall_out.clear();
  scratch->contacts = 0;
  const WallHistory* last = wall_history_.data() + wall_history_.size();
  const WallHistory* cursor = WallHistoryFrom(begin, end);
  size_t contacts = 0;
  for (size_t a = begin; a < end; ++a) {
    PointRow<kOneShape>(a, force, torque, &contacts);
    WallContacts(a, cursor, last, force, torque, scratch);
  }
  scratch->contacts += contacts;
}

// The fused kernel (FusedRow) for two point spheres: the centre is the centre of mass, so
// with a_i = r_i - delta / 2 and a_j = r_j - delta / 2 the levers are -a_i n and +a_j n,
// the velocity of i relative to j at the contact point is
//   v_i - v_j - (a_i w_i + a_j w_j) x n,
// and the torques are -a_i n x F and -a_j n x F (the normal part has no moment). The same
// model as the general law, in fewer operations (so not the same last bits).
template <bool kOneShape>
void DemWorld::PointRow(size_t a, Eigen::Vector3d* force, Eigen::Vector3d* torque, size_t* contacts) {
  const double dt = model_.config().time_step;
  const SpherePair* pp = neighbours_.pairs().data();
  const uint32_t* offsets = neighbours_.offsets().data();
  const size_t shape_count = model_.config().shapes.size();
  const SphereHot* hot = sphere_hot_.data();
  const SphereKin* kin = sphere_kin_.data();
  const SphereHot& hi = hot[a];
  const SphereKin& ki = kin[a];
  const size_t shape_row = static_cast<size_t>(ki.shape) * shape_count;
  const double xa = hi.centre.x(), ya = hi.centre.y(), za = hi.centre.z(), ra = hi.radius;
  const double vxa = ki.velocity.x(), vya = ki.velocity.y(), vza = ki.velocity.z();
  const double wxa = ki.omega.x(), wya = ki.omega.y(), wza = ki.omega.z();
  double fxa = 0.0, fya = 0.0, fza = 0.0, txa = 0.0, tya = 0.0, tza = 0.0;
  size_t n_contacts = 0;
  uint8_t* touching = pair_touching_.data();
  Eigen::Vector3d* pxi = pair_xi_.data();
  const uint32_t k_end = offsets[a + 1];
  for (uint32_t k = offsets[a]; k < k_end; ++k) {
    const uint32_t b = pp[k].j;
    const SphereHot& hj = hot[b];
    const double dx = xa - hj.centre.x(), dy = ya - hj.centre.y(), dz = za - hj.centre.z();
    const double reach = ra + hj.radius;
    const double r2 = dx * dx + dy * dy + dz * dz;
    if (r2 >= reach * reach) {  // sqrt is monotonic: dist >= reach, no overlap
      touching[k] = 0;
      continue;
    }
    const double dist = std::sqrt(r2);
    const double delta = reach - dist;
    if (!(delta > 0.0)) {
      touching[k] = 0;
      continue;
    }
    const SphereKin& kj = kin[b];
    const PairKernel& kc = kOneShape ? shape_kernel_[0] : shape_kernel_[shape_row + kj.shape];
    const double inv = 1.0 / dist;
    const double nx = dx * inv, ny = dy * inv, nz = dz * inv;
    const double ai = ra - 0.5 * delta, aj = hj.radius - 0.5 * delta;
    // s = a_i w_i + a_j w_j; v_rel = v_i - v_j - s x n
    const double sx = ai * wxa + aj * kj.omega.x(), sy = ai * wya + aj * kj.omega.y(), sz = ai * wza + aj * kj.omega.z();
    const double vrx = (vxa - kj.velocity.x()) - (sy * nz - sz * ny);
    const double vry = (vya - kj.velocity.y()) - (sz * nx - sx * nz);
    const double vrz = (vza - kj.velocity.z()) - (sx * ny - sy * nx);
    const double v_n = vrx * nx + vry * ny + vrz * nz;
    const double vtx = vrx - v_n * nx, vty = vry - v_n * ny, vtz = vrz - v_n * nz;
    const double f_n = contact_law::LinearNormalForce<Lanes>(kc.k_n, kc.gamma_n, delta, v_n);
    Vec3 spring = touching[k] ? contact_law::RotateSpring<Lanes>(Components(pxi[k]), {nx, ny, nz}) : Vec3{0.0, 0.0, 0.0};
    Vec3 f_t;
    const bool sliding =
        contact_law::CoulombSpring<Lanes>(kc.k_t, kc.gamma_t, kc.mu * f_n, {vtx, vty, vtz}, dt, &spring, &f_t);
    const double ex = spring.x, ey = spring.y, ez = spring.z, ftx = f_t.x, fty = f_t.y, ftz = f_t.z;
    pxi[k] = Eigen::Vector3d(ex, ey, ez);
    const double fx = f_n * nx + ftx, fy = f_n * ny + fty, fz = f_n * nz + ftz;
    // n x F_t: the moment arm of both torques.
    const double mx = ny * ftz - nz * fty, my = nz * ftx - nx * ftz, mz = nx * fty - ny * ftx;
    Eigen::Vector3d ti(-ai * mx, -ai * my, -ai * mz), tj(-aj * mx, -aj * my, -aj * mz);
    if (kc.rolling) {
      // The rolling model wants the full geometry: rebuild it (rare: mu_r > 0 only).
      PairForce out;
      out.force = Eigen::Vector3d(fx, fy, fz);
      out.torque_i = ti;
      out.torque_j = tj;
      const Eigen::Vector3d n(nx, ny, nz);
      const Eigen::Vector3d contact_point = hi.centre - ai * n;
      const Eigen::Vector3d v_rel(vrx, vry, vrz), v_t(vtx, vty, vtz);
      NormalResult normal;
      normal.k_n = kc.k_n;
      normal.gamma_n = kc.gamma_n;
      normal.force = f_n;
      TangentialResult tangential;
      tangential.k_t = kc.k_t;
      tangential.force = Eigen::Vector3d(ftx, fty, ftz);
      tangential.sliding = sliding;
      FusedRolling(Side(a), Side(b), dt, model_.law(), model_.Pair(sphere_material_[a], sphere_material_[b]), normal,
                   tangential, n, delta, contact_point, contact_point - hi.centre, contact_point - hj.centre, v_rel,
                   v_n, v_t, kc.m_eff, pxi[k], &out);
      ti = out.torque_i;
      tj = out.torque_j;
    }
    fxa += fx, fya += fy, fza += fz;
    txa += ti.x(), tya += ti.y(), tza += ti.z();
    force[b] -= Eigen::Vector3d(fx, fy, fz);
    torque[b] += tj;
    touching[k] = 1;
    ++n_contacts;
  }
  force[a] += Eigen::Vector3d(fxa, fya, fza);
  torque[a] += Eigen::Vector3d(txa, tya, tza);
  *contacts += n_contacts;
}

}  // namespace sorter::engine::dem
