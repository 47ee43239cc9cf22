#include "qplan/grid/feature_augmenter.hpp"

#include <map>
#include <mutex>
#include <stdexcept>

#include "qplan/errors.hpp"

namespace qplan::grid {

FeatureAugmenter::~FeatureAugmenter() = default;

namespace {

struct Registry {
  std::mutex mutex;
  std::map<std::string, FeatureAugmenterFactory> factories;
};

Registry& registry() {
  static Registry r;  // in libqplan_grid: one per process, shared by plugins and tools
  return r;
}

}  // namespace

void registerFeatureAugmenter(const std::string& name, FeatureAugmenterFactory factory) {
  if (name.empty() || !factory)
    throw std::invalid_argument("registerFeatureAugmenter: a name and a factory are required");
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  if (!r.factories.emplace(name, std::move(factory)).second)
    throw std::invalid_argument("registerFeatureAugmenter: '" + name + "' is already registered");
}

bool unregisterFeatureAugmenter(const std::string& name) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  return r.factories.erase(name) > 0;
}

std::vector<std::string> featureAugmenterNames() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& entry : r.factories) names.push_back(entry.first);
  return names;
}

std::unique_ptr<FeatureAugmenter> makeFeatureAugmenter(const std::string& name,
                                                       Params& environment) {
  FeatureAugmenterFactory factory;
  {
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    const auto it = r.factories.find(name);
    if (it != r.factories.end()) factory = it->second;
  }
  if (!factory) {
    std::string known;
    for (const auto& n : featureAugmenterNames()) known += (known.empty() ? "" : ", ") + n;
    environment.fail("augmenters", "unknown feature augmenter '" + name + "' (registered: " +
                                       (known.empty() ? std::string("none") : known) + ")");
  }
  auto augmenter = factory(environment);
  if (!augmenter)
    environment.fail("augmenters", "feature augmenter '" + name + "' created nothing");
  return augmenter;
}

}  // namespace qplan::grid
