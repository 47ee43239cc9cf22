// DoubleQTabular's checkpoint: the complete learning state (docs/reliability.md).
#include "double_q_tabular.hpp"
#include "qplan/errors.hpp"
#include "qplan/state_file.hpp"

namespace qplan::plugins {

namespace {
constexpr const char* kPluginName = "double_q_tabular";
}

void DoubleQTabular::saveCheckpoint(const std::string& path) const {
  StateWriter out(kPluginName);
  out.putString("bins", binsString());
  out.putInt("actions", actions_);
  out.putInt("learn_calls", learn_calls_);
  out.putRng("coin", coin_);
  out.putArray("a", a_.data(), a_.size());
  out.putArray("b", b_.data(), b_.size());
  out.write(path);
}

void DoubleQTabular::loadCheckpoint(const std::string& path) {
  const StateReader in(path, kPluginName);
  if (in.getString("bins") != binsString() || in.getInt("actions") != actions_)
    throw FileFormatError(path + ": checkpoint has bins " + in.getString("bins") + " and " +
                          std::to_string(in.getInt("actions")) + " actions, this policy has " +
                          binsString() + " and " + std::to_string(actions_));
  const std::int64_t calls = in.getInt("learn_calls");
  if (calls < 0) throw FileFormatError(path + ": checkpoint has a negative learn_calls");
  Rng coin;
  in.getRng("coin", coin);
  auto a = in.getArray("a", a_.size());
  auto b = in.getArray("b", b_.size());
  // Everything read and checked: only now change state.
  a_ = std::move(a);
  b_ = std::move(b);
  coin_ = coin;
  learn_calls_ = calls;
}

}  // namespace qplan::plugins
