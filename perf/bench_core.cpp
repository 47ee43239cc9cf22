// Micro-benchmarks of the hot paths. Run: build/release/bin/qplan_perf
//   --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Figures and how they were taken: docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include "double_bp_q.hpp"
#include "ego_patch_sensor.hpp"
#include "grid_env.hpp"
#include "prioritized_replay.hpp"
#include "qplan/grid/grid_world.hpp"
#include "qplan/grid/shortest_path.hpp"
#include "sector_sensor.hpp"
#include "uniform_replay.hpp"

namespace {

using namespace qplan;
using namespace qplan::plugins;

BoxSpace unitBox(int dim) {
  return {Eigen::VectorXd::Zero(dim), Eigen::VectorXd::Ones(dim), {}};
}

Batch randomBatch(int dim, int size, Rng& rng) {
  Batch b;
  b.resize(dim, size);
  for (int i = 0; i < size; ++i) {
    for (int d = 0; d < dim; ++d) {
      b.observations(d, i) = rng.uniform01();
      b.next_observations(d, i) = rng.uniform01();
    }
    b.actions(i) = static_cast<int>(rng.uniformIndex(3));
    b.rewards(i) = rng.uniform01();
    b.terminated(i) = rng.bernoulli(0.1) ? 1.0 : 0.0;
    b.next_masks[static_cast<std::size_t>(i)] = ActionMask::all(3);
  }
  return b;
}

/// Floating-point operations of one learning call, counted analytically:
/// three forward passes (2·in·out per layer and sample), the backward pass
/// (weight gradients 2·in·out, bias gradients out, and for every hidden layer
/// the transposed product 2·in·out plus the slope product), and Adam (13 per
/// parameter: the two moments 7, the update 6). Activations are not counted.
double learnFlops(const std::vector<int>& sizes, int batch) {
  double forward = 0.0, backward = 0.0, parameters = 0.0;
  for (std::size_t l = 0; l + 1 < sizes.size(); ++l) {
    const double in = sizes[l], out = sizes[l + 1];
    forward += 2.0 * in * out;
    backward += 2.0 * in * out + out;
    if (l > 0) backward += 2.0 * in * out + in;
    parameters += (in + 1.0) * out;
  }
  return batch * (3.0 * forward + backward) + 13.0 * parameters;
}

/// One learning call: args = {observation dim, hidden width, hidden layers,
/// dueling, float32}. The label names the kernels' instruction set and the
/// precision.
void BM_DoubleBpQLearn(benchmark::State& state) {
  const int dim = static_cast<int>(state.range(0));
  const bool float32 = state.range(4) != 0;
  Params p;
  std::vector<std::int64_t> hidden(static_cast<std::size_t>(state.range(2)), state.range(1));
  p.set("hidden", hidden);
  p.set("dueling", state.range(3) != 0);
  p.set("activation", "relu");
  p.set("precision", float32 ? "float32" : "float64");
  DoubleBpQ policy;
  policy.configure(p, {unitBox(dim), {3, {}}, 1});
  Rng rng(3);
  const int batch_size = 256;
  const Batch batch = randomBatch(dim, batch_size, rng);
  Eigen::VectorXd td(batch_size);
  std::vector<int> sizes{dim};
  for (auto h : hidden) sizes.push_back(static_cast<int>(h));
  sizes.push_back(state.range(3) != 0 ? 4 : 3);
  for (auto _ : state) benchmark::DoNotOptimize(policy.learn(batch, td).loss);
  state.SetItemsProcessed(state.iterations());
  state.counters["GFLOP/s"] = benchmark::Counter(
      learnFlops(sizes, batch_size) * 1e-9 * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
  state.SetLabel(std::string(denseKernelIsa()) + (float32 ? " float32" : " float64"));
}
BENCHMARK(BM_DoubleBpQLearn)
    ->ArgNames({"dim", "width", "layers", "dueling", "f32"})
    ->Args({5, 13, 1, 0, 0})     // the paper's 5 -> 13 -> 3
    ->Args({5, 13, 1, 0, 1})     // the same in float32
    ->Args({150, 64, 2, 1, 0})   // configs/qplan (ego_patch: 150 inputs), dueling 64-64
    ->Args({150, 64, 2, 1, 1});  // the same in float32

/// args = {float32, relu}: the default network (5 -> 13 -> 3, tanh) or the
/// configs' relu.
void BM_DoubleBpQGreedyAct(benchmark::State& state) {
  const bool float32 = state.range(0) != 0;
  Params p;
  p.set("precision", float32 ? "float32" : "float64");
  if (state.range(1) != 0) p.set("activation", "relu");
  DoubleBpQ policy;
  policy.configure(p, {unitBox(5), {3, {}}, 1});
  Rng rng(1);
  Eigen::VectorXd obs = Eigen::VectorXd::Constant(5, 0.3);
  for (auto _ : state)
    benchmark::DoNotOptimize(policy.act(obs, ActionMask::all(3), ActMode::Greedy, rng));
  state.SetLabel(std::string(denseKernelIsa()) + (float32 ? " float32" : " float64"));
}
BENCHMARK(BM_DoubleBpQGreedyAct)
    ->ArgNames({"f32", "relu"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Args({1, 1});

template <class SensorT>
void measureBench(benchmark::State& state, Params p) {
  SensorT sensor;
  sensor.configure(p);
  GridMap map(21, 21);
  Rng rng(5);
  for (int i = 0; i < 60; ++i) map.setOccupied(rng.uniformInt(0, 20), rng.uniformInt(0, 20), true);
  grid::GridWorld world(map);
  Eigen::VectorXd out(sensor.spec().features.dim());
  int h = 0;
  for (auto _ : state) {
    sensor.measure(world, grid::toWorld(map, {10, 10, h}), {3.5, 17.5}, out);
    h = (h + 1) % 8;
    benchmark::DoNotOptimize(out.data());
  }
}
void BM_Sector3Measure(benchmark::State& state) {
  measureBench<SectorSensor>(state, Params());
}
BENCHMARK(BM_Sector3Measure);
void BM_EgoPatchMeasure(benchmark::State& state) {
  measureBench<EgoPatchSensor>(state, Params());
}
BENCHMARK(BM_EgoPatchMeasure);

void BM_GridEnvStep(benchmark::State& state) {
  GridEnv env;
  Params p, sensor_params;
  auto sensor = std::make_unique<SectorSensor>();
  sensor->configure(sensor_params);
  env.configure(p, adoptInProcess<Sensor>(std::move(sensor)));
  std::uint64_t seed = 0;
  env.reset(seed++, {});
  Rng rng(2);
  for (auto _ : state) {
    const StepResult r = env.step(static_cast<int>(rng.uniformIndex(3)));
    if (r.terminated || r.truncated) env.reset(seed++, {});
  }
}
BENCHMARK(BM_GridEnvStep);

/// A buffer of capacity 20000 filled with 20000 transitions of `dim` random
/// features (random actions and rewards, 10% terminal).
template <class ReplayT>
void fillReplay(ReplayT& replay, int dim, Rng& rng, const char* variant = nullptr) {
  Params p;
  p.set("capacity", 20000);
  if (variant) p.set("variant", variant);
  replay.configure(p, dim);
  Transition t{Eigen::VectorXd::Zero(dim), 0,     0.0,
               Eigen::VectorXd::Zero(dim), false, ActionMask::all(3)};
  for (int i = 0; i < 20000; ++i) {
    for (int d = 0; d < dim; ++d) {
      t.observation(d) = rng.uniform01();
      t.next_observation(d) = rng.uniform01();
    }
    t.action = static_cast<int>(rng.uniformIndex(3));
    t.reward = rng.uniform01();
    t.terminated = rng.bernoulli(0.1);
    replay.add(t);
  }
}

template <class ReplayT>
void replayBench(benchmark::State& state, const char* variant = nullptr) {
  ReplayT replay;
  Rng rng(4);
  fillReplay(replay, 5, rng, variant);
  Batch batch;
  Eigen::VectorXd td(256);
  for (auto _ : state) {
    replay.sample(256, rng, batch);
    for (int i = 0; i < 256; ++i) td(i) = rng.uniform01();
    replay.updatePriorities(batch.indices, td);
  }
}
void BM_UniformSample256(benchmark::State& state) {
  replayBench<UniformReplay>(state);
}
BENCHMARK(BM_UniformSample256);
void BM_PerSampleAndUpdate256(benchmark::State& state) {
  replayBench<PrioritizedReplay>(state);
}
BENCHMARK(BM_PerSampleAndUpdate256);
void BM_PerRankSampleAndUpdate256(benchmark::State& state) {
  replayBench<PrioritizedReplay>(state, "rank");
}
BENCHMARK(BM_PerRankSampleAndUpdate256);

/// One learning step of the paper's setup with PER: sample 256 (proportional,
/// capacity 20000), learn on them (5 -> 13 -> 3), write their |TD| back.
void BM_DoubleBpQLearnWithPer(benchmark::State& state) {
  PrioritizedReplay replay;
  Rng rng(6);
  fillReplay(replay, 5, rng);
  Params p;  // as BM_DoubleBpQLearn's 5 -> 13 -> 3 row
  p.set("hidden", std::vector<std::int64_t>{13});
  p.set("dueling", false);
  p.set("activation", "relu");
  DoubleBpQ policy;
  policy.configure(p, {unitBox(5), {3, {}}, 1});
  Batch batch;
  Eigen::VectorXd td(256);
  for (auto _ : state) {
    replay.sample(256, rng, batch);
    benchmark::DoNotOptimize(policy.learn(batch, td).loss);
    replay.updatePriorities(batch.indices, td);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DoubleBpQLearnWithPer);

void BM_TaskGenerator(benchmark::State& state, const char* kind) {
  TaskGeneratorConfig c;
  c.kind = kind;
  c.obstacle_density = defaultObstacleDensity(kind);
  if (c.kind == "special") c.min_start_goal_distance = 10.0;
  TaskGenerator generator(c);
  std::uint64_t seed = 0;
  for (auto _ : state) benchmark::DoNotOptimize(generator.generate(seed++));
}
BENCHMARK_CAPTURE(BM_TaskGenerator, dense, "dense");
BENCHMARK_CAPTURE(BM_TaskGenerator, special, "special");

void BM_CostToGoal21Dense(benchmark::State& state) {
  TaskGeneratorConfig c;
  c.kind = "dense";
  c.obstacle_density = 0.2;
  const GridTask task = TaskGenerator(c).generate(1);
  for (auto _ : state)
    benchmark::DoNotOptimize(grid::costToGoal(task.map, task.goal, CornerCutting::Allow));
}
BENCHMARK(BM_CostToGoal21Dense);

void BM_MotionModelOptimum21(benchmark::State& state) {
  GridMap map(21, 21);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        grid::motionModelOptimalLength(map, {0, 0, 0}, {20, 13}, CornerCutting::Allow));
}
BENCHMARK(BM_MotionModelOptimum21);

}  // namespace

BENCHMARK_MAIN();
