// DoubleBpQ's checkpoint: the complete learning state (docs/reliability.md).
#include "double_bp_q.hpp"
#include "qplan/errors.hpp"
#include "qplan/state_file.hpp"

namespace qplan::plugins {

namespace {
constexpr const char* kPluginName = "double_bp_q";
}

void DoubleBpQ::saveCheckpoint(const std::string& path) const {
  StateWriter out(kPluginName);
  out.putString("layers", architecture());
  out.putString("activation", toString(eval_.activation()));
  out.putString("dueling", dueling_ ? "true" : "false");
  out.putInt("learn_calls", learn_calls_);
  const auto& e = eval_.parameters();
  const auto& t = target_.parameters();
  out.putArray("eval", e.data(), static_cast<std::size_t>(e.size()));
  out.putArray("target", t.data(), static_cast<std::size_t>(t.size()));
  out.putInt("anchor_size", anchor_.size());
  out.putArray("anchor", anchor_.data(), static_cast<std::size_t>(anchor_.size()));
  optimizer_.saveState(out, "optimizer.");
  out.write(path);
}

void DoubleBpQ::loadCheckpoint(const std::string& path) {
  const StateReader in(path, kPluginName);
  auto expect = [&](const std::string& key, const std::string& want) {
    const std::string got = in.getString(key);
    if (got != want)
      throw FileFormatError(path + ": checkpoint has " + key + "=" + got +
                            ", but this policy has " + key + "=" + want);
  };
  expect("layers", architecture());
  expect("activation", toString(eval_.activation()));
  expect("dueling", dueling_ ? "true" : "false");
  const std::int64_t calls = in.getInt("learn_calls");
  if (calls < 0) throw FileFormatError(path + ": checkpoint has a negative learn_calls");
  const auto count = eval_.parameterCount();
  const auto e = in.getArray("eval", count);
  const auto t = in.getArray("target", count);
  const std::int64_t anchor_size = in.getInt("anchor_size");
  if (anchor_size != 0 && anchor_size != static_cast<std::int64_t>(count))
    throw FileFormatError(path + ": checkpoint anchor has " + std::to_string(anchor_size) +
                          " values, expected 0 or " + std::to_string(count));
  const auto anchor = in.getArray("anchor", static_cast<std::size_t>(anchor_size));
  Optimizer optimizer = optimizer_;
  optimizer.loadState(in, "optimizer.");
  // Everything read and checked: only now change state.
  eval_.parameters() =
      Eigen::Map<const Eigen::VectorXd>(e.data(), static_cast<Eigen::Index>(count));
  target_.parameters() =
      Eigen::Map<const Eigen::VectorXd>(t.data(), static_cast<Eigen::Index>(count));
  anchor_ = Eigen::Map<const Eigen::VectorXd>(anchor.data(), anchor_size);
  optimizer_ = std::move(optimizer);
  learn_calls_ = calls;
}

}  // namespace qplan::plugins
