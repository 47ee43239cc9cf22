// ORCA (van den Berg, Guy, Lin & Manocha 2011): the half-planes of permitted
// velocities against other agents and against box walls, and the linear
// program that picks the velocity nearest the preferred one within them.
// Derivations and the choices made: docs/crowd.md, "Motion models".
#include <algorithm>
#include <cmath>
#include <limits>

#include "models.hpp"

namespace qplan::crowd::detail {
namespace {

/// Lines whose directions differ by less than this (sine of the angle) are
/// treated as parallel by the linear program.
constexpr double kParallel = 1e-12;
/// Slack of the feasibility tests, against rounding (m/s).
constexpr double kSlack = 1e-12;

Vec2 leftPerp(const Vec2& v) {
  return {-v.y(), v.x()};
}
double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// A tangent from the origin to the disc (centre, radius), |centre| > radius:
/// its unit direction and the distance to the touching point.
struct Tangent {
  Vec2 direction;
  double length;
};

/// side +1: the counter-clockwise tangent, -1: the clockwise one.
Tangent tangent(const Vec2& centre, double radius, double side) {
  const double distance_sq = centre.squaredNorm();
  const double length = std::sqrt(std::max(distance_sq - radius * radius, 0.0));
  return {(centre * length + side * radius * leftPerp(centre)) / distance_sq, length};
}

/// The nearest point to `query` found so far on the boundary of a velocity
/// obstacle (a convex "shadow": a disc or rounded box seen from the origin,
/// plus everything behind it), with the boundary's outward normal there.
class NearestBoundary {
 public:
  explicit NearestBoundary(const Vec2& query) : query_(query) {}
  void offer(const Vec2& point, const Vec2& normal) {
    const double distance_sq = (query_ - point).squaredNorm();
    if (distance_sq < best_sq_) {
      best_sq_ = distance_sq;
      point_ = point;
      normal_ = normal;
    }
  }
  /// A leg: the ray from the tangent's touching point outwards.
  void offerLeg(const Tangent& leg, const Vec2& normal) {
    offer(leg.direction * std::max(leg.length, query_.dot(leg.direction)), normal);
  }
  /// The part of the circle (centre, radius) that faces the origin.
  void offerFacingArc(const Vec2& centre, double radius) {
    const Vec2 out = query_ - centre;
    const double out_norm = out.norm();
    if (!(out_norm > 0.0)) return;  // every arc point equally far: the ends are offered
    const Vec2 normal = out / out_norm;
    if (-centre.dot(normal) > radius) offer(centre + radius * normal, normal);
  }
  const Vec2& query() const { return query_; }
  const Vec2& point() const { return point_; }
  const Vec2& normal() const { return normal_; }

