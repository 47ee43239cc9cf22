// Social force (Helbing & Molnar 1995) in CrowdNav++'s velocity form: a
// relaxation towards the preferred velocity plus exponential repulsion from
// neighbours and walls, integrated over one step. docs/crowd.md, "Motion models".
#include <cmath>

#include "models.hpp"

namespace qplan::crowd::detail {

Vec2 socialForceVelocity(const ModelInput& input, const SocialForceParams& params) {
  const Agent& self = input.agents[static_cast<std::size_t>(input.self)];
  Vec2 change = params.KI * (input.preferred - self.velocity);
  for (int id : input.neighbors) {
    const Agent& other = input.agents[static_cast<std::size_t>(id)];
    const Vec2 away = self.position - other.position;
    const double distance = away.norm();
    // Two agents on the same spot push apart along x, the lower index to +x.
    const Vec2 direction =
        distance > 0.0 ? Vec2(away / distance) : Vec2(input.self < id ? 1.0 : -1.0, 0.0);
    change += params.A * std::exp((self.radius + other.radius - distance) / params.B) * direction;
  }
  for (int id : input.wall_ids) {
    // A wall is a neighbour of radius 0 at its nearest point.
    const WallContact contact =
        wallContact(self.position, input.walls[static_cast<std::size_t>(id)]);
    change += params.A * std::exp((self.radius - contact.distance) / params.B) * contact.normal;
  }
  return clampSpeed(self.velocity + change * input.dt, speedLimit(self));
}

}  // namespace qplan::crowd::detail
