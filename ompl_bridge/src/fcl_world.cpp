#include "qplan/bridge/fcl_world.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "qplan/errors.hpp"

namespace qplan::bridge {

// ------------------------------------------------------------------ merge --

std::vector<CellRect> mergeOccupiedCells(const GridMap& map) {
  std::vector<CellRect> done;
  std::vector<CellRect> open;  // rectangles whose top row is y - 1, sorted by x0
  std::vector<CellRect> next;
  for (int y = 0; y < map.height(); ++y) {
    next.clear();
    std::size_t j = 0;
    int x = 0;
    while (x < map.width()) {
      if (!map.occupied(x, y)) {
        ++x;
        continue;
      }
      const int x0 = x;
      while (x < map.width() && map.occupied(x, y)) ++x;
      // Open rectangles starting left of this run can match no later run either.
      while (j < open.size() && open[j].x0 < x0) done.push_back(open[j++]);
      if (j < open.size() && open[j].x0 == x0 && open[j].x1 == x) {
        CellRect r = open[j++];
        r.y1 = y + 1;
        next.push_back(r);
      } else {
        next.push_back({x0, y, x, y + 1});
      }
    }
    while (j < open.size()) done.push_back(open[j++]);
    open.swap(next);
  }
  done.insert(done.end(), open.begin(), open.end());
  return done;
}

// ------------------------------------------------------------------ world --

namespace {

bool finite(double v) {
  return std::isfinite(v);
}

bool contains(const Rect& r, const Eigen::Vector2d& p) {
  return p.x() >= r.x0 && p.x() <= r.x1 && p.y() >= r.y0 && p.y() <= r.y1;
}

double pointRectDistance(const Rect& r, const Eigen::Vector2d& p) {
  const double dx = std::max({r.x0 - p.x(), 0.0, p.x() - r.x1});
  const double dy = std::max({r.y0 - p.y(), 0.0, p.y() - r.y1});
  return std::hypot(dx, dy);
}

fcl::Transform3d planarTransform(double x, double y, double yaw) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  if (yaw != 0.0) tf.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  tf.translation() = Eigen::Vector3d(x, y, 0.0);
  return tf;
}

void checkRobot(const RobotShape& robot) {
  switch (robot.kind) {
    case RobotShape::Kind::Point:
      return;
    case RobotShape::Kind::Circle:
      if (!(robot.radius > 0.0) || !finite(robot.radius))
        throw ConfigError("FclWorld: robot radius: a circle robot needs a finite radius > 0, got " +
                          std::to_string(robot.radius));
      return;
    case RobotShape::Kind::Box:
      if (!(robot.length > 0.0) || !(robot.width > 0.0) || !finite(robot.length) ||
          !finite(robot.width))
        throw ConfigError(
            "FclWorld: robot length / width: a box robot needs finite values > 0, "
            "got " +
            std::to_string(robot.length) + " x " + std::to_string(robot.width));
      return;
  }
}

void checkRect(const Rect& r, const char* what) {
  if (!finite(r.x0) || !finite(r.y0) || !finite(r.x1) || !finite(r.y1) || r.x0 > r.x1 ||
      r.y0 > r.y1)
    throw std::invalid_argument(std::string("FclWorld: malformed ") + what +
                                " (needs finite x0 <= x1, y0 <= y1)");
}

}  // namespace

struct FclWorld::Impl {
  RobotShape robot;
  std::vector<Rect> obstacles;
  std::optional<Rect> bounds;
  std::vector<Rect> all;                // obstacles, then boundary boxes; user data indexes it
  std::vector<std::size_t> user_index;  // stable storage the objects' user data points into
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  Rect extent;  // bounding box of `all` (valid when !all.empty())
  // fromGrid: the grid, answering point queries away from cell edges.
  std::shared_ptr<const GridMap> grid;