 private:
  Vec2 query_;
  double best_sq_ = std::numeric_limits<double>::infinity();
  Vec2 point_{0.0, 0.0};
  Vec2 normal_{1.0, 0.0};
};

Vec2 nearestOnSegment(const Vec2& point, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double length_sq = ab.squaredNorm();
  if (!(length_sq > 0.0)) return a;
  return a + std::clamp((point - a).dot(ab) / length_sq, 0.0, 1.0) * ab;
}

}  // namespace

VelocityHalfPlane agentHalfPlane(const Agent& self, const Agent& other, double radius_margin,
                                 double time_horizon, double responsibility, double dt,
                                 bool tie_break) {
  const Vec2 offset = other.position - self.position;
  const Vec2 relative = self.velocity - other.velocity;
  const double radius = self.radius + other.radius + 2.0 * radius_margin;
  Vec2 boundary, normal;
  if (offset.squaredNorm() > radius * radius) {
    // Velocity obstacle truncated at time_horizon: the disc (offset, radius)
    // scaled by 1 / time_horizon, and its shadow seen from the origin.
    // Where the arc facing the origin is visible from the relative velocity,
    // its nearest point is the nearest boundary point (inside the disc no
    // leg is nearer, outside it that is the arc's Voronoi region); elsewhere
    // it is on the leg on the relative velocity's side of the centre line.
    const Vec2 centre = offset / time_horizon;
    const double scaled = radius / time_horizon;
    const Vec2 out = relative - centre;
    const double out_norm = out.norm();
    if (out_norm > 0.0 && -centre.dot(out) > scaled * out_norm) {
      normal = out / out_norm;
      boundary = centre + scaled * normal;
    } else {
      const double side = cross(centre, relative) >= 0.0 ? 1.0 : -1.0;
      const Tangent leg = tangent(centre, scaled, side);
      normal = side * leftPerp(leg.direction);
      boundary = leg.direction * std::max(leg.length, relative.dot(leg.direction));
    }
  } else {
    // Already overlapping: leave the disc (offset, radius) / dt, i.e.
    // separate within this step.
    const Vec2 centre = offset / dt;
    const Vec2 out = relative - centre;
    const double out_norm = out.norm();
    if (out_norm > 0.0) {
      normal = out / out_norm;
    } else if (offset.squaredNorm() > 0.0) {
      normal = -offset.normalized();
    } else {
      normal = Vec2(tie_break ? 1.0 : -1.0, 0.0);
    }
    boundary = centre + (radius / dt) * normal;
  }
  return {self.velocity + responsibility * (boundary - relative), normal};
}

VelocityHalfPlane wallHalfPlane(const Agent& self, double radius_margin, const Box& box,
                                double time_horizon, double dt) {
  const double radius = self.radius + radius_margin;
  const WallContact contact = wallContact(self.position, box);
  if (contact.distance <= radius) {
    return {contact.normal * ((radius - contact.distance) / dt), contact.normal};
  }
  // In positions relative to the agent, scaled by time_horizon: the obstacle
  // is the box grown by the radius (a rounded box), the velocity v is the
  // point time_horizon * v, and the velocity obstacle is the rounded box's
  // shadow seen from the origin. Its boundary: two legs, and the part of the
  // rounded box that faces the origin (straight sides and corner arcs).
  const Vec2 lo = box.min - self.position, hi = box.max - self.position;
  const Vec2 corners[4] = {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};  // counter-clockwise
  const Vec2 side_normals[4] = {
      {0.0, -1.0}, {1.0, 0.0}, {0.0, 1.0}, {-1.0, 0.0}};  // side i: i -> i+1
  NearestBoundary nearest(time_horizon * self.velocity);
  Tangent left = tangent(corners[0], radius, 1.0), right = tangent(corners[0], radius, -1.0);
  for (int i = 1; i < 4; ++i) {
    const Tangent l = tangent(corners[i], radius, 1.0), r = tangent(corners[i], radius, -1.0);
    const double turn_left = cross(left.direction, l.direction);
    if (turn_left > 0.0 || (turn_left == 0.0 && l.length < left.length)) left = l;
    const double turn_right = cross(right.direction, r.direction);
    if (turn_right < 0.0 || (turn_right == 0.0 && r.length < right.length)) right = r;
  }
  nearest.offerLeg(left, leftPerp(left.direction));
  nearest.offerLeg(right, -leftPerp(right.direction));
  for (int i = 0; i < 4; ++i) {
    const Vec2& n = side_normals[i];
    if (-corners[i].dot(n) > radius) {  // the side faces the origin
      const Vec2 shift = radius * n;
      nearest.offer(
          nearestOnSegment(nearest.query(), corners[i] + shift, corners[(i + 1) % 4] + shift), n);
    }
    // The corner arc between side i-1 and side i, where it faces the origin.
    const Vec2 out = nearest.query() - corners[i];
    if (out.dot(side_normals[(i + 3) % 4]) >= 0.0 && out.dot(n) >= 0.0) {
      nearest.offerFacingArc(corners[i], radius);
    }
  }
  return {nearest.point() / time_horizon, nearest.normal()};
}

namespace {

/// The best point on lines[index]'s boundary within the disc and the
/// half-planes lines[0, index): nearest `target`, or, when `along` is set,
/// furthest in the direction `target`. False when that set is empty.
bool solveOnLine(const std::vector<VelocityHalfPlane>& lines, std::size_t index, double max_speed,
                 const Vec2& target, bool along, Vec2& result) {
  const VelocityHalfPlane& line = lines[index];
  const Vec2 direction = leftPerp(line.normal);
  const double foot = line.point.dot(direction);
  const double discriminant = foot * foot + max_speed * max_speed - line.point.squaredNorm();
  if (discriminant < 0.0) return false;
  const double root = std::sqrt(discriminant);
  double t_low = -foot - root, t_high = -foot + root;
  for (std::size_t j = 0; j < index; ++j) {
    const double rate = direction.dot(lines[j].normal);
    const double need = (lines[j].point - line.point).dot(lines[j].normal);
    if (std::abs(rate) <= kParallel) {
      if (need > kSlack) return false;
      continue;
    }
    const double t = need / rate;
    if (rate > 0.0) {
      t_low = std::max(t_low, t);
    } else {
      t_high = std::min(t_high, t);
    }
    if (t_low > t_high) return false;
  }
  const double t = along ? (target.dot(direction) > 0.0 ? t_high : t_low)
                         : std::clamp((target - line.point).dot(direction), t_low, t_high);
  result = line.point + t * direction;
  return true;
}

/// The 2-D program, incrementally: returns lines.size() on success, else the
/// index of the first line that could not be met (result then meets the
/// lines before it).
std::size_t solvePlanar(const std::vector<VelocityHalfPlane>& lines, double max_speed,
                        const Vec2& target, bool along, Vec2& result) {
  if (along) {
    result = target * max_speed;
  } else {
    result =
        target.squaredNorm() > max_speed * max_speed ? target.normalized() * max_speed : target;
  }
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if ((result - lines[i].point).dot(lines[i].normal) >= 0.0) continue;
    const Vec2 kept = result;
    if (!solveOnLine(lines, i, max_speed, target, along, result)) {
      result = kept;
      return i;
    }
  }
  return lines.size();
}

/// The 3-D program (v, d): minimise the largest violation d of the lines
/// [hard, end) subject to lines [0, hard) and the disc, incrementally from
/// `begin` (result meets lines [0, begin) on entry). On a line k that the
/// current violation does not cover, the optimum has d = violation of k; the
/// lines j < k then become "j violated no more than k", a 2-D program that
/// maximises the velocity along k's normal.
void solveLeastViolation(const std::vector<VelocityHalfPlane>& lines, std::size_t hard,
                         std::size_t begin, double max_speed, Vec2& result,
                         std::vector<VelocityHalfPlane>& projected) {
  double worst = 0.0;
  for (std::size_t k = begin; k < lines.size(); ++k) {
    const VelocityHalfPlane& line = lines[k];
    if ((line.point - result).dot(line.normal) <= worst + kSlack) continue;
    projected.assign(lines.begin(), lines.begin() + static_cast<std::ptrdiff_t>(hard));
    for (std::size_t j = hard; j < k; ++j) {
      // (p_j - v).n_j <= (p_k - v).n_k  <=>  v.(n_j - n_k) >= p_j.n_j - p_k.n_k
      const Vec2 normal = lines[j].normal - line.normal;
      const double length = normal.norm();
      if (length <= kParallel) continue;  // same direction: j cannot bind before k
      const double offset = lines[j].point.dot(lines[j].normal) - line.point.dot(line.normal);
      projected.push_back({normal * (offset / (length * length)), normal / length});
    }
    Vec2 candidate;
    if (solvePlanar(projected, max_speed, line.normal, true, candidate) == projected.size()) {
      result = candidate;
    }
    worst = (line.point - result).dot(line.normal);
  }
}

}  // namespace

