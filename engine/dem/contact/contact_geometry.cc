#include "engine/dem/contact/contact_geometry.h"

#include <cassert>
#include <cmath>

namespace sorter::engine {
namespace {

// Fills the velocity parts once n, delta, the contact point and the levers are known.
void FinishKinematics(const ContactSide& i, const Eigen::Vector3d& vel_j_at_c,
                      const Eigen::Vector3d& omega_j, ContactGeometry* g) {
  const Eigen::Vector3d vel_i_at_c = i.velocity + i.omega.cross(g->lever_i);
  g->v_rel = vel_i_at_c - vel_j_at_c;
  g->v_n = g->v_rel.dot(g->n);
  g->v_t = g->v_rel - g->v_n * g->n;
  g->omega_rel = i.omega - omega_j;
}

}  // namespace

void SetPairInertias(const ContactSide& i, const ContactSide& j, ContactGeometry* g) {
  g->r_eff = i.radius * j.radius / (i.radius + j.radius);
  g->inertia_eff = i.inertia * j.inertia / (i.inertia + j.inertia);
  const double ci = i.inertia + i.mass * i.radius * i.radius;
  const double cj = j.inertia + j.mass * j.radius * j.radius;
  g->inertia_contact = ci * cj / (ci + cj);
}

std::optional<ContactGeometry> SphereSphereGeometry(const ContactSide& i, const ContactSide& j,
                                                    double dt) {
  assert(i.radius > 0.0 && j.radius > 0.0 && i.mass > 0.0 && j.mass > 0.0 && dt > 0.0);
  const Eigen::Vector3d d = i.centre - j.centre;
  const double dist = d.norm();
  const double delta = i.radius + j.radius - dist;
  if (delta <= 0.0) return std::nullopt;
  assert(dist > 0.0);
  ContactGeometry g;
  g.n = d / dist;
  g.delta = delta;
  // Middle of the overlap lens along the line of centres.
  g.contact_point = i.centre - (i.radius - 0.5 * delta) * g.n;
  g.lever_i = g.contact_point - i.com;
  g.lever_j = g.contact_point - j.com;
  const Eigen::Vector3d vel_j_at_c = j.velocity + j.omega.cross(g.lever_j);
  FinishKinematics(i, vel_j_at_c, j.omega, &g);
  g.m_eff = EffectiveMass(i.mass, j.mass);
  SetPairInertias(i, j, &g);
  g.dt = dt;
  g.wall = false;
  return g;
}

std::optional<ContactGeometry> SphereWallGeometry(const ContactSide& i, const ContactWall& wall,
                                                  double dt) {
  assert(i.radius > 0.0 && i.mass > 0.0 && dt > 0.0);
  const double height = (i.centre - wall.point).dot(wall.normal);
  const double delta = i.radius - height;
  if (delta <= 0.0) return std::nullopt;
  ContactGeometry g;
  g.n = wall.normal;
  g.delta = delta;
  g.contact_point = i.centre - (i.radius - 0.5 * delta) * g.n;
  g.lever_i = g.contact_point - i.com;
  g.lever_j = Eigen::Vector3d::Zero();
  FinishKinematics(i, wall.surface_velocity, Eigen::Vector3d::Zero(), &g);
  // The wall has infinite mass and inertia: every effective quantity is i's own.
  g.m_eff = i.mass;
  g.r_eff = i.radius;
  g.inertia_eff = i.inertia;
  g.inertia_contact = i.inertia + i.mass * i.radius * i.radius;
  g.dt = dt;
  g.wall = true;
  return g;
}

}  // namespace sorter::engine
