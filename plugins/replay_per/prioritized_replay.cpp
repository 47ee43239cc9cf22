#include "prioritized_replay.hpp"

#include <cmath>
#include <stdexcept>

namespace qplan::plugins {

void PrioritizedReplay::configure(Params& params, int observation_dim) {
  const auto capacity = static_cast<std::size_t>(params.getIntIn("capacity", 1, 100000000, 20000));
  alpha_ = params.getDoubleIn("alpha", 0.0, 10.0, 0.6);
  beta_start_ = params.getDoubleIn("beta_start", 0.0, 1.0, 0.4);
  beta_ = beta_start_;
  epsilon_ = params.getDoubleIn("priority_epsilon", 1e-12, 1e9, 1e-3);
  clip_ = params.getDoubleIn("priority_clip", 0.0, 1e12, 0.0);
  if (params.getChoice("variant", {"proportional"}, "proportional") != "proportional")
    params.fail("variant", "unsupported");
  ring_.reset(capacity, observation_dim);
  tree_.reset(capacity);
  max_priority_ = 1.0;
}

double PrioritizedReplay::priorityOf(double td_error) const {
  double p = std::fabs(td_error) + epsilon_;
  if (clip_ > 0.0) p = std::min(p, clip_);
  return p;
}

void PrioritizedReplay::add(const Transition& t) {
  tree_.set(ring_.add(t), std::pow(max_priority_, alpha_));
}

void PrioritizedReplay::setProgress(double fraction) {
  fraction = std::min(1.0, std::max(0.0, fraction));
  beta_ = beta_start_ + (1.0 - beta_start_) * fraction;
}

void PrioritizedReplay::sample(int batch_size, Rng& rng, Batch& out) {
  if (ring_.size() == 0) throw std::logic_error("replay_per: sample() from an empty buffer");
  out.resize(ring_.observationDim(), batch_size);
  const double total = tree_.total();
  const double p_min = tree_.minimum() / total;
  const double segment = total / batch_size;
  for (int k = 0; k < batch_size; ++k) {
    // Stratified: one draw per equal-mass segment, as in Schaul et al.
    const double mass = std::min((k + rng.uniform01()) * segment, std::nextafter(total, 0.0));
    const std::size_t slot = std::min(tree_.find(mass), ring_.size() - 1);
    ring_.copyTo(slot, k, out);
    out.weights(k) = importanceWeight(tree_.get(slot) / total, p_min, beta_);
  }
}

void PrioritizedReplay::updatePriorities(const std::vector<std::size_t>& indices,
                                         const Eigen::Ref<const Eigen::VectorXd>& td_errors) {
  if (static_cast<Eigen::Index>(indices.size()) != td_errors.size())
    throw std::invalid_argument("replay_per: indices and td_errors differ in size");
  for (std::size_t k = 0; k < indices.size(); ++k) {
    if (indices[k] >= ring_.size()) throw std::out_of_range("replay_per: index out of range");
    const double p = priorityOf(td_errors(static_cast<Eigen::Index>(k)));
    max_priority_ = std::max(max_priority_, p);
    tree_.set(indices[k], std::pow(p, alpha_));
  }
}

}  // namespace qplan::plugins
