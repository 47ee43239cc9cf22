#pragma once
// Grid episodes as an optional side interface of an Environment. Core's
// Environment knows nothing of grids; an environment whose episodes live on a
// GridMap (grid_env) also derives from GridEpisodeSource, and grid-aware tools
// (episode dumps, `qplan bench`, the conformance suite) find it with
// gridEpisodeOf(env), a dynamic_cast.
//
// Cross-.so contract: GridEpisodeSource's key function (its destructor) is
// defined in libqplan_grid.so, so its vtable and type_info exist once and the
// cast works on plugins dlopen'ed with RTLD_LOCAL and hidden visibility. A
// plugin implementing it must link qplan::grid (shared), never a copy.
#include <vector>

#include "qplan/environment.hpp"
#include "qplan/grid/grid_map.hpp"

namespace qplan::grid {

/// Recorded episode on a grid, for dumps, optimal-path yardsticks and pictures.
/// Cells and poses are lattice coordinates of `map`.
struct GridEpisode {
  GridMap map;
  CornerCutting corner_cutting = CornerCutting::Allow;
  ActionSet action_set = ActionSet::Paper3;  // actions 3, 4 turn in place (qplan/grid/motion.hpp)
  GridPose start;
  GridCell goal;
  std::vector<int> actions;
  std::vector<GridPose> poses;  // start included; poses.size() == actions.size() + 1
  Outcome outcome = Outcome::Running;
};

/// Implemented (besides Environment) by environments whose episodes are on a
/// grid. Same threading rule as the environment: not thread safe.
class GridEpisodeSource {
 public:
  virtual ~GridEpisodeSource();
  /// The current episode, valid after the first reset(). The reference stays
  /// valid (the same object) for the environment's lifetime; its contents
  /// change with every reset() and step().
  virtual const GridEpisode& gridEpisode() const = 0;
};

/// The environment's grid side, or nullptr when it is not grid based.
inline const GridEpisodeSource* gridEpisodeSource(const Environment& env) {
  return dynamic_cast<const GridEpisodeSource*>(&env);
}

/// The current grid episode of `env`, or nullptr when it is not grid based.
inline const GridEpisode* gridEpisodeOf(const Environment& env) {
  const GridEpisodeSource* source = gridEpisodeSource(env);
  return source ? &source->gridEpisode() : nullptr;
}

}  // namespace qplan::grid

namespace qplan {
// The names these had in namespace qplan before plugin ABI 4, kept for one
// release (docs/plugins.md, "Contract": namespaces follow libraries).
using grid::GridEpisode;
using grid::gridEpisodeOf;
using grid::GridEpisodeSource;
using grid::gridEpisodeSource;
}  // namespace qplan
