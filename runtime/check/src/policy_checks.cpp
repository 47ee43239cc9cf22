// Policy checks: masks, exploration, greedy determinism, learning, weights
// files, seeds, allocation after warm-up, params. Policies are configured for
// a 5-feature observation space in [0, 1] and 3 actions, or, when they read
// their environment (PolicySpecs::reads_environment), for that environment's
// spaces, as every host configures them; the probes' masks allow only among
// the first 3 actions either way.
#include <cmath>
#include <filesystem>
#include <set>

#include "check_support.hpp"
#include "qplan/environment.hpp"
#include "qplan/policy.hpp"

namespace qplan::check::detail {
namespace {

constexpr int kActionCount = 3;  // actions the probes' masks allow among

/// The spaces of the policies made last (every check makes its policies
/// before probing them, all of one plugin): the observations the probes draw
/// and the size of their masks.
struct ProbeSpaces {
  int observation_dim = 5;
  int actions = kActionCount;
};
ProbeSpaces probe;

/// The context of a policy under test: `environment`'s spaces when given,
/// else 5 features in [0, 1] and 3 actions. Sets `probe`.
PolicyContext policyContext(std::uint64_t seed, const Environment* environment) {
  PolicyContext c;
  if (environment) {
    c.observation_space = environment->observationSpace();
    c.action_space = environment->actionSpace();
  } else {
    c.observation_space.low = Eigen::VectorXd::Zero(5);
    c.observation_space.high = Eigen::VectorXd::Ones(5);
    c.observation_space.names = {"o0", "o1", "o2", "o3", "o4"};
    c.action_space = {kActionCount, {"left", "forward", "right"}};
  }
  c.seed = seed;
  c.environment = environment;
  probe = {c.observation_space.dim(), c.action_space.n};
  return c;
}

PluginPtr<Policy> makePolicy(const PluginUnderTest& p, std::uint64_t seed, Params& params) {
  auto policy = createPlugin<Policy>(loaderOf(p), p.plugin);
  const PolicyContext context = policyContext(seed, environmentFor(p, *policy));
  configurePlugin(displayName(p.plugin), params, [&] { policy->configure(params, context); });
  return policy;
}

/// The mask allowing the actions of `bits` among the first 3 (in an
/// environment with fewer, those it has, and its first when none is left:
/// no probe mask is empty).
ActionMask probeMask(std::uint64_t bits) {
  if (probe.actions < kActionCount) {
    bits &= (1ULL << probe.actions) - 1ULL;
    if (bits == 0) bits = 1;
  }
  return ActionMask::fromBits(probe.actions, bits);
}
PluginPtr<Policy> makePolicy(const PluginUnderTest& p, std::uint64_t seed) {
  Params params = policyParamsOf(p);
  return makePolicy(p, seed, params);
}

/// Every non-empty mask over 3 actions.
std::vector<ActionMask> allMasks() {
  std::vector<ActionMask> masks;
  for (std::uint64_t bits = 1; bits < (1u << kActionCount); ++bits)
    masks.push_back(probeMask(bits));
  return masks;
}

Eigen::VectorXd randomObservation(Rng& rng) {
  Eigen::VectorXd o(probe.observation_dim);
  for (int k = 0; k < probe.observation_dim; ++k) o(k) = rng.uniform01();
  return o;
}

/// A random batch: terminal samples may have an empty next mask (dead ends).
void randomBatch(Rng& rng, int size, bool weighted, Batch& b) {
  b.resize(probe.observation_dim, size);
  for (int i = 0; i < size; ++i) {
    b.observations.col(i) = randomObservation(rng);
    b.next_observations.col(i) = randomObservation(rng);
    b.actions(i) = rng.uniformInt(0, kActionCount - 1);
    b.rewards(i) = rng.bernoulli(0.1) ? 10.0 * (rng.bernoulli(0.5) ? 1 : -1) : rng.normal();
    b.terminated(i) = rng.bernoulli(0.2) ? 1.0 : 0.0;
    const int lo = b.terminated(i) > 0 ? 0 : 1;
    b.next_masks[static_cast<std::size_t>(i)] =
        probeMask(static_cast<std::uint64_t>(rng.uniformInt(lo, 7)));
    b.weights(i) = weighted ? 0.1 + 0.9 * rng.uniform01() : 1.0;
    b.indices[static_cast<std::size_t>(i)] = static_cast<std::size_t>(i);
  }
}

/// Greedy actions on a fixed probe set, for comparing two policies.
std::vector<int> greedyProbe(Policy& policy) {
  Rng obs_rng(777);
  Rng unused(0);
  std::vector<int> actions;
  for (int i = 0; i < 100; ++i) {
    const Eigen::VectorXd o = randomObservation(obs_rng);
    for (const auto& m : allMasks()) actions.push_back(policy.act(o, m, ActMode::Greedy, unused));
  }
  return actions;
}

bool weighted(const Learner& learner) {
  return learner.learnerSpecs().uses_importance_weights;
}

/// `calls` learning calls on random batches; nothing for a policy that does
/// not learn.
void learnSome(Policy& policy, int calls, std::uint64_t seed, int batch_size = 32) {
  Learner* learner = learnerOf(policy);
  if (!learner) return;
  Rng rng(seed);
  Batch batch;
  Eigen::VectorXd td(batch_size);
  for (int i = 0; i < calls; ++i) {
    randomBatch(rng, batch_size, weighted(*learner), batch);
    learner->learn(batch, td);
  }
}

/// The learner's progress values, by name.
std::vector<ProgressValue> progressValuesOf(const Learner& learner) {
  std::vector<ProgressValue> values;
  learner.progress(values);
  return values;
}

/// The `exploitation_rate` a learner reports; NaN when it reports none.
double exploitationRateOf(const Learner& learner) {
  for (const auto& v : progressValuesOf(learner))
    if (v.name == "exploitation_rate") return v.value;
  return std::nan("");
}

void actReturnsOnlyAllowedActionsForEveryMask(Context& ctx, const PluginUnderTest& p) {
  const auto policy = makePolicy(p, 11);
  Rng obs_rng(1);
  Rng act_rng(2);
  for (int phase = 0; phase < 2; ++phase) {
    for (int i = 0; i < 60; ++i) {
      const Eigen::VectorXd o = randomObservation(obs_rng);
      for (const auto& m : allMasks())
        for (ActMode mode : {ActMode::Explore, ActMode::Greedy}) {
          const int a = policy->act(o, m, mode, act_rng);
          QC_ASSERT(m.allowed(a), "action " << a << " for mask bits " << m.word(0) << ", mode "
                                            << (mode == ActMode::Greedy ? "greedy" : "explore")
                                            << (phase ? ", after learning" : ""));
        }
    }
    learnSome(*policy, 200, 3);  // then again, after learning
  }
}

void exploreExploresWhenExploitationIsLow(Context& ctx, const PluginUnderTest& p) {
  const auto policy = makePolicy(p, 11);
  const Learner* learner = learnerOf(*policy);
  if (!learner) QC_SKIP("not a Learner: Explore need not explore");
  const double rate = exploitationRateOf(*learner);
  if (std::isnan(rate)) QC_SKIP("reports no exploitation_rate progress value");
  QC_EXPECT(rate >= 0.0, "exploitation_rate " << rate << " < 0");
  QC_EXPECT(rate <= 1.0, "exploitation_rate " << rate << " > 1");
  if (rate > 0.9) QC_SKIP("starts nearly greedy (exploitation rate " << rate << ")");
  Rng act_rng(5);
  const Eigen::VectorXd o = Eigen::VectorXd::Constant(probe.observation_dim, 0.5);
  std::set<int> chosen;
  for (int i = 0; i < 300; ++i)
    chosen.insert(policy->act(o, probeMask(0b111), ActMode::Explore, act_rng));
  QC_EXPECT(chosen.size() == static_cast<std::size_t>(kActionCount),
            "300 explore calls at exploitation rate " << rate << " chose only " << chosen.size()
                                                      << " of " << kActionCount << " actions");
}

void greedyIsDeterministicAndDrawsNothing(Context& ctx, const PluginUnderTest& p) {
  const auto policy = makePolicy(p, 11);
  learnSome(*policy, 30, 4);
  Rng obs_rng(9);
  Rng rng(123);
  for (int i = 0; i < 50; ++i) {
    const Eigen::VectorXd o = randomObservation(obs_rng);
    for (const auto& m : allMasks()) {
      Rng before = rng;
      const int a = policy->act(o, m, ActMode::Greedy, rng);
      QC_EXPECT(rng.nextU64() == before.nextU64(), "Greedy drew from the rng");
      for (int k = 0; k < 3; ++k)
        QC_ASSERT(policy->act(o, m, ActMode::Greedy, rng) == a,
                  "observation " << i << ", mask bits " << m.word(0)
                                 << ": greedy chose another action when asked again");
    }
  }
}

void learnReturnsFiniteLossAndWritesEveryTdError(Context& ctx, const PluginUnderTest& p) {
  const auto policy = makePolicy(p, 11);
  Learner* learner = learnerOf(*policy);
  if (!learner) QC_SKIP("does not learn");
  const std::vector<ProgressValue> first = progressValuesOf(*learner);
  std::vector<std::string> names;
  for (const auto& v : first) names.push_back(v.name);
  const std::string names_problem = progressNamesProblem(names);
  QC_EXPECT(names_problem.empty(), names_problem << " (the trainer would stop at round 1)");
  Rng rng(21);
  for (int batch_size : {1, 7, 32, 7}) {
    const Context::Trace trace(ctx, "batch size " + std::to_string(batch_size));
    Batch batch;
    randomBatch(rng, batch_size, weighted(*learner), batch);
    Eigen::VectorXd td = Eigen::VectorXd::Constant(batch_size, std::nan(""));
    const LearnResult r = learner->learn(batch, td);
    QC_ASSERT(std::isfinite(r.loss), "loss " << r.loss << " not finite");
    QC_EXPECT(r.loss >= 0.0, "loss " << r.loss << " < 0");
    double weighted = 0.0;
    for (int i = 0; i < batch_size; ++i) {
      QC_ASSERT(std::isfinite(td(i)), "td_errors(" << i << ") = " << td(i) << ", not written");
      weighted += batch.weights(i) * td(i) * td(i);
    }
    // LearnResult: "weighted mean squared TD error of the batch".
    QC_EXPECT(std::abs(r.loss - weighted / batch_size) <= 1e-9 * (1.0 + r.loss),
              "loss " << r.loss << " is not the weighted mean squared TD error "
                      << weighted / batch_size);
    // Progress: finite values under the same names, in the same order.
    const std::vector<ProgressValue> now = progressValuesOf(*learner);
    QC_ASSERT(now.size() == first.size(),
              "progress() gave " << now.size() << " values, then " << first.size());
    for (std::size_t k = 0; k < now.size(); ++k) {
      QC_EXPECT(now[k].name == first[k].name, "progress value " << k << " was '" << first[k].name
                                                                << "', now '" << now[k].name
                                                                << "'");
      QC_EXPECT(std::isfinite(now[k].value),
                "progress value " << now[k].name << " = " << now[k].value << " is not finite");
    }
    const double rate = exploitationRateOf(*learner);
    if (!std::isnan(rate))
      QC_EXPECT(rate >= 0.0 && rate <= 1.0, "exploitation_rate " << rate << " outside [0, 1]");
  }
}

void learningChangesTheParameters(Context& ctx, const PluginUnderTest& p) {
  const auto policy = makePolicy(p, 11);
  if (!learnerOf(*policy)) QC_SKIP("does not learn");
  const TempDir dir("qplan_check_policy");
  const std::string before = dir.file("before.w"), after = dir.file("after.w");
  policy->save(before);
  learnSome(*policy, 20, 6);
  policy->save(after);
  QC_EXPECT(readFile(before) != readFile(after),
            "20 learn() calls left the saved weights as they were");
}

void saveLoadRoundTripReproducesGreedyActions(Context& ctx, const PluginUnderTest& p) {
  const TempDir dir("qplan_check_policy");
  const auto trained = makePolicy(p, 11);
  if (!trained->specs().needs_weights) QC_SKIP("needs no weights (specs().needs_weights false)");
  learnSome(*trained, 293, 8);  // not a multiple of a target period
  const std::string path = dir.file("weights.w");
  trained->save(path);
  QC_ASSERT(std::filesystem::is_regular_file(path), "save() wrote no file " << path);
  const auto loaded = makePolicy(p, 99);  // other initial parameters
  loaded->load(path);
  QC_EXPECT(greedyProbe(*loaded) == greedyProbe(*trained),
            "the loaded policy acts otherwise than the saved one");
  // Saving the loaded parameters again and loading those gives the same policy.
  const std::string again = dir.file("again.w");
  loaded->save(again);
  const auto third = makePolicy(p, 5);
  third->load(again);
  QC_EXPECT(greedyProbe(*third) == greedyProbe(*trained),
            "save(load(weights)) loaded again acts otherwise than the saved policy");
  // No temporary files left beside the weights.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    (void)entry;
    ++files;
  }
  QC_EXPECT(files == 2, files << " files beside two saved weights files: temporary files left");
}

void loadRejectsMissingCorruptAndMismatchedFiles(Context& ctx, const PluginUnderTest& p) {
  const TempDir dir("qplan_check_policy");
  const auto policy = makePolicy(p, 11);
  if (!policy->specs().needs_weights) QC_SKIP("needs no weights (specs().needs_weights false)");
  const std::string good = dir.file("good.w");
  policy->save(good);
  const std::string bytes = readFile(good);
  QC_ASSERT(bytes.size() > 16u, "the weights file has only " << bytes.size() << " bytes");
  const auto expectError = [&](const std::string& file, const char* what) {
    try {
      policy->load(file);
    } catch (const Error&) {
      return;
    } catch (const std::exception& e) {
      QC_EXPECT(false, "loading a " << what << " file threw something else than a qplan::Error: "
                                    << e.what());
      return;
    }
    QC_EXPECT(false, "loading a " << what << " file did not throw");
  };
  expectError(dir.file("missing.w"), "missing");
  const std::string truncated = dir.file("truncated.w");
  writeFile(truncated, bytes.substr(0, bytes.size() / 2));
  expectError(truncated, "truncated");
  const std::string flipped = dir.file("flipped.w");
  std::string f = bytes;
  f[f.size() - 12] = static_cast<char>(f[f.size() - 12] ^ 0x5A);
  writeFile(flipped, f);
  expectError(flipped, "corrupt (one byte flipped)");
  const std::string garbage = dir.file("garbage.w");
  writeFile(garbage, "not a weights file at all\n");
  expectError(garbage, "garbage");
  // The message names the file.
  try {
    policy->load(truncated);
  } catch (const std::exception& e) {
    QC_EXPECT(contains(e.what(), truncated), "the error does not name the file: " << e.what());
  }
}

void sameSeedGivesBitIdenticalLearning(Context& ctx, const PluginUnderTest& p) {
  const TempDir dir("qplan_check_policy");
  const auto a = makePolicy(p, 1234);
  const auto b = makePolicy(p, 1234);
  Rng batch_rng_a(77), batch_rng_b(77);
  Rng act_rng_a(5), act_rng_b(5);
  Rng obs_rng(6);
  Batch batch_a, batch_b;
  Eigen::VectorXd td_a(16), td_b(16);
  for (int i = 0; i < 60; ++i) {
    const Eigen::VectorXd o = randomObservation(obs_rng);
    for (const auto& m : allMasks()) {
      QC_ASSERT(
          a->act(o, m, ActMode::Explore, act_rng_a) == b->act(o, m, ActMode::Explore, act_rng_b),
          "call " << i << ": explore actions differ");
      QC_ASSERT(
          a->act(o, m, ActMode::Greedy, act_rng_a) == b->act(o, m, ActMode::Greedy, act_rng_b),
          "call " << i << ": greedy actions differ");
    }
    Learner* la = learnerOf(*a);
    Learner* lb = learnerOf(*b);
    if (!la) continue;
    randomBatch(batch_rng_a, 16, weighted(*la), batch_a);
    randomBatch(batch_rng_b, 16, weighted(*lb), batch_b);
    const LearnResult ra = la->learn(batch_a, td_a);
    const LearnResult rb = lb->learn(batch_b, td_b);
    QC_ASSERT(bitEqual(ra.loss, rb.loss), "learn call " << i << ": losses differ");
    QC_ASSERT(bitEqual(td_a, td_b), "learn call " << i << ": TD errors differ");
    const auto pa = progressValuesOf(*la), pb = progressValuesOf(*lb);
    QC_ASSERT(pa.size() == pb.size(), "learn call " << i << ": progress values differ");
    for (std::size_t k = 0; k < pa.size(); ++k)
      QC_ASSERT(bitEqual(pa[k].value, pb[k].value),
                "learn call " << i << ": progress value " << pa[k].name << " differs");
  }
  if (!a->specs().needs_weights) return;
  a->save(dir.file("a.w"));
  b->save(dir.file("b.w"));
  QC_EXPECT(readFile(dir.file("a.w")) == readFile(dir.file("b.w")), "the saved weights differ");
}

void theSeedSelectsTheInitialParameters(Context& ctx, const PluginUnderTest& p) {
  const TempDir dir("qplan_check_policy");
  const auto a = makePolicy(p, 1);
  const auto b = makePolicy(p, 2);
  Learner* la = learnerOf(*a);
  Learner* lb = learnerOf(*b);
  if (!la) QC_SKIP("no learned parameters");
  a->save(dir.file("a.w"));
  b->save(dir.file("b.w"));
  if (la->learnerSpecs().random_initialisation) {
    QC_EXPECT(readFile(dir.file("a.w")) != readFile(dir.file("b.w")),
              "seeds 1 and 2 give the same initial weights, yet random_initialisation is set");
    return;
  }
  // A constant start must really be constant, and the seed must still matter
  // once learning draws from it.
  QC_EXPECT(readFile(dir.file("a.w")) == readFile(dir.file("b.w")),
            "seeds 1 and 2 give other initial weights, yet random_initialisation is false");
  Rng rng(17);
  Batch batch;
  randomBatch(rng, 32, weighted(*la), batch);
  Eigen::VectorXd td(32);
  for (int i = 0; i < 20; ++i) {
    la->learn(batch, td);
    lb->learn(batch, td);
  }
  a->save(dir.file("a.w"));
  b->save(dir.file("b.w"));
  QC_EXPECT(readFile(dir.file("a.w")) != readFile(dir.file("b.w")),
            "seeds 1 and 2 still give the same weights after 20 learn() calls");
}

void learnAndActDoNotAllocateOnceWarmedUp(Context& ctx, const PluginUnderTest& p) {
  const auto policy = makePolicy(p, 11);
  Learner* learner = learnerOf(*policy);
  Rng rng(31);
  Batch batch;
  randomBatch(rng, 32, learner && weighted(*learner), batch);
  Eigen::VectorXd td(32);
  const Eigen::VectorXd o = randomObservation(rng);
  Rng act_rng(1);
  if (learner) learner->learn(batch, td);  // warm-up on this batch size
  policy->act(o, probeMask(0b111), ActMode::Greedy, act_rng);
  std::size_t allocations = 0;
  {
    const AllocationCount counter;
    for (int i = 0; i < 10; ++i) {
      if (learner) learner->learn(batch, td);
      policy->act(o, probeMask(0b111), ActMode::Explore, act_rng);
      policy->act(o, probeMask(5), ActMode::Greedy, act_rng);
    }
    allocations = counter.count();
  }
  QC_EXPECT(allocations == 0u,
            "learn()/act() allocated " << allocations << " times in 10 rounds after warm-up");
}

void rejectsUnknownParams(Context& ctx, const PluginUnderTest& p) {
  const std::string name = displayName(p.plugin);
  expectUnknownKeyRejected(ctx, Params("policy.yaml"), name, [&](Params& params) {
    auto policy = createPlugin<Policy>(loaderOf(p), p.plugin);
    const PolicyContext context = policyContext(1, environmentFor(p, *policy));
    configurePlugin(name, params, [&] { policy->configure(params, context); });
  });
}

void rejectsWronglyTypedParams(Context& ctx, const PluginUnderTest& p) {
  Params effective = policyParamsOf(p);
  makePolicy(p, 1, effective);
  expectWronglyTypedScalarsRejected(ctx, effective,
                                    [&](Params& params) { makePolicy(p, 1, params); });
}

void effectiveConfigReconfiguresIdentically(Context& ctx, const PluginUnderTest& p) {
  const TempDir dir("qplan_check_policy");
  Params effective = policyParamsOf(p);
  const auto a = makePolicy(p, 3, effective);
  Params again = reparsed(effective);
  PluginPtr<Policy> b;
  try {
    b = makePolicy(p, 3, again);
  } catch (const std::exception& e) {
    QC_ASSERT(false, "the effective configuration does not configure again: " << e.what()
                                                                              << "; it is:\n"
                                                                              << toYaml(effective));
  }
  if (!a->specs().needs_weights) {
    QC_EXPECT(greedyProbe(*a) == greedyProbe(*b), "the reconfigured policy acts otherwise");
    return;
  }
  a->save(dir.file("a.w"));
  b->save(dir.file("b.w"));
  QC_EXPECT(readFile(dir.file("a.w")) == readFile(dir.file("b.w")),
            "the reconfigured policy saves other weights");
}

}  // namespace