  void build() {
    all = obstacles;
    if (bounds) {
      const Rect& b = *bounds;
      const double m = std::max(b.x1 - b.x0, b.y1 - b.y0) + 1.0;
      all.push_back({b.x0 - m, b.y0 - m, b.x1 + m, b.y0});  // below
      all.push_back({b.x0 - m, b.y1, b.x1 + m, b.y1 + m});  // above
      all.push_back({b.x0 - m, b.y0, b.x0, b.y1});          // left
      all.push_back({b.x1, b.y0, b.x1 + m, b.y1});          // right
    }
    user_index.resize(all.size());
    std::vector<fcl::CollisionObjectd*> raw;
    raw.reserve(all.size());
    objects.reserve(all.size());
    for (std::size_t i = 0; i < all.size(); ++i) {
      const Rect& r = all[i];
      auto box = std::make_shared<fcl::Boxd>(r.x1 - r.x0, r.y1 - r.y0, kSlabThickness);
      objects.push_back(std::make_unique<fcl::CollisionObjectd>(
          box, planarTransform(0.5 * (r.x0 + r.x1), 0.5 * (r.y0 + r.y1), 0.0)));
      user_index[i] = i;
      objects.back()->setUserData(&user_index[i]);
      raw.push_back(objects.back().get());
    }
    manager.registerObjects(raw);
    manager.setup();
    if (!all.empty()) {
      extent = all.front();
      for (const Rect& r : all) {
        extent.x0 = std::min(extent.x0, r.x0);
        extent.y0 = std::min(extent.y0, r.y0);
        extent.x1 = std::max(extent.x1, r.x1);
        extent.y1 = std::max(extent.y1, r.y1);
      }
    }
  }

  bool outside(const Eigen::Vector2d& p) const { return bounds && !contains(*bounds, p); }

  // The disc swept from a to b (a capsule in the z = 0 plane; FCL's capsule
  // axis is z, turned onto the segment): exact continuous collision for a
  // circle robot's translation. Both ends must be valid poses already.
  std::unique_ptr<fcl::CollisionObjectd> sweptDisc(const Eigen::Vector2d& a,
                                                   const Eigen::Vector2d& b) const {
    const Eigen::Vector2d d = b - a;
    const double length = d.norm();
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.linear() = (Eigen::AngleAxisd(std::atan2(d.y(), d.x()), Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitY()))
                      .toRotationMatrix();
    const Eigen::Vector2d mid = 0.5 * (a + b);
    tf.translation() = Eigen::Vector3d(mid.x(), mid.y(), 0.0);
    return std::make_unique<fcl::CollisionObjectd>(
        std::make_shared<fcl::Capsuled>(robot.radius, length), tf);
  }

  // A fresh query object per call: FCL writes into a geometry when it builds
  // a CollisionObject, so sharing one across threads would race.
  std::unique_ptr<fcl::CollisionObjectd> robotObject(const Pose2D& pose) const {
    std::shared_ptr<fcl::CollisionGeometryd> geometry;
    switch (robot.kind) {
      case RobotShape::Kind::Point:
        geometry = std::make_shared<fcl::Sphered>(0.0);
        break;
      case RobotShape::Kind::Circle:
        geometry = std::make_shared<fcl::Sphered>(robot.radius);
        break;
      case RobotShape::Kind::Box:
        geometry = std::make_shared<fcl::Boxd>(robot.length, robot.width, kSlabThickness);
        break;
    }
    return std::make_unique<fcl::CollisionObjectd>(geometry,
                                                   planarTransform(pose.x, pose.y, pose.yaw));
  }
};

