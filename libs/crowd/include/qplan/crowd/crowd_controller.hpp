#pragma once
// The base of the classical robot policies (orca_robot, social_force_robot,
// dwa_robot, straight_line): non-learning Policy plugins that plan from a
// crowd world's state (CrowdWorldSource), not from the observation. It holds
// the environment from PolicyContext::environment, refuses any other, and
// has no parameters to save or load. Header-only: each plugin compiles it.
#include <string>
#include <vector>

#include "qplan/crowd/crowd_world.hpp"
#include "qplan/errors.hpp"
#include "qplan/policy.hpp"

namespace qplan::crowd {

class CrowdController : public Policy {
 public:
  PolicySpecs specs() const override {
    PolicySpecs s;
    s.supports_masks = true;
    s.needs_weights = false;
    s.reads_environment = true;
    return s;
  }
  void save(const std::string& path) const override {
    throw PluginError(path + ": " + name() +
                      " is a classical controller with no parameters to save");
  }
  void load(const std::string& path) override {
    throw PluginError(path + ": " + name() +
                      " is a classical controller with no parameters to load");
  }

 protected:
  /// The plugin's name, for messages.
  virtual std::string name() const = 0;
  /// Keeps the crowd world of `context`; throws ConfigError naming `params`
  /// when the context has no environment or one that is not a crowd world.
  void attach(const Params& params, const PolicyContext& context) {
    world_ = &requireCrowdWorld(params, context, name());
  }
  const CrowdWorldSource& world() const { return *world_; }
  /// The allowed action whose velocity is nearest to `velocity`.
  int actionNearest(const Vec2& velocity, const ActionMask& mask) const {
    const int a = nearestAction(world_->robotModel(), world_->robotPose(), world_->actions(), mask,
                                velocity, world_->dt());
    return a >= 0 ? a : mask.nth(0);
  }

 private:
  const CrowdWorldSource* world_ = nullptr;
};

/// A robot that moves as an agent driven by `model` would, seeing the humans
/// and the walls (orca_robot, social_force_robot): the allowed action nearest
/// to the velocity the model chooses for it, with the environment's own
/// model parameters.
///
/// Parameters: `sensing_range` (m, surface to surface, default unlimited):
/// the humans farther than this are not seen. `out_of_range` (what it
/// believes about a human it no longer sees): `forget` (default: ignored
/// until seen again) or `extrapolate` (CrowdNav++'s
/// update_last_human_states: its last seen state moved on at its last seen
/// velocity, for the steps since the last act(); a human never seen this
/// episode is ignored). A new episode is recognised from the world's episode
/// record (updateBelief). Not thread safe.
class ModelRobot : public CrowdController {
 public:
  ModelRobot(MotionModel model, std::string name) : model_(model), name_(std::move(name)) {}
  void configure(Params& params, const PolicyContext& context) override {
    sensing_range_ = params.getDoubleIn("sensing_range", 0.0, 1e9, 1e9);
    extrapolate_ =
        params.getChoice("out_of_range", {"forget", "extrapolate"}, "forget") == "extrapolate";
    attach(params, context);
  }
  int act(const Eigen::Ref<const Eigen::VectorXd>& /*observation*/, const ActionMask& mask,
          ActMode /*mode*/, Rng& /*rng*/) override {
    const Crowd& crowd = world().crowd();
    const int self = world().robotIndex();
    if (!extrapolate_)
      return actionNearest(crowd.velocityFor(self, model_, world().dt(), sensing_range_), mask);
    updateBelief(crowd, self);
    return actionNearest(belief_.velocityFor(self, model_, world().dt()), mask);
  }

 protected:
  std::string name() const override { return name_; }

 private:
  MotionModel model_;
  std::string name_;
  double sensing_range_ = 1e9;
  bool extrapolate_ = false;
  Crowd belief_;  // the agents as the robot believes them; visible = seen this episode

  /// belief_: the robot as it is, each human seen now as it is, each human
  /// seen before moved on by its believed velocity over the steps since the
  /// last call, the rest invisible. A new episode (the record back at its
  /// start, shorter than at the last call, or with another start or goal)
  /// forgets everything.
  void updateBelief(const Crowd& crowd, int self) {
    const std::vector<Agent>& truth = crowd.agents();
    const CrowdEpisode& episode = world().crowdEpisode();
    const std::size_t rows = episode.robot_poses.size();
    const Pose2D& start = episode.robot_poses.front();
    const bool new_episode = rows <= 1 || rows < last_rows_ ||
                             belief_.agents().size() != truth.size() || start.x != start_.x ||
                             start.y != start_.y || start.yaw != start_.yaw ||
                             episode.goal != goal_;
    if (new_episode) {
      belief_ = Crowd(crowd.orcaParams(), crowd.socialForceParams());
      belief_.setWalls(crowd.walls());
      belief_.agents() = truth;
      for (Agent& a : belief_.agents()) a.visible = false;  // nobody seen yet
    }
    const double elapsed =
        new_episode ? 0.0 : static_cast<double>(rows - last_rows_) * world().dt();
    last_rows_ = rows;
    start_ = start;
    goal_ = episode.goal;
    const Agent& robot = truth[static_cast<std::size_t>(self)];
    std::vector<Agent>& belief = belief_.agents();
    for (std::size_t i = 0; i < truth.size(); ++i) {
      if (static_cast<int>(i) == self) {
        belief[i] = robot;
        continue;
      }
      const Agent& human = truth[i];
      const double gap = (human.position - robot.position).norm() - human.radius - robot.radius;
      if (human.visible && gap <= sensing_range_)
        belief[i] = human;
      else if (belief[i].visible)  // seen before: moved on at its last seen velocity
        belief[i].position += belief[i].velocity * elapsed;
    }
  }
  std::size_t last_rows_ = 0;  // the episode record's rows at the last call
  Pose2D start_;               // and its start and goal
  Vec2 goal_{0.0, 0.0};
};

}  // namespace qplan::crowd
