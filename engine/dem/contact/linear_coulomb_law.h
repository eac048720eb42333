// The linear spring-dashpot normal force and the Coulomb spring step, written once for
// every place that evaluates them: the sub-models (LinearSpringDashpotNormal::Compute,
// CoulombSpringStep, RotateIntoTangentPlane) and the fused kernels of DemWorld (FusedRow,
// FusedPlateContact, PointRow, and the four-lane UniformRow).
//
// The functions are templates over a lane policy L: ScalarLanes below for one contact in
// doubles, lanes::V4Lanes (engine/dem/world/vector_lanes.h) for four contacts in vector
// lanes. L gives the number type T, its comparison mask M and Select (mask ? a : b), Any
// and Sqrt. Each lane performs the IEEE operations of the scalar expression in the same
// order (no FMA: the project's -ffp-contract=off), so a contact has the same force in
// every kernel that accepts it, to the bit, and a change of the law here reaches all of
// them. The formulas themselves (seed Eq. 4, PHYSICS.md §3) are explained in
// normal_linear.h and tangential_coulomb.h.
#pragma once

// Instantiated with vector lanes only in always-inlined calls: no ABI question (as in
// vector_lanes.h).
#pragma GCC diagnostic ignored "-Wpsabi"

#include <cmath>

namespace sorter::engine::contact_law {

// One contact in doubles.
struct ScalarLanes {
  using T = double;
  using M = bool;
  [[gnu::always_inline]] static T Select(M mask, T a, T b) { return mask ? a : b; }
  [[gnu::always_inline]] static bool Any(M mask) { return mask; }
  [[gnu::always_inline]] static T Sqrt(T x) { return std::sqrt(x); }
};

// A vector in components (x, y, z), each of the lane type.
template <class L>
struct Vec3 {
  typename L::T x, y, z;
};

// F_n = max(0, k_n delta - gamma_n v_n): -v_n is the overlap rate; a negative total would
// pull the bodies together, so it is cut (std::max(0.0, raw) is (0 < raw) ? raw : 0).
template <class L>
[[gnu::always_inline]] inline typename L::T LinearNormalForce(double k_n, double gamma_n, typename L::T delta,
                                                              typename L::T v_n) {
  using T = typename L::T;
  const T raw = k_n * delta - gamma_n * v_n;
  const T zero{};
  return L::Select(zero < raw, raw, zero);
}

// The old spring turned into the plane normal to the unit n, its length kept; zero where
// it is zero or parallel to n (step 1 of tangential_coulomb.h).
template <class L>
[[gnu::always_inline]] inline Vec3<L> RotateSpring(const Vec3<L>& old, const Vec3<L>& n) {
  using T = typename L::T;
  const T zero{};
  const T len2 = old.x * old.x + old.y * old.y + old.z * old.z;
  const T on = old.x * n.x + old.y * n.y + old.z * n.z;
  const T px = old.x - on * n.x, py = old.y - on * n.y, pz = old.z - on * n.z;
  const T p2 = px * px + py * py + pz * pz;
  const auto rotate = (len2 != zero) & (p2 != zero);
  if (!L::Any(rotate)) return {zero, zero, zero};  // a new contact: no root, no division
  const T scale = L::Sqrt(L::Select(rotate, len2 / L::Select(rotate, p2, len2), zero));
  return {L::Select(rotate, px * scale, zero), L::Select(rotate, py * scale, zero), L::Select(rotate, pz * scale, zero)};
}

// Steps 2-4 of tangential_coulomb.h on the rotated spring `spring`: xi += v_t dt,
// F_t = -k_t xi - gamma_t v_t, capped at `cap` = mu F_n with the spring truncated to hold
// exactly the capped force. Writes the new spring and F_t; returns where it slides.
template <class L>
[[gnu::always_inline]] inline auto CoulombSpring(double k_t, double gamma_t, typename L::T cap,
                                              const Vec3<L>& v_t, double dt, Vec3<L>* spring,
                                              Vec3<L>* f_t) {
  using T = typename L::T;
  const T zero{};
  Vec3<L>& e = *spring;
  e.x += v_t.x * dt, e.y += v_t.y * dt, e.z += v_t.z * dt;
  T fx = -k_t * e.x - gamma_t * v_t.x, fy = -k_t * e.y - gamma_t * v_t.y, fz = -k_t * e.z - gamma_t * v_t.z;
  const T f2 = fx * fx + fy * fy + fz * fz;
  const auto slide = f2 > cap * cap;
  if (L::Any(slide)) {  // rare in a bed at rest: no root and no division otherwise
    // (The root of a lane that does not slide is taken of a positive stand-in.)
    const T scale = cap / L::Sqrt(L::Select(slide, f2, cap * cap + 1.0));
    fx = L::Select(slide, fx * scale, fx), fy = L::Select(slide, fy * scale, fy), fz = L::Select(slide, fz * scale, fz);
    if (k_t > 0.0) {
      e.x = L::Select(slide, -(fx + gamma_t * v_t.x) / k_t, e.x);
      e.y = L::Select(slide, -(fy + gamma_t * v_t.y) / k_t, e.y);
      e.z = L::Select(slide, -(fz + gamma_t * v_t.z) / k_t, e.z);
    } else {
      e.x = L::Select(slide, zero, e.x), e.y = L::Select(slide, zero, e.y), e.z = L::Select(slide, zero, e.z);
    }
  }
  *f_t = {fx, fy, fz};
  return slide;
}

// k_t = k_n 2(1-nu)/(2-nu) enters as k_n times the ratio (TangentialStiffnessRatio); its
// damping gamma_t = eta_t 2 sqrt(m* k_t), off (0) for eta_t = 0.
[[gnu::always_inline]] inline double LinearTangentialDamping(double damping_ratio, double m_eff, double k_t) {
  return damping_ratio > 0.0 ? damping_ratio * 2.0 * std::sqrt(m_eff * k_t) : 0.0;
}

}  // namespace sorter::engine::contact_law
