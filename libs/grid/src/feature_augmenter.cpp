// Key functions: defining these destructors here puts the vtables and
// type_info of FeatureAugmenter and FeatureAugmenterSource in libqplan_grid
// only, so dynamic_cast works across dlopen'ed plugins built with hidden
// visibility. And the one loader of the augmenters an environment lists.
#include "qplan/grid/feature_augmenter.hpp"

#include <utility>

#include "qplan/errors.hpp"
#include "qplan/grid/observation_model.hpp"
#include "qplan/plugin_loader.hpp"

namespace qplan::grid {

FeatureAugmenter::~FeatureAugmenter() = default;
FeatureAugmenterSource::~FeatureAugmenterSource() = default;

FeatureAugmenters loadFeatureAugmenters(Params& environment, const PluginLoader& loader) {
  FeatureAugmenters out;
  for (Params entry : environment.getMapList("augmenters", "plugin")) {
    const std::string name = pluginNameOf(entry);
    PluginPtr<FeatureAugmenter> augmenter;
    try {
      augmenter = loader.create<FeatureAugmenter>(name);
    } catch (const PluginError& e) {
      throwPluginErrorLike(e, entry.location() + ": " + entry.path() + ".plugin: " + e.what());
    }
    configurePlugin(name, entry, [&] { augmenter->configure(entry); });
    std::shared_ptr<const LibraryHandle> library = augmenter.get_deleter().library();
    out.push_back(
        {name, std::shared_ptr<const FeatureAugmenter>(std::move(augmenter)), std::move(library)});
  }
  return out;
}

}  // namespace qplan::grid
