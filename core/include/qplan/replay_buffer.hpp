#pragma once
#include <cstddef>
#include <string>

#include "qplan/params.hpp"
#include "qplan/plugin.hpp"
#include "qplan/rng.hpp"
#include "qplan/types.hpp"

namespace qplan {

struct ReplaySpecs {
  bool prioritised = false;  // update_priorities() changes sampling
  /// saveCheckpoint()/loadCheckpoint() hold the complete state (contents,
  /// ring position, priorities, schedules); see Learner::saveCheckpoint.
  bool resumable = false;
  /// Every stored transition can be drawn: over enough sample() calls each
  /// one is (check-plugin's SampleCoversTheWholeBuffer, run only when set).
  /// Leave it false for a buffer that favours some entries, e.g. the newest.
  bool samples_whole_buffer = false;
};

/// Experience memory. Not thread safe.
class ReplayBuffer : public PluginBase {
 public:
  static constexpr const char* kKind = "replay_buffer";
  ~ReplayBuffer() override;

  /// `observation_dim` sizes the storage once. Throws ConfigError.
  virtual void configure(Params& params, int observation_dim) = 0;
  virtual ReplaySpecs specs() const = 0;
  /// Stores a copy; overwrites the oldest entry once size() == capacity().
  virtual void add(const Transition& transition) = 0;
  /// Fills `out` with `batch_size` samples drawn with `rng`, with indices and
  /// importance weights. Precondition: size() > 0. Does not allocate once
  /// `out` has been sized for this batch size.
  virtual void sample(int batch_size, Rng& rng, Batch& out) = 0;
  /// New |TD errors| for the samples of the last batch (same order as indices).
  virtual void updatePriorities(const std::vector<std::size_t>& indices,
                                const Eigen::Ref<const Eigen::VectorXd>& td_errors) = 0;
  virtual std::size_t size() const = 0;
  virtual std::size_t capacity() const = 0;
  /// Training progress in [0, 1], for schedules such as PER's beta annealing.
  virtual void setProgress(double /*fraction*/) {}

  /// Resumable buffers (specs().resumable): everything that affects later
  /// sample() results (stored transitions, ring position, priorities and
  /// their structures, annealing progress). loadCheckpoint() on a buffer
  /// configured with the same parameters restores it exactly. The defaults
  /// throw PluginError.
  virtual void saveCheckpoint(const std::string& path) const;
  /// Throws FileFormatError naming the file, changing nothing.
  virtual void loadCheckpoint(const std::string& path);
};

}  // namespace qplan