namespace {

// The obstacle of a broadphase pair (the query object carries no user data).
const Rect& obstacleOf(const std::vector<Rect>& all, fcl::CollisionObjectd* o1,
                       fcl::CollisionObjectd* o2) {
  void* data = o1->getUserData() != nullptr ? o1->getUserData() : o2->getUserData();
  return all[*static_cast<const std::size_t*>(data)];
}

struct CollideData {
  const std::vector<Rect>* all;
  bool point;
  Eigen::Vector2d position;
  bool hit = false;
};

bool collideCallback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* cdata) {
  auto* d = static_cast<CollideData*>(cdata);
  if (d->hit) return true;
  if (d->point) {
    d->hit = contains(obstacleOf(*d->all, o1, o2), d->position);
  } else {
    const fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(o1, o2, request, result);
    d->hit = result.isCollision();
  }
  return d->hit;  // true stops the traversal
}

struct DistanceData {
  const std::vector<Rect>* all;
  bool point;
  Eigen::Vector2d position;
  double min = std::numeric_limits<double>::infinity();
};

bool distanceCallback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* cdata,
                      double& dist) {
  auto* d = static_cast<DistanceData*>(cdata);
  double here = 0.0;
  if (d->point) {
    here = pointRectDistance(obstacleOf(*d->all, o1, o2), d->position);
  } else {
    const fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    fcl::distance(o1, o2, request, result);
    here = result.min_distance;
  }
  d->min = std::min(d->min, std::max(here, 0.0));
  dist = d->min;
  return d->min <= 0.0;  // true stops the traversal
}

struct RayData {
  const std::vector<Rect>* all;
  Eigen::Vector2d origin;
  Eigen::Vector2d dir;
  double best;  // nearest hit so far, initialised to the range
};

// Entry parameter of the ray into a closed rectangle, or +inf when it misses.
double raySlab(const Rect& r, const Eigen::Vector2d& o, const Eigen::Vector2d& d) {
  double t_in = 0.0;
  double t_out = std::numeric_limits<double>::infinity();
  const double lo[2] = {r.x0, r.y0};
  const double hi[2] = {r.x1, r.y1};
  for (int i = 0; i < 2; ++i) {
    if (std::fabs(d[i]) < 1e-15) {
      if (o[i] < lo[i] || o[i] > hi[i]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double t1 = (lo[i] - o[i]) / d[i];
    double t2 = (hi[i] - o[i]) / d[i];
    if (t1 > t2) std::swap(t1, t2);
    t_in = std::max(t_in, t1);
    t_out = std::min(t_out, t2);
  }
  return t_in <= t_out ? t_in : std::numeric_limits<double>::infinity();
}

bool rayCallback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* cdata) {
  auto* d = static_cast<RayData*>(cdata);
  d->best = std::min(d->best, raySlab(obstacleOf(*d->all, o1, o2), d->origin, d->dir));
  return false;
}

}  // namespace