Vec2 solveOrcaProgram(const std::vector<VelocityHalfPlane>& lines, int hard, const Vec2& preferred,
                      double max_speed, std::vector<VelocityHalfPlane>& projected) {
  Vec2 result;
  const std::size_t failed = solvePlanar(lines, max_speed, preferred, false, result);
  if (failed < lines.size()) {
    // Walls infeasible among themselves (an agent wedged between walls):
    // then no line is hard.
    const std::size_t hard_lines =
        failed < static_cast<std::size_t>(hard) ? 0 : static_cast<std::size_t>(hard);
    solveLeastViolation(lines, hard_lines, failed, max_speed, result, projected);
  }
  return clampSpeed(result, max_speed);
}

Vec2 orcaVelocity(const ModelInput& input, const OrcaParams& params,
                  std::vector<VelocityHalfPlane>& lines,
                  std::vector<VelocityHalfPlane>& projected) {
  const Agent& self = input.agents[static_cast<std::size_t>(input.self)];
  lines.clear();
  for (int id : input.wall_ids) {
    lines.push_back(wallHalfPlane(self, params.radius_margin,
                                  input.walls[static_cast<std::size_t>(id)],
                                  params.time_horizon_obstacles, input.dt));
  }
  const int hard = static_cast<int>(lines.size());
  for (int other : input.neighbors) {
    lines.push_back(agentHalfPlane(self, input.agents[static_cast<std::size_t>(other)],
                                   params.radius_margin, params.time_horizon, params.responsibility,
                                   input.dt, input.self < other));
  }
  return solveOrcaProgram(lines, hard, input.preferred, speedLimit(self), projected);
}

}  // namespace qplan::crowd::detail
