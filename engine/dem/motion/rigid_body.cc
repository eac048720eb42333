#include "engine/dem/motion/rigid_body.h"

#include <cmath>

namespace sorter::engine::dem {
namespace {

constexpr int kGyroIterations = 4;  // fixed-point iterations of the implicit half kick

// dw/dt = J^-1 (T - w x J w), body frame.
Eigen::Vector3d AngularAcceleration(const Eigen::Vector3d& moments, const Eigen::Vector3d& w,
                                    const Eigen::Vector3d& torque_body) {
  const Eigen::Vector3d jw = moments.cwiseProduct(w);
  return (torque_body - w.cross(jw)).cwiseQuotient(moments);
}

}  // namespace

void KickHalf(const RigidBodyInertia& inertia, const Eigen::Vector3d& force, const Eigen::Vector3d& torque, double dt,
              RigidBodyState* s) {
  const double h = 0.5 * dt;
  s->velocity += (h / inertia.mass) * force;
  const Eigen::Vector3d torque_body = s->orientation.conjugate() * torque;
  // Midpoint rule w1 = w0 + h f((w0 + w1)/2), solved by fixed-point iteration: converges
  // in a few iterations because h |w| is tiny at DEM steps.
  const Eigen::Vector3d w0 = s->body_rate;
  const Eigen::Vector3d& j = inertia.principal_moments;
  if (j.x() == j.y() && j.y() == j.z()) {  // a sphere: w x (J w) = 0, nothing to iterate
    s->body_rate = w0 + (h / j.x()) * torque_body;
    return;
  }
  Eigen::Vector3d w1 = w0 + h * AngularAcceleration(inertia.principal_moments, w0, torque_body);
  for (int it = 0; it < kGyroIterations; ++it) {
    const Eigen::Vector3d next = w0 + h * AngularAcceleration(inertia.principal_moments, 0.5 * (w0 + w1), torque_body);
    // At a fixed point every further iteration returns the same bits: stopping there is
    // the full iteration's result exactly, and at DEM steps it is reached in one or two.
    if (next == w1) break;
    w1 = next;
  }
  s->body_rate = w1;
}

void Drift(double dt, RigidBodyState* s) {
  s->position += dt * s->velocity;
  const double rate = s->body_rate.norm();
  if (rate > 0.0) {
    const double half = 0.5 * rate * dt;
    const Eigen::Vector3d axis = s->body_rate / rate;
    const Eigen::Quaterniond dq(std::cos(half), std::sin(half) * axis.x(), std::sin(half) * axis.y(),
                                std::sin(half) * axis.z());
    s->orientation = s->orientation * dq;  // body-frame rotation composes on the right
  }
  s->orientation.normalize();
}

Eigen::Vector3d WorldAngularVelocity(const RigidBodyState& s) { return s.orientation * s.body_rate; }

Eigen::Vector3d WorldAngularMomentum(const RigidBodyInertia& inertia, const RigidBodyState& s) {
  return s.orientation * inertia.principal_moments.cwiseProduct(s.body_rate);
}

double KineticEnergy(const RigidBodyInertia& inertia, const RigidBodyState& s) {
  return 0.5 * inertia.mass * s.velocity.squaredNorm() +
         0.5 * s.body_rate.dot(inertia.principal_moments.cwiseProduct(s.body_rate));
}

}  // namespace sorter::engine::dem
