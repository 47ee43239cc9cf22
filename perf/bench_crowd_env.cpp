// Micro-benchmark of one crowd_env step, the whole of it: the humans' ORCA
// step, the continuous collision tests, the episode record and the
// agent_states observation. CrowdNav++'s circle crossing with N humans
// (randomised radii and speeds, invisible robot); the robot drives action 1
// (the slowest speed at heading 0), and a finished episode is reset (not
// timed). Run: build/release/bin/qplan_perf_crowd_env --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
// 100 humans need a 50 m circle (CrowdNav's placement). Figures:
// docs/benchmarks.md, "One whole crowd_env step". BM_ValueLookaheadGreedyAct
// times one greedy value_lookahead action in CrowdNav's 5-human circle
// crossing with its 81 actions: 81 predicted steps (predictStep) and one
// batched pass of the value network, CrowdNav's 150-100-100 by default (the
// argument: 0 for that, 1 for [64, 64]).
#include <benchmark/benchmark.h>

#include "agent_states.hpp"
#include "crowd_env.hpp"
#include "qplan/config.hpp"
#include "value_lookahead.hpp"

namespace {

using namespace qplan;

void BM_CrowdEnvStep(benchmark::State& state) {
  const int humans = static_cast<int>(state.range(0));
  const double radius = humans <= 20 ? 8.485 : 50.0;
  Params params =
      parseConfig("circle_radius: " + std::to_string(radius) +
                      "\ntime_limit: 49\nrobot: {placement: uniform}\n" +
                      "humans: {count: " + std::to_string(humans) +
                      ", radius_min: 0.3, radius_max: 0.5, speed_min: 0.5, speed_max: 1.5, "
                      "goal_change_on_arrival: true}\norca: {radius_margin: 0.16}\n",
                  "bench");
  auto sensor = std::make_unique<plugins::AgentStatesSensor>();
  Params sensor_params = parseConfig("humans: 20\nrange: 5", "bench");
  sensor->configure(sensor_params);
  plugins::CrowdEnv env;
  env.configure(params, adoptInProcess<Sensor>(std::move(sensor)));
  std::uint64_t seed = 1;
  env.reset(seed, {});
  for (auto _ : state) {
    const StepResult r = env.step(1);
    benchmark::DoNotOptimize(r.observation.data());
    if (r.terminated || r.truncated) {
      state.PauseTiming();
      env.reset(++seed, {});
      state.ResumeTiming();
    }
  }
}

BENCHMARK(BM_CrowdEnvStep)->Arg(20)->Arg(100)->Unit(benchmark::kMicrosecond);

void BM_ValueLookaheadGreedyAct(benchmark::State& state) {
  Params params = parseConfig("humans: {count: 5}", "bench");
  auto sensor = std::make_unique<plugins::AgentStatesSensor>();
  Params sensor_params = parseConfig("humans: 5\nrange: 10", "bench");
  sensor->configure(sensor_params);
  plugins::CrowdEnv env;
  env.configure(params, adoptInProcess<Sensor>(std::move(sensor)));
  plugins::ValueLookahead policy;
  Params policy_params =
      parseConfig(state.range(0) == 0 ? "hidden: [150, 100, 100]" : "hidden: [64, 64]", "bench");
  const PolicyContext context{env.observationSpace(), env.actionSpace(), 1, &env};
  policy.configure(policy_params, context);
  ResetResult start = env.reset(1, {});
  Rng rng(0);
  for (auto _ : state)
    benchmark::DoNotOptimize(policy.act(start.observation, start.mask, ActMode::Greedy, rng));
}

BENCHMARK(BM_ValueLookaheadGreedyAct)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
