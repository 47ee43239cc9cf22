#pragma once
// Readings outside their declared bounds. Normalisation (qplan/normalize.hpp,
// paper eq. 4) clips such a reading to [0, 1]; an environment that normalises
// counts them here, so that the host can warn once per feature and report the
// counts (docs/reliability.md, "Readings outside their bounds").
// Not thread safe: one instance per environment or observation model.
#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "qplan/types.hpp"

namespace qplan {

/// The first reading of a feature outside its bounds.
struct ClippedReading {
  double value = 0.0;  ///< the raw reading
  double bound = 0.0;  ///< the bound it crossed: low when value < low, else high
  Pose2D pose;         ///< where it was measured (world frame)
};

/// Per feature: how many readings were outside the bounds, and the first.
class ClippedReadings {
 public:
  /// Forgets everything and sizes for `dim` features. Allocates.
  void reset(int dim) {
    counts_.assign(static_cast<std::size_t>(dim), 0);
    first_.assign(static_cast<std::size_t>(dim), ClippedReading{});
    total_ = 0;
  }
  /// Counts every value of `raw` outside [bounds.low, bounds.high] (NaN is
  /// not counted: no bound applies to it), keeping the first of each feature.
  /// Precondition: raw.size() == bounds.dim() == dim(). Never allocates.
  void record(const Eigen::Ref<const Eigen::VectorXd>& raw, const BoxSpace& bounds,
              const Pose2D& pose) noexcept {
    for (Eigen::Index i = 0; i < raw.size(); ++i) {
      const double v = raw(i);
      const bool below = v < bounds.low(i);
      if (!below && !(v > bounds.high(i))) continue;
      const auto k = static_cast<std::size_t>(i);
      if (counts_[k]++ == 0) first_[k] = {v, below ? bounds.low(i) : bounds.high(i), pose};
      ++total_;
    }
  }
  int dim() const { return static_cast<int>(counts_.size()); }
  std::int64_t count(int feature) const { return counts_[static_cast<std::size_t>(feature)]; }
  /// Precondition: count(feature) > 0.
  const ClippedReading& first(int feature) const {
    return first_[static_cast<std::size_t>(feature)];
  }
  /// The sum of count() over the features.
  std::int64_t total() const { return total_; }

 private:
  std::vector<std::int64_t> counts_;
  std::vector<ClippedReading> first_;
  std::int64_t total_ = 0;
};

}  // namespace qplan
