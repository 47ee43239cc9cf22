// Can a given MLP on the paper's 5-value state represent a good policy at all?
// Supervised imitation (no RL): label every reachable pose of N empty-map
// tasks with its motion-model-optimal actions (reverse Dijkstra, Euclidean
// step lengths), train the network by cross-entropy, then roll the greedy
// network out on test tasks with deadlock detection. If imitation succeeds
// where Double BP Q does not, the network is not what limits the RL result.
//
// Usage: qplan_probe_capacity [hidden=13] [activation=relu] [tasks=40] [iterations=200000]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "qplan/grid/grid_world.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/grid/shortest_path.hpp"
#include "qplan/nn/mlp.hpp"
#include "qplan/nn/optimizer.hpp"
#include "qplan/normalize.hpp"
#include "sector_sensor.hpp"
#include "task_generator.hpp"

using namespace qplan;
using namespace qplan::plugins;
using namespace qplan::nn;
using namespace qplan::grid;

namespace {

std::vector<double> costToGo(const GridMap& map, GridCell goal) {
  return costToGoal(map, goal, CornerCutting::Allow);
}

}  // namespace

int main(int argc, char** argv) {
  const int hidden = argc > 1 ? std::atoi(argv[1]) : 13;
  const Activation activation = parseActivation(argc > 2 ? argv[2] : "relu");
  const int tasks = argc > 3 ? std::atoi(argv[3]) : 40;
  const long iterations = argc > 4 ? std::atol(argv[4]) : 200000;

  SectorSensor sensor;
  Params sensor_params;
  sensor.configure(sensor_params);
  const BoxSpace bounds = sensor.spec().features;
  const TaskGeneratorConfig task_config;
  TaskGenerator generator{task_config};
  Eigen::VectorXd raw(5), obs(5);

  std::vector<Eigen::VectorXd> inputs;
  std::vector<Eigen::Vector3d> labels;  // uniform over the optimal actions
  for (int t = 0; t < tasks; ++t) {
    const GridTask task = generator.generate(1000 + t);
    const GridWorld world(task.map);
    const auto cost = costToGo(task.map, task.goal);
    const int w = task.map.width();
    for (int y = 0; y < task.map.height(); ++y)
      for (int x = 0; x < w; ++x)
        for (int h = 0; h < kHeadings; ++h) {
          const GridPose pose{x, y, h};
          if (pose.cell() == task.goal || cost[(y * w + x) * kHeadings + h] > 1e17) continue;
          Eigen::Vector3d q;
          for (int a = 0; a < kActions; ++a) {
            const GridPose n = kinematicStep(pose, a);
            q(a) = stepCollides(task.map, pose, a, CornerCutting::Allow)
                       ? 1e18
                       : stepLength(n.heading) + cost[(n.y * w + n.x) * kHeadings + n.heading];
          }
          Eigen::Vector3d label = (q.array() <= q.minCoeff() + 1e-9).cast<double>();
          sensor.measure(world, toWorld(task.map, pose), task.map.cellCentre(task.goal), raw);
          normalizeInto(raw, bounds, obs);
          inputs.push_back(obs);
          labels.push_back(label / label.sum());
        }
  }

  Mlp net({5, hidden, 3}, activation);
  Rng rng(1);
  net.initialize(rng);
  OptimizerConfig config;
  config.learning_rate = 0.003;
  Optimizer optimizer(config, static_cast<Eigen::Index>(net.parameterCount()));
  const int batch = 256;
  Eigen::MatrixXd x(5, batch), grad_out(3, batch);
  Mlp::Workspace ws;
  net.reserve(ws, batch);
  Eigen::VectorXd grad(net.parameterCount());
  std::vector<std::size_t> picked(batch);
  for (long it = 0; it < iterations; ++it) {
    if (it == iterations * 3 / 4) {
      config.learning_rate = 0.0003;
      optimizer = Optimizer(config, static_cast<Eigen::Index>(net.parameterCount()));
    }
    for (int k = 0; k < batch; ++k) {
      picked[k] = rng.uniformIndex(inputs.size());
      x.col(k) = inputs[picked[k]];
    }
    net.forward(x, batch, ws);
    const auto out = net.output(ws, batch);
    for (int k = 0; k < batch; ++k) {
      Eigen::Vector3d z = out.col(k);
      z.array() -= z.maxCoeff();
      Eigen::Vector3d p = z.array().exp();
      p /= p.sum();
      grad_out.col(k) = (p - labels[picked[k]]) / batch;
    }
    net.backward(x, grad_out, batch, ws, grad);
    optimizer.step(net.parameters(), grad);
  }

  int successes = 0, deadlocks = 0, collisions = 0;
  const int tests = 500;
  double ratio_sum = 0;
  Mlp::Workspace one;
  net.reserve(one, 1);
  for (int t = 0; t < tests; ++t) {
    const GridTask task = generator.generate(900000 + t);
    const GridWorld world(task.map);
    const auto cost = costToGo(task.map, task.goal);
    const int w = task.map.width();
    std::vector<char> seen(cost.size(), 0);
    GridPose pose = task.start;
    const double optimal = cost[(pose.y * w + pose.x) * kHeadings + pose.heading];
    double length = 0;
    for (;;) {
      char& visited = seen[(pose.y * w + pose.x) * kHeadings + pose.heading];
      if (visited) {
        ++deadlocks;
        break;
      }
      visited = 1;
      sensor.measure(world, toWorld(task.map, pose), task.map.cellCentre(task.goal), raw);
      normalizeInto(raw, bounds, obs);
      net.forward(obs, 1, one);
      int a = 0;
      for (int k = 1; k < 3; ++k)
        if (net.output(one, 1)(k, 0) > net.output(one, 1)(a, 0)) a = k;
      if (stepCollides(task.map, pose, a, CornerCutting::Allow)) {
        ++collisions;
        break;
      }
      pose = kinematicStep(pose, a);
      length += stepLength(pose.heading);
      if (pose.cell() == task.goal) {
        ++successes;
        ratio_sum += length / optimal;
        break;
      }
    }
  }
  std::printf(
      "5-%d-3 %s imitation on %zu labelled poses: success %.3f, deadlock %.3f, "
      "collision %.3f, path ratio %.3f (%d test tasks)\n",
      hidden, toString(activation), inputs.size(), successes / double(tests),
      deadlocks / double(tests), collisions / double(tests),
      successes ? ratio_sum / successes : 0.0, tests);
}
