#pragma once
// Paper eq. 4: min-max normalisation to [0, 1] by declared bounds, clipped so
// that an out-of-range raw value (a far goal on a big map) stays in [0, 1].
// Callers count such values first (qplan/clipped_readings.hpp), so that the
// clipping is warned about and reported, never silent.
#include <Eigen/Core>

#include "qplan/types.hpp"

namespace qplan {

inline void normalizeInto(const Eigen::Ref<const Eigen::VectorXd>& raw, const BoxSpace& bounds,
                          Eigen::Ref<Eigen::VectorXd> out) {
  out =
      ((raw - bounds.low).array() / (bounds.high - bounds.low).array()).cwiseMax(0.0).cwiseMin(1.0);
}

}  // namespace qplan
