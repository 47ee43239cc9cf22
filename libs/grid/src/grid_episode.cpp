// Key function: defining the destructor here puts GridEpisodeSource's vtable
// and type_info in libqplan_grid only, so dynamic_cast works across dlopen'ed
// plugins built with hidden visibility.
#include "qplan/grid/grid_episode.hpp"

namespace qplan::grid {
GridEpisodeSource::~GridEpisodeSource() = default;
}  // namespace qplan::grid
