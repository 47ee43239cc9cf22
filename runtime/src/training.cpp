#include "qplan/runtime/training.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "qplan/action_choice.hpp"
#include "qplan/config.hpp"
#include "qplan/errors.hpp"
#include "qplan/file_io.hpp"
#include "qplan/rng.hpp"
#include "qplan/runtime/components.hpp"
#include "qplan/runtime/episode_dump.hpp"
#include "qplan/runtime/run_folder.hpp"
#include "training_checkpoint.hpp"
#include "training_metrics.hpp"

namespace qplan::runtime {

namespace fs = std::filesystem;

namespace {

enum SeedStream : std::uint64_t { kPolicyInit = 1, kExploration = 2, kReplaySampling = 3 };

struct TrainingSetup {
  std::uint32_t run_seed = 0;
  std::string env_name, sensor_name, policy_name;  // for error messages
  std::string eval_env_label;                      // for warnings
  TrainingSchedule schedule;
  PluginPtr<Environment> env;       // training tasks
  PluginPtr<Environment> eval_env;  // evaluation-curve and test tasks
  PluginPtr<Policy> policy;
  /// A policy that reads its environment (PolicySpecs::reads_environment)
  /// acts only in the one it was configured with: a second instance, of the
  /// same parameters, acts in eval_env with the learner's weights copied in
  /// before every evaluation. Null for every other policy.
  PluginPtr<Policy> eval_policy;
  Learner* learner = nullptr;      // the policy's learning side
  PluginPtr<ReplayBuffer> replay;  // null for online learners
  std::string init_from;
  LoadedPlugins plugins;  // the training environment's, the policy's and the replay's files
};

/// Checkpoints need resumable plugins. Asked for explicitly, a plugin
/// without the capability is a ConfigError naming it; by default such a run
/// simply does not checkpoint (and records checkpoint_every: 0).
void requireResumable(TrainingSetup& s, const Params& config, Params& schedule_section) {
  if (s.schedule.checkpoint_every == 0) return;
  std::string missing;
  if (!s.learner->learnerSpecs().resumable)
    missing = "policy '" + s.policy_name + "'";
  else if (s.replay && !s.replay->specs().resumable)
    missing = "replay buffer '" + config.child("replay").getString("plugin") + "'";
  if (missing.empty()) return;
  if (s.schedule.checkpoint_every_given)
    schedule_section.fail("checkpoint_every",
                          missing +
                              " does not support checkpoints (its specs are not "
                              "resumable); set training.checkpoint_every: 0");
  s.schedule.checkpoint_every = 0;
  schedule_section.set("checkpoint_every", std::int64_t{0});
  schedule_section.getInt("checkpoint_every", 0);  // marks the recorded value as read
}

/// Builds every component and reads every key; throws on any bad input.
TrainingSetup prepare(Params& config) {
  TrainingSetup s;
  s.run_seed = static_cast<std::uint32_t>(config.getIntIn("seed", 0, 0xFFFFFF, 0));
  Params schedule_section = config.child("training", true);
  s.schedule = readSchedule(schedule_section);
  PluginLoader loader;
  // The training environment may differ from the evaluated one (a wider task
  // distribution, say); evaluation-curve and test tasks always use `environment`.
  Params train_env_section = config.child("environment").clone();
  if (schedule_section.has("environment_overrides"))
    train_env_section.merge(schedule_section.child("environment_overrides"));
  s.env_name = train_env_section.getString("plugin");
  s.sensor_name = train_env_section.child("sensor").getString("plugin");
  s.policy_name = config.child("policy").getString("plugin");
  s.env = makeEnvironment(loader, train_env_section, &s.plugins);
  s.eval_env_label = "evaluation environment '" + config.child("environment").getString("plugin") +
                     "' with sensor '" +
                     config.child("environment").child("sensor").getString("plugin") + "'";
  s.eval_env = makeEnvironment(loader, config.child("environment"));
  s.policy = makePolicy(loader, config.child("policy"), *s.env, deriveSeed(s.run_seed, kPolicyInit),
                        &s.plugins);
  if (s.policy->specs().reads_environment) {
    if (s.env->observationSpace().dim() != s.eval_env->observationSpace().dim() ||
        s.env->actionSpace().n != s.eval_env->actionSpace().n)
      schedule_section.fail(
          "environment_overrides",
          "policy '" + s.policy_name +
              "' reads its environment and is evaluated by a copy configured for the "
              "evaluation environment, which needs the training environment's observation size "
              "and action count (" +
              std::to_string(s.env->observationSpace().dim()) + ", " +
              std::to_string(s.env->actionSpace().n) + "), not " +
              std::to_string(s.eval_env->observationSpace().dim()) + ", " +
              std::to_string(s.eval_env->actionSpace().n));
    s.eval_policy = makePolicy(loader, config.child("policy"), *s.eval_env,
                               deriveSeed(s.run_seed, kPolicyInit));
  }
  s.learner = learnerOf(*s.policy);
  if (!s.learner)
    config.child("policy").fail(
        "plugin", "policy '" + s.policy_name +
                      "' does not learn (it is not a Learner): there is nothing to train; "
                      "evaluate it with `qplan eval`, or choose a policy that learns");
  if (s.learner->learnerSpecs().uses_replay) {
    s.replay =
        makeReplay(loader, config.child("replay"), s.env->observationSpace().dim(), &s.plugins);
  } else if (config.has("replay")) {
    config.fail("replay", "policy '" + config.child("policy").getString("plugin") +
                              "' learns online from the latest transition and uses no replay; "
                              "remove the replay section");
  }
  if (config.has("init_weights"))
    s.init_from = resolveConfigPath(config, config.getString("init_weights"));
  requireResumable(s, config, schedule_section);
  config.rejectUnusedKeys("qplan train");
  return s;
}

/// Consecutive training tasks without a legal first action, before any step
/// was taken, after which the run stops: the masks allow nothing.
constexpr long kMaxBlockedStartsBeforeAnyStep = 1000;

std::string noLegalActionMessage(const Params& config, long tasks) {
  return config.child("environment").location() + ": environment.mask: no legal action at the " +
         "start of " + std::to_string(tasks) +
         " training tasks and not one step taken: the masks allow no action (check "
         "environment.mask and, for table1, its rules_file)";
}

/// Before any output is written: some of the first training tasks must
/// allow an action at their start, or the masks allow nothing. Resets are
/// seeded (Environment::reset), so probing them changes no result.
void requireALegalStart(TrainingSetup& s, const Params& config) {
  for (long episode = 0; episode < kMaxBlockedStartsBeforeAnyStep; ++episode)
    if (!s.env
             ->reset(
                 taskSeed(TaskStream::Training, s.run_seed, static_cast<std::uint32_t>(episode)))
             .mask.none())
      return;
  throw ConfigError(noLegalActionMessage(config, kMaxBlockedStartsBeforeAnyStep));
}

std::string stepText(long round, long episode, long step) {
  return " (round " + std::to_string(round) + ", training episode " + std::to_string(episode) +
         ", step " + std::to_string(step) + ")";
}
std::string sourceText(const TrainingSetup& s) {
  return "environment '" + s.env_name + "' with sensor '" + s.sensor_name + "'";
}

/// Stops the run on a non-finite observation or reward: a sensor or
/// environment emitting NaN/inf would otherwise train on garbage and exit 0.
void requireFinite(const TrainingSetup& s, const Eigen::VectorXd& observation, double reward,
                   bool has_reward, long round, long episode, long step) {
  // Called on every step: the messages are built only when something is wrong.
  if (observation.allFinite() && (!has_reward || std::isfinite(reward))) return;
  const std::string source = sourceText(s);
  for (Eigen::Index i = 0; i < observation.size(); ++i)
    if (!std::isfinite(observation(i))) {
      const auto& names = s.env->observationSpace().names;
      const std::string name = static_cast<std::size_t>(i) < names.size()
                                   ? " '" + names[static_cast<std::size_t>(i)] + "'"
                                   : std::string();
      throw NonFiniteError("training stopped: " + source +
                           " returned a non-finite observation: feature " + std::to_string(i) +
                           name + " = " + formatValue(observation(i)) +
                           stepText(round, episode, step) +
                           "; check the sensor with `qplan check-plugin " + s.sensor_name + "`");
    }
  if (has_reward && !std::isfinite(reward))
    throw NonFiniteError("training stopped: " + source + " returned a non-finite reward " +
                         formatValue(reward) + stepText(round, episode, step) +
                         "; check the reward section, and the sensor's feature roles (what the "
                         "reward reads) with `qplan check-plugin " +
                         s.sensor_name + "`");
}

/// env->step, with a NonFiniteError the environment throws (a reward naming
/// the features it read) placed in the run and pointed at the sensor.
StepResult stepChecked(const TrainingSetup& s, int action, long round, long episode, long step) {
  try {
    return s.env->step(action);
  } catch (const NonFiniteError& e) {
    throw NonFiniteError("training stopped: " + sourceText(s) + ": " + e.what() +
                         stepText(round, episode, step) + "; `qplan check-plugin " + s.sensor_name +
                         "` checks the sensor's goal roles");
  }
}

/// The run proper, into a folder that holds the run's manifest (and, when
/// `resuming`, maybe a checkpoint).
template <class Elapsed>
TrainingResult trainInto(TrainingSetup& setup, const Params& config, const std::string& config_yaml,
                         const std::string& out_dir, const ProgressFn& progress,
                         const TrainingOptions& options, bool resuming, double& wall_before,
                         const Elapsed& elapsed) {
  const auto run_seed = setup.run_seed;
  const TrainingSchedule& schedule = setup.schedule;
  auto& env = setup.env;
  auto& eval_env = setup.eval_env;
  auto& policy = setup.policy;
  auto& replay = setup.replay;
  const int obs_dim = env->observationSpace().dim();
  const bool online = !replay;

  const fs::path out(out_dir);
  const std::string weights_path = (out / "weights.qpw").string();
  const std::string best_path = (out / "best.qpw.partial").string();
  const std::string eval_copy_path = (out / "eval-policy.qpw.partial").string();
  // The best round's weights are a working file: a run that stops on an
  // error (a failed write, a diverged loss) must not leave it behind.
  struct RemoveOnExit {
    std::string path;
    ~RemoveOnExit() {
      std::error_code ignored;
      fs::remove(path, ignored);
    }
  } remove_best{best_path}, remove_eval_copy{eval_copy_path};
  // The policy that acts in eval_env, with the learner's current weights.
  const auto evaluated = [&]() -> Policy& {
    if (!setup.eval_policy) return *setup.policy;
    setup.policy->save(eval_copy_path);
    setup.eval_policy->load(eval_copy_path);
    return *setup.eval_policy;
  };
  writeFileAtomically((out / "config.yaml").string(), config_yaml);

  Rng explore_rng(deriveSeed(run_seed, kExploration));
  Rng replay_rng(deriveSeed(run_seed, kReplaySampling));
  const int batch_size = online ? 1 : schedule.batch_size;
  Batch batch;
  batch.resize(obs_dim, batch_size);
  Eigen::VectorXd td_errors(batch_size);

  TrainingResult result;
  LoopState st;
  Learner& learner = *setup.learner;
  // From here on the run's observations count (not requireALegalStart's probes).
  ClipWatch clips;
  clips.watch(*env, "environment '" + setup.env_name + "' with sensor '" + setup.sensor_name + "'");
  clips.watch(*eval_env, setup.eval_env_label);
  const CheckpointParts parts{&explore_rng, &replay_rng, &learner, replay.get(), best_path};
  if (resuming && readCheckpoint(out, st, parts)) {
    clips.restore(st.clipped);
    wall_before = st.wall_seconds;
    result.rounds = st.rounds;
    result.progress_names = st.progress_names;
    result.best_round = st.best_round;
  } else if (resuming) {
    // Killed before its first checkpoint: the run starts again from scratch.
    fs::remove(best_path);
  }
  long& env_steps = st.env_steps;
  long& round = st.round;
  double& loss_sum = st.loss_sum;
  long& loss_count = st.loss_count;
  double& best_success = st.best_success;
  double& best_ratio = st.best_ratio;
  bool stop = false;
  Transition t;

  long& counted_episodes = st.counted_episodes;  // toward schedule.episodes
  long& episodes_run = st.episodes_run;
  long& blocked_starts =
      st.blocked_starts;  // tasks with no legal action at the start, before any step
  long last_checkpoint_round = round;
  double last_checkpoint_seconds = elapsed();
  for (long episode = st.episode; counted_episodes < schedule.episodes && !stop; ++episode) {
    if (schedule.checkpoint_every > 0 &&
        round >= last_checkpoint_round + schedule.checkpoint_every &&
        elapsed() >= last_checkpoint_seconds + schedule.checkpoint_seconds) {
      // At an episode boundary: nothing of the environment carries over.
      st.episode = episode;
      st.best_round = result.best_round;
      st.rounds = result.rounds;
      st.progress_names = result.progress_names;
      st.wall_seconds = elapsed();
      st.clipped = clips.counts();
      writeCheckpoint(out, st, parts);
      last_checkpoint_round = round;
      last_checkpoint_seconds = elapsed();
    }
    if (schedule.count_roaming_episodes || env_steps >= schedule.roaming_steps) ++counted_episodes;
    ++episodes_run;
    ResetResult start =
        env->reset(taskSeed(TaskStream::Training, run_seed, static_cast<std::uint32_t>(episode)));
    clips.poll();  // the previous episode's and this start's readings
    requireFinite(setup, start.observation, 0.0, false, round + 1, episode, 0);
    if (start.mask.none()) {
      // A task whose start allows no action ends at once. If no task ever
      // allows one, roaming never advances and the loop would never end.
      if (env_steps == 0 && ++blocked_starts >= kMaxBlockedStartsBeforeAnyStep)
        throw ConfigError(noLegalActionMessage(config, blocked_starts));
      continue;
    }
    Eigen::VectorXd obs = std::move(start.observation);
    ActionMask mask = start.mask;
    for (;;) {
      int action;
      if (env_steps < schedule.roaming_steps) {
        action = randomAllowedAction(mask, explore_rng);
      } else {
        action = policy->act(obs, mask, ActMode::Explore, explore_rng);
      }
      StepResult s = stepChecked(setup, action, round + 1, episode, env_steps + 1);
      ++env_steps;
      requireFinite(setup, s.observation, s.reward, true, round + 1, episode, env_steps);
      t.observation = obs;
      t.action = action;
      t.reward = s.reward;
      t.next_observation = s.observation;
      t.terminated = s.terminated;
      t.next_mask = s.mask;
      if (online) {
        batch.observations.col(0) = t.observation;
        batch.actions(0) = t.action;
        batch.rewards(0) = t.reward;
        batch.next_observations.col(0) = t.next_observation;
        batch.terminated(0) = t.terminated ? 1.0 : 0.0;
        batch.next_masks[0] = t.next_mask;
        batch.weights(0) = 1.0;
        batch.indices[0] = 0;
      } else {
        replay->add(t);
      }

      if (env_steps > schedule.roaming_steps && env_steps % schedule.learn_every == 0) {
        if (!online) {
          replay->setProgress(static_cast<double>(counted_episodes) / schedule.episodes);
          replay->sample(schedule.batch_size, replay_rng, batch);
        }
        const LearnResult lr = learner.learn(batch, td_errors);
        ++st.learn_calls;
        if (!std::isfinite(lr.loss) || !td_errors.allFinite())
          throw NonFiniteError(
              "training stopped: policy '" + setup.policy_name + "' returned a non-finite " +
              (std::isfinite(lr.loss) ? "TD error" : "loss " + formatValue(lr.loss)) +
              " at learning call " + std::to_string(st.learn_calls) + " (round " +
              std::to_string(round + 1) +
              "): the run diverged; lower policy.lr or the reward scale (environment.reward)");
        if (!online) replay->updatePriorities(batch.indices, td_errors);
        loss_sum += lr.loss;
        ++loss_count;
        if (st.learn_calls % schedule.learn_calls_per_round == 0) {
          ++round;
          const EvalReport e =
              evaluate(*eval_env, evaluated(), TaskStream::EvaluationCurve, 0,
                       schedule.eval_episodes, nullptr, schedule.keep_best, &clips);
          RoundMetrics m{
              round,
              st.learn_calls,
              env_steps,
              episode,
              progressOf(*setup.learner, setup.policy_name, result.progress_names, round),
              e.success_rate,
              loss_count ? loss_sum / loss_count : 0.0,
              elapsed()};
          result.rounds.push_back(m);
          loss_sum = 0.0;
          loss_count = 0;
          // Best = highest success, then the shortest paths (mean ratio to optimum).
          const bool better = e.success_rate > best_success ||
                              (e.success_rate == best_success && e.path_ratio_mean < best_ratio);
          if (schedule.keep_best && better) {
            best_success = e.success_rate;
            best_ratio = e.path_ratio_mean;
            result.best_round = round;
            policy->save(best_path);
          }
          if (e.success_rate >= schedule.target_success) stop = true;
          if (progress) {
            char field[96];
            std::snprintf(field, sizeof field, "round %ld  episode %ld/%ld", round,
                          counted_episodes, schedule.episodes);
            std::string line = field;
            for (std::size_t k = 0; k < m.progress.size(); ++k) {
              std::snprintf(field, sizeof field, "  %.40s %.3f", result.progress_names[k].c_str(),
                            m.progress[k]);
              line += field;
            }
            std::snprintf(field, sizeof field, "  eval success %.3f  loss %.4g", e.success_rate,
                          m.mean_loss);
            progress(static_cast<double>(counted_episodes) / schedule.episodes, line + field);
          }
        }
      }
      if (s.terminated || s.truncated) break;
      obs = std::move(s.observation);
      mask = s.mask;
    }
  }
  if (env_steps == 0) throw ConfigError(noLegalActionMessage(config, blocked_starts));
  const std::int64_t total_learn_calls = st.learn_calls;
  if (schedule.keep_best && result.best_round > 0) policy->load(best_path);
  result.train_wall_seconds = elapsed();
  policy->save(weights_path);
  result.weights_path = weights_path;
  writeFileAtomically((out / "metrics.csv").string(), metricsCsv(result));

  if (progress) progress(1.0, "testing on " + std::to_string(schedule.test_episodes) + " tasks");
  std::unique_ptr<EpisodeDumpFile> dump;
  if (!options.test_dump_path.empty())
    dump = std::make_unique<EpisodeDumpFile>(options.test_dump_path);
  clips.poll();
  result.test = evaluate(*eval_env, evaluated(), TaskStream::Test, schedule.test_seed,
                         schedule.test_episodes, dump ? &dump->stream() : nullptr, true, &clips);
  if (dump) dump->commit();

  nlohmann::json summary;
  summary["seed"] = run_seed;
  summary["rounds"] = result.rounds.size();
  summary["learn_calls"] = total_learn_calls;
  summary["env_steps"] = env_steps;
  summary["episodes"] = episodes_run;
  summary["eval_episodes"] = schedule.eval_episodes;
  summary["train_wall_seconds"] = result.train_wall_seconds;
  summary["best_round"] = result.best_round;
  summary["final_eval_success"] = result.rounds.empty() ? 0.0 : result.rounds.back().eval_success;
  summary["test"] = nlohmann::json::parse(toJson(result.test));
  summary["test_seed"] = schedule.test_seed;
  summary["weights"] = weights_path;
  summary["plugins"] = nlohmann::json::parse(toJson(setup.plugins, true));
  // Training, evaluation-curve and test observations (the test's alone: test).
  summary["clipped_readings"] = nlohmann::json::parse(toJson(clips.counts()));
  writeFileAtomically((out / "summary.json").string(), summary.dump(2) + "\n");
  // Kept until here: a kill during the final test resumes from the checkpoint.
  fs::remove(best_path);
  removeCheckpoints(out);
  return result;
}

}  // namespace

void validateTrainingConfig(Params config) {
  prepare(config);
}

std::string trainingConfigHash(Params config) {
  prepare(config);
  return hashText(toYaml(config));
}

TrainingSchedule readSchedule(Params& s) {
  TrainingSchedule t;
  t.episodes = s.getIntIn("episodes", 1, 100000000, t.episodes);
  s.declareAlias("start_step", "roaming_steps");  // the paper's names (Table 2)
  s.declareAlias("learn_step", "learn_calls_per_round");
  t.roaming_steps = s.getIntIn("roaming_steps", 0, 1000000000, t.roaming_steps);
  t.count_roaming_episodes = s.getBool("count_roaming_episodes", t.count_roaming_episodes);
  t.batch_size = static_cast<int>(s.getIntIn("batch_size", 1, 65536, t.batch_size));
  t.learn_every = s.getIntIn("learn_every", 1, 1000000, t.learn_every);
  t.learn_calls_per_round =
      s.getIntIn("learn_calls_per_round", 1, 100000000, t.learn_calls_per_round);
  t.eval_episodes = s.getIntIn("eval_episodes", 1, 1000000, t.eval_episodes);
  t.test_episodes = s.getIntIn("test_episodes", 1, 10000000, t.test_episodes);
  t.test_seed = static_cast<std::uint32_t>(s.getIntIn("test_seed", 0, 0xFFFFFF, t.test_seed));
  t.keep_best = s.getBool("keep_best", t.keep_best);
  t.target_success = s.getDoubleIn("stop_at_success", 0.0, 1.1, t.target_success);
  t.checkpoint_every_given = s.has("checkpoint_every");
  t.checkpoint_every = s.getIntIn("checkpoint_every", 0, 100000000, t.checkpoint_every);
  t.checkpoint_seconds = s.getDoubleIn("checkpoint_seconds", 0.0, 1e9, t.checkpoint_seconds);
  return t;
}

TrainingResult train(Params config, const std::string& out_dir, const ProgressFn& progress,
                     const TrainingOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  double wall_before = 0.0;  // training time of the run before a resume
  auto elapsed = [&] {
    return wall_before +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  // ---- everything that can fail on bad input happens before any output.
  TrainingSetup setup = prepare(config);
  // Transfer reads a weights file: a bad one fails here, before any output.
  // A resumed run's checkpoint later replaces the transferred state.
  if (!setup.init_from.empty()) setup.learner->transferFrom(setup.init_from);
  requireALegalStart(setup, config);
  const std::string config_yaml = toYaml(config);
  nlohmann::json fields;
  fields["kind"] = "train";
  fields["command"] = options.command_line;
  fields["config_hash"] = hashText(config_yaml);
  fields["plugins"] = nlohmann::json::parse(toJson(setup.plugins));
  fields["checkpoint_every"] = setup.schedule.checkpoint_every;
  fields["build"]["kernel_instruction_set"] = setup.policy->specs().kernel_instruction_set;
  bool resuming = false;
  if (prepareRunFolder(out_dir, options.folder, trainingOutputs())) {
    const nlohmann::json manifest = readManifest(out_dir);
    requireSameRun(out_dir, manifest, fields);
    if (manifest["state"] == "complete")
      throw ConfigError("--resume " + out_dir +
                        ": the run there is already complete (run.json state complete); "
                        "nothing to resume (use --overwrite to train it again)");
    resuming = true;
  }
  requireCheckpointFolderInside(out_dir);
  fs::create_directories(out_dir);
  RunManifest manifest(out_dir, fields);
  manifest.running();
  try {
    TrainingResult result = trainInto(setup, config, config_yaml, out_dir, progress, options,
                                      resuming, wall_before, elapsed);
    manifest.complete();
    return result;
  } catch (const std::exception& e) {
    manifest.failed(e);
    throw;
  }
}

}  // namespace qplan::runtime
