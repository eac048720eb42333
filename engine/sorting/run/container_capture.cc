#include "engine/sorting/run/container_capture.h"

#include <algorithm>
#include <cmath>

namespace sorter::engine::sorting {

ContainerCapture::ContainerCapture(const ContainerCaptureConfig& config)
    : config_(config), opening_(RejectOpening(config.reject)), reject_quad_(RejectContainerQuad(config.reject)) {}

const char* ContainerModelName(ContainerModel model) {
  switch (model) {
    case ContainerModel::kCapturePlanes: return "capture_planes";
    case ContainerModel::kWalled: return "walled";
  }
  return "unknown";
}

Capture ContainerCapture::Classify(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  return config_.model == ContainerModel::kWalled ? ClassifyWalled(from, to) : ClassifyCapturePlanes(from, to);
}

Capture ContainerCapture::ClassifyWalled(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  if (to.y() < config_.y_min || to.y() > config_.y_max) return Capture::kNone;
  const Eigen::Vector2d a(from.x(), from.z()), b(to.x(), to.z());
  // Reject: inward through the plane half a box behind the opening.
  const double plane = 0.5 * config_.reject.depth;
  const double da = (a - opening_.p0).dot(opening_.inward) - plane;
  const double db = (b - opening_.p0).dot(opening_.inward) - plane;
  if (da <= 0.0 && db > 0.0) {
    const Eigen::Vector2d hit = a + da / (da - db) * (b - a);
    const double along = (hit - opening_.p0).dot(opening_.along);
    if (along >= 0.0 && along <= opening_.length) return Capture::kReject;
  }
  // Accept: down through the plane half a box below the opening.
  const double z_cap = config_.accept.z - 0.5 * config_.accept.depth;
  if (a.y() > z_cap && b.y() <= z_cap) {
    const double x = a.x() + (a.y() - z_cap) / (a.y() - b.y()) * (b.x() - a.x());
    if (std::abs(x - config_.accept_x) <= 0.5 * config_.accept.opening_width) return Capture::kAccept;
  }
  return Capture::kNone;
}

Capture ContainerCapture::ClassifyCapturePlanes(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  const bool across = to.y() >= config_.y_min && to.y() <= config_.y_max;
  const Eigen::Vector2d a(from.x(), from.z()), b(to.x(), to.z());
  // Reject opening: signed distances along the inward normal change sign from <= 0 to > 0.
  const double da = (a - opening_.p0).dot(opening_.inward);
  const double db = (b - opening_.p0).dot(opening_.inward);
  if (da <= 0.0 && db > 0.0) {
    const double f = da / (da - db);
    const Eigen::Vector2d hit = a + f * (b - a);
    const double along = (hit - opening_.p0).dot(opening_.along);
    if (along >= 0.0 && along <= opening_.length && across) return Capture::kReject;
  }
  // Inside the reject box without having come through the opening: it hit a wall.
  if (across && SignedDistanceToQuad(b, reject_quad_) < 0.0 && SignedDistanceToQuad(a, reject_quad_) >= 0.0) {
    return Capture::kRejectWall;
  }
  // Accept opening: downward through z = z_acc inside the opening's x range.
  const double z_acc = config_.accept.z;
  if (a.y() > z_acc && b.y() <= z_acc) {
    const double f = (a.y() - z_acc) / (a.y() - b.y());
    const double x = a.x() + f * (b.x() - a.x());
    if (std::abs(x - config_.accept_x) <= 0.5 * config_.accept.opening_width && across) return Capture::kAccept;
  }
  return Capture::kNone;
}

double ContainerCapture::lowest_z() const {
  double z = config_.model == ContainerModel::kWalled ? config_.accept.z - config_.accept.depth : config_.accept.z;
  for (const Eigen::Vector2d& p : reject_quad_) z = std::min(z, p.y());
  return z;
}

double ContainerCapture::furthest_x() const {
  double x = config_.accept_x + 0.5 * config_.accept.opening_width;
  for (const Eigen::Vector2d& p : reject_quad_) x = std::max(x, p.x());
  return x;
}

bool FateOfCapture(Capture capture, Fate* fate) {
  switch (capture) {
    case Capture::kReject: *fate = Fate::kRejectContainer; return true;
    case Capture::kAccept: *fate = Fate::kAcceptContainer; return true;
    case Capture::kRejectWall: *fate = Fate::kLost; return true;
    case Capture::kNone: break;
  }
  return false;
}

}  // namespace sorter::engine::sorting