FclWorld::FclWorld(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
FclWorld::FclWorld(FclWorld&&) noexcept = default;
FclWorld& FclWorld::operator=(FclWorld&&) noexcept = default;
FclWorld::~FclWorld() = default;

FclWorld FclWorld::fromGrid(const GridMap& map, const RobotShape& robot) {
  checkRobot(robot);
  auto impl = std::make_unique<Impl>();
  impl->robot = robot;
  const double res = map.resolution();
  const Eigen::Vector2d& o = map.origin();
  for (const CellRect& c : mergeOccupiedCells(map))
    impl->obstacles.push_back(
        {o.x() + c.x0 * res, o.y() + c.y0 * res, o.x() + c.x1 * res, o.y() + c.y1 * res});
  impl->bounds = Rect{o.x(), o.y(), o.x() + map.width() * res, o.y() + map.height() * res};
  impl->build();
  impl->grid = std::make_shared<const GridMap>(map);
  return FclWorld(std::move(impl));
}

FclWorld FclWorld::fromBoxes(const std::vector<Rect>& boxes, const RobotShape& robot,
                             const std::optional<Rect>& bounds) {
  checkRobot(robot);
  for (const Rect& r : boxes) checkRect(r, "box");
  if (bounds) checkRect(*bounds, "bounds");
  auto impl = std::make_unique<Impl>();
  impl->robot = robot;
  impl->obstacles = boxes;
  impl->bounds = bounds;
  impl->build();
  return FclWorld(std::move(impl));
}

const std::vector<Rect>& FclWorld::obstacles() const {
  return impl_->obstacles;
}
const std::optional<Rect>& FclWorld::bounds() const {
  return impl_->bounds;
}
const RobotShape& FclWorld::robot() const {
  return impl_->robot;
}

const GridMap* FclWorld::sourceGrid() const {
  return impl_->grid.get();
}

std::optional<CornerCutting> FclWorld::latticeStepRule(double resolution) const {
  const GridMap* map = sourceGrid();
  if (map == nullptr || !(resolution > 0.0) || !finite(resolution)) return std::nullopt;
  const double cell = map->resolution();
  switch (impl_->robot.kind) {
    case RobotShape::Kind::Circle: {
      // The swept disc of an axis step stays 0.05 cells or more inside the
      // start, target and their shared edge; a diagonal one overlaps both
      // side cells by at least 0.05 cells (never a grazing contact).
      const double r = impl_->robot.radius / cell;
      if (r >= 0.05 && r <= 0.45) return CornerCutting::Forbid;
      return std::nullopt;
    }
    case RobotShape::Kind::Point: {
      // With an odd number of segments on a diagonal step (sampleMotion's
      // ceil(length / resolution)), no sample comes near the corner it
      // passes through, so the side cells never matter: Allow. An even count
      // samples the corner itself, which touches the side cells' closed boxes.
      const double segments = std::sqrt(2.0) * cell / resolution;
      const double low = std::ceil(segments * (1.0 - 1e-9)),
                   high = std::ceil(segments * (1.0 + 1e-9));
      if (low == high && low < 1e6 && std::fmod(low, 2.0) == 1.0) return CornerCutting::Allow;
      return std::nullopt;
    }
    case RobotShape::Kind::Box:
      return std::nullopt;
  }
  return std::nullopt;
}

bool FclWorld::pointOccupied(const Eigen::Vector2d& point) const {
  if (const GridMap* map = impl_->grid.get()) {
    // Strictly inside a cell's square, whose edges are computed as fromGrid
    // computes the boxes' (monotone in the index), the point lies in that
    // cell's box and no other, and in no boundary box: the cell decides,
    // exactly as FCL would. On an edge (or NaN), FCL decides.
    const double res = map->resolution();
    const Eigen::Vector2d& o = map->origin();
    const double cx = std::floor((point.x() - o.x()) / res);
    const double cy = std::floor((point.y() - o.y()) / res);
    if (std::fabs(cx) < 1e9 && std::fabs(cy) < 1e9) {
      const int ix = static_cast<int>(cx), iy = static_cast<int>(cy);
      if (point.x() > o.x() + ix * res && point.x() < o.x() + (ix + 1) * res &&
          point.y() > o.y() + iy * res && point.y() < o.y() + (iy + 1) * res)
        return map->occupied(ix, iy);
    }
  }
  if (impl_->outside(point)) return true;
  // The broadphase needs only the query's AABB: a zero-radius sphere's is the
  // point itself; the callback then tests the closed rectangle exactly.
  fcl::CollisionObjectd probe(std::make_shared<fcl::Sphered>(0.0),
                              planarTransform(point.x(), point.y(), 0.0));
  CollideData data{&impl_->all, true, point};
  impl_->manager.collide(&probe, &data, collideCallback);
  return data.hit;
}

bool FclWorld::isValid(const Pose2D& pose) const {
  const Eigen::Vector2d p(pose.x, pose.y);
  if (!finite(pose.x) || !finite(pose.y) || !finite(pose.yaw) || impl_->outside(p)) return false;
  const bool point = impl_->robot.kind == RobotShape::Kind::Point;
  if (point) return !pointOccupied(p);
  const auto query = impl_->robotObject(pose);
  CollideData data{&impl_->all, false, p};
  impl_->manager.collide(query.get(), &data, collideCallback);
  return !data.hit;
}

bool FclWorld::isMotionValid(const Pose2D& a, const Pose2D& b, double resolution) const {
  return sampleMotion(a, b, resolution).first_invalid < 0;
}

Pose2D FclWorld::motionSample(const Pose2D& a, const Pose2D& b, int i, int n) {
  if (i == 0) return a;
  if (i == n) return b;
  const double t = static_cast<double>(i) / n;
  const double dyaw = std::remainder(b.yaw - a.yaw, 2.0 * M_PI);
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.yaw + t * dyaw};
}