std::vector<Check> policyChecks() {
  return {
      makeCheck("ActReturnsOnlyAllowedActionsForEveryMask",
                "explore and greedy respect every mask, before and after learning",
                actReturnsOnlyAllowedActionsForEveryMask),
      makeCheck("ExploreExploresWhenExploitationIsLow",
                "explore tries every action while exploitation is low",
                exploreExploresWhenExploitationIsLow),
      makeCheck("GreedyIsDeterministicAndDrawsNothing",
                "greedy repeats itself and draws nothing from the rng",
                greedyIsDeterministicAndDrawsNothing),
      makeCheck("LearnReturnsFiniteLossAndWritesEveryTdError",
                "finite loss = weighted mean squared TD error, every TD error written",
                learnReturnsFiniteLossAndWritesEveryTdError),
      makeCheck("LearningChangesTheParameters", "learn() changes the saved weights",
                learningChangesTheParameters),
      makeCheck("SaveLoadRoundTripReproducesGreedyActions",
                "save/load reproduces greedy actions and leaves no temporary files",
                saveLoadRoundTripReproducesGreedyActions),
      makeCheck("LoadRejectsMissingCorruptAndMismatchedFiles",
                "missing, truncated, corrupt and foreign files are a qplan::Error naming the file",
                loadRejectsMissingCorruptAndMismatchedFiles),
      makeCheck("SameSeedGivesBitIdenticalLearning",
                "same seed and data: bit-identical actions, losses and weights",
                sameSeedGivesBitIdenticalLearning),
      makeCheck("TheSeedSelectsTheInitialParameters",
                "the seed selects the initial parameters (or learning, for a constant start)",
                theSeedSelectsTheInitialParameters),
      makeAllocationCheck("LearnAndActDoNotAllocateOnceWarmedUp",
                          "no heap allocation in learn()/act() after warm-up",
                          learnAndActDoNotAllocateOnceWarmedUp),
      makeCheck("RejectsUnknownParams", "an unknown key is a ConfigError naming key and plugin",
                rejectsUnknownParams),
      makeCheck("RejectsWronglyTypedParams",
                "every number or boolean given a string is a ConfigError naming the key",
                rejectsWronglyTypedParams),
      makeCheck("EffectiveConfigReconfiguresIdentically",
                "the config as used configures identical weights",
                effectiveConfigReconfiguresIdentically),
  };
}

void preflightPolicy(const PluginUnderTest& p) {
  makePolicy(p, 1);
}

void configurePolicyOn(const PluginUnderTest& p, Params& params) {
  if (params.has("environment")) params.erase("environment");
  makePolicy(p, 1, params);
}

}  // namespace qplan::check::detail
