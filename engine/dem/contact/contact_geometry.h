// Shared geometry of one sphere-sphere or sphere-wall contact, computed once per contact
// per step and handed to every sub-model (normal, tangential, rolling), plus the
// per-contact history the sub-models keep between steps.
//
//            j                 i
//          .---.             .---.
//         /     \  c       /     \        n : unit normal from j to i
//        |   o---|---X---|---o   |  -> n  delta : overlap, r_i + r_j - |x_i - x_j| > 0
//         \     /   <delta>\     /        c : contact point, middle of the overlap
//          '---'             '---'
//
// A side is a sphere that belongs to a rigid body (a clump, or a single sphere whose centre
// is the body's centre of mass): the velocity at the contact point is v + omega x (c - com),
// so the same code serves clumps. A wall is a plane with a surface velocity (a belt) and
// infinite mass: m* = m_i, R* = r_i, I* = I_i.
//
// Sign convention: v_rel = (velocity of i at c) - (velocity of j at c); its normal part
// v_n = v_rel . n is negative while the spheres approach, so the overlap grows at -v_n.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <optional>

namespace sorter::engine {

// The effective (reduced) mass m* = m_i m_j / (m_i + m_j) of two bodies in contact; a wall
// has infinite mass, so against a wall m* is the body's mass.
inline double EffectiveMass(double m_i, double m_j) { return m_i * m_j / (m_i + m_j); }

// One sphere of a rigid body, as the contact sees it. All in the world frame.
struct ContactSide {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();    // m, sphere centre
  double radius = 0.0;                                 // m, sphere radius
  Eigen::Vector3d com = Eigen::Vector3d::Zero();       // m, body centre of mass
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // m/s, velocity of the com
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();     // rad/s, body angular velocity
  double mass = 0.0;                                   // kg, body mass
  // kg m^2, a scalar moment of inertia of the body for the rolling sub-models. For a clump,
  // REQUIRES: its smallest principal moment, so the rolling-torque cap derived from it is
  // conservative (never lets the torque reverse the spin about any axis).
  double inertia = 0.0;
};

// An infinite plane; spheres touch it from the side `normal` points to.
struct ContactWall {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();             // m, any point of the plane
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();           // unit outward normal
  Eigen::Vector3d surface_velocity = Eigen::Vector3d::Zero();  // m/s (belt speed), in plane
};

struct ContactGeometry {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();          // unit normal, from j to i
  double delta = 0.0;                                    // m, overlap (> 0)
  Eigen::Vector3d contact_point = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d lever_i = Eigen::Vector3d::Zero();     // m, c - com_i
  Eigen::Vector3d lever_j = Eigen::Vector3d::Zero();     // m, c - com_j (zero for a wall)
  Eigen::Vector3d v_rel = Eigen::Vector3d::Zero();       // m/s, at c, i minus j
  double v_n = 0.0;                                      // m/s, v_rel . n (< 0: approach)
  Eigen::Vector3d v_t = Eigen::Vector3d::Zero();         // m/s, v_rel - v_n n
  Eigen::Vector3d omega_rel = Eigen::Vector3d::Zero();   // rad/s, omega_i - omega_j
  double m_eff = 0.0;        // kg, m_i m_j/(m_i+m_j), m_i for a wall
  double r_eff = 0.0;        // m, r_i r_j/(r_i+r_j), r_i for a wall (rolling radius R_r)
  // kg m^2, I_i I_j/(I_i+I_j) (I_i for a wall): omega_rel changes at T / inertia_eff under
  // an equal-and-opposite torque pair T.
  double inertia_eff = 0.0;
  // kg m^2, the moment of inertia of the relative rolling mode about the contact point,
  // [1/(I_i + m_i r_i^2) + 1/(I_j + m_j r_j^2)]^-1 (Ai et al. 2011, Eq. 13).
  double inertia_contact = 0.0;
  double dt = 0.0;           // s, time step
  bool wall = false;
};

// Contact history, kept per contact by the caller (contact list) between steps. A new
// contact starts from a value-initialised state.
struct ContactState {
  Eigen::Vector3d xi = Eigen::Vector3d::Zero();  // m, accumulated tangential displacement
  // N m, the elastic-plastic model's spring torque (on i), kept in the tangent plane.
  Eigen::Vector3d rolling_torque = Eigen::Vector3d::Zero();
  double rolling_angle = 0.0;  // rad, accumulated |omega_roll| dt (diagnostics only)
};

// Geometry of sphere i against sphere j; nullopt if they do not overlap.
// REQUIRES: positive radii, masses and inertias; dt > 0; centres not coincident.
// The reduced radius, moment of inertia and contact-point inertia of two spheres (the
// rolling models read them): r_eff, inertia_eff and inertia_contact of g.
void SetPairInertias(const ContactSide& i, const ContactSide& j, ContactGeometry* g);

std::optional<ContactGeometry> SphereSphereGeometry(const ContactSide& i, const ContactSide& j,
                                                    double dt);

// Geometry of sphere i against a wall; nullopt if it does not overlap.
std::optional<ContactGeometry> SphereWallGeometry(const ContactSide& i, const ContactWall& wall,
                                                  double dt);

}  // namespace sorter::engine
