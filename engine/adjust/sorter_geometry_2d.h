// The sorting stage in the x-z plane (PHYSICS.md §1, §6) and the angle conventions.
//
//            z
//            ^              P1 +          reject container: opening P1..P0 (length l_c),
//            |                  .         inward normal (sin alpha, cos alpha)
//   belt     |                   .
//  ==========o  - - _             + P0    (pivot: lower, downstream end)
//  (edge at origin)    - _
//            |    jet  /   -  _           undeflected paths fall on
//            |  beta  /         -         into the accept container below
//            |  outlet +-------------> x
//
// Angle conventions (our choice; the seed's Tab. 2 and Fig. 10a are lost):
//  - beta (jet_angle_deg): elevation of the jet axis above the +x axis; the air blows along
//    (cos beta, sin beta). Positive beta turns the jet counterclockwise (upward) in this
//    view (x to the right, z up).
//  - alpha (opening_angle_deg): inclination of the reject-container opening to the
//    horizontal, the opening leaning back toward the belt: it runs from its pivot P0 up and
//    upstream to P1 = P0 + l_c (-cos alpha, sin alpha). Positive alpha makes the opening
//    steeper, which is a clockwise turn about P0 in this view.
//  - With alpha + beta = 90 deg the opening faces the jet axis squarely; the seed's initial
//    pair (60.4 deg, 29.6 deg) has exactly that property, which is why we read its angles
//    this way.
// Positions of the nozzle (outlet centre) and the reject pivot are measured from the belt's
// discharge edge; their heights are fixed, only x moves.
#pragma once

#include <Eigen/Core>
#include <array>

namespace sorter::engine {

struct NozzlePlacement {
  double x = 0.004;              // m, outlet centre
  double z = -0.0185;            // m, fixed
  double jet_angle_deg = 29.6;   // beta
};

struct RejectContainerPlacement {
  double x = 0.12;               // m, pivot P0
  double z = -0.02;              // m, fixed
  double opening_angle_deg = 60.4;  // alpha
  double opening_length = 0.0586;   // m, l_c (seed)
  double depth = 0.10;              // m, walls behind the opening
};

struct AcceptContainerPlacement {
  double z = -0.15;              // m, height of the opening (fixed)
  double opening_width = 0.06;   // m
  double depth = 0.10;           // m
};

// A convex quadrilateral, counterclockwise or clockwise.
using Quad = std::array<Eigen::Vector2d, 4>;

struct OpeningLine {
  Eigen::Vector2d p0;        // pivot, start of the opening
  Eigen::Vector2d along;     // unit vector from P0 to P1
  Eigen::Vector2d inward;    // unit normal pointing into the container
  double length;
};

OpeningLine RejectOpening(const RejectContainerPlacement& c);
Quad RejectContainerQuad(const RejectContainerPlacement& c);
// Accept container whose opening is centred at x = centre_x.
Quad AcceptContainerQuad(const AcceptContainerPlacement& c, double centre_x);

// Distance from p to the quad's boundary; negative when p is inside.
double SignedDistanceToQuad(const Eigen::Vector2d& p, const Quad& q);
// Smallest distance between two quads (0 when they touch or overlap).
double QuadGap(const Quad& a, const Quad& b);

}  // namespace sorter::engine