FclWorld::MotionSamples FclWorld::sampleMotion(const Pose2D& a, const Pose2D& b,
                                               double resolution) const {
  if (!(resolution > 0.0))
    throw ConfigError("FclWorld::isMotionValid: resolution: expected > 0, got " +
                      std::to_string(resolution));
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  const double span = length > 0.0 ? length : std::fabs(std::remainder(b.yaw - a.yaw, 2.0 * M_PI));
  const double steps = std::ceil(span / resolution);
  MotionSamples m;
  if (!finite(steps)) {
    m.first_invalid = 0;
    return m;
  }
  m.segments = std::max(1, static_cast<int>(std::min(steps, 1e9)));
  const bool disc = impl_->robot.kind == RobotShape::Kind::Circle && length > 0.0;
  for (int i = 0; i <= m.segments; ++i) {
    ++m.checks;
    const Pose2D sample = motionSample(a, b, i, m.segments);
    bool valid = isValid(sample);
    if (valid && disc && i > 0) {
      // Between samples too: the disc swept from the previous sample.
      const Pose2D before = motionSample(a, b, i - 1, m.segments);
      const auto swept = impl_->sweptDisc({before.x, before.y}, {sample.x, sample.y});
      CollideData data{&impl_->all, false, {sample.x, sample.y}};
      impl_->manager.collide(swept.get(), &data, collideCallback);
      valid = !data.hit;
    }
    if (!valid) {
      m.first_invalid = i;
      break;
    }
  }
  return m;
}

double FclWorld::clearance(const Pose2D& pose) const {
  if (!isValid(pose)) return 0.0;
  const Eigen::Vector2d p(pose.x, pose.y);
  const auto query = impl_->robotObject(pose);
  DistanceData data{&impl_->all, impl_->robot.kind == RobotShape::Kind::Point, p};
  impl_->manager.distance(query.get(), &data, distanceCallback);
  return data.min;
}

double FclWorld::rayDistance(const Eigen::Vector2d& origin, double angle, double max_range) const {
  if (!(max_range > 0.0) || !finite(origin.x()) || !finite(origin.y()) || !finite(angle))
    return 0.0;
  if (pointOccupied(origin)) return 0.0;
  if (impl_->all.empty()) return max_range;
  const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
  // An infinite range is cut where the ray surely has left every rectangle.
  const Rect& e = impl_->extent;
  const double far = pointRectDistance(e, origin) + std::hypot(e.x1 - e.x0, e.y1 - e.y0) + 1.0;
  const double range = std::min(max_range, far);
  const Eigen::Vector2d end = origin + range * dir;
  const Eigen::Vector2d centre = 0.5 * (origin + end);
  fcl::CollisionObjectd segment_box(
      std::make_shared<fcl::Boxd>(std::fabs(end.x() - origin.x()), std::fabs(end.y() - origin.y()),
                                  kSlabThickness),
      planarTransform(centre.x(), centre.y(), 0.0));
  RayData data{&impl_->all, origin, dir, range};
  impl_->manager.collide(&segment_box, &data, rayCallback);
  return data.best >= range ? max_range : data.best;
}

}  // namespace qplan::bridge
