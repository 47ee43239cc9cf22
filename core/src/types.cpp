#include "qplan/types.hpp"

namespace qplan {

const char* toString(Outcome outcome) {
  switch (outcome) {
    case Outcome::Running:
      return "running";
    case Outcome::Success:
      return "success";
    case Outcome::Collision:
      return "collision";
    case Outcome::Truncated:
      return "truncated";
    case Outcome::Deadlock:
      return "deadlock";
  }
  return "unknown";
}

void Batch::resize(int obs_dim, int batch_size) {
  if (observations.rows() == obs_dim && size() == batch_size) return;
  observations.resize(obs_dim, batch_size);
  actions.resize(batch_size);
  rewards.resize(batch_size);
  next_observations.resize(obs_dim, batch_size);
  terminated.resize(batch_size);
  next_masks.resize(batch_size);
  weights.setOnes(batch_size);
  indices.resize(batch_size);
}

}  // namespace qplan
