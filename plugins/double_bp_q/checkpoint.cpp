// DoubleBpQ's checkpoint: the complete learning state (docs/reliability.md).
// Values are stored as double in both precisions (float32 converts exactly, so
// a float32 resume is bit-identical too). A float32 checkpoint carries
// precision=float32; a checkpoint without the key is float64 (the format
// before the option existed, unchanged for float64).
#include "double_bp_q.hpp"
#include "qplan/errors.hpp"
#include "qplan/state_file.hpp"

namespace qplan::plugins {

namespace {
constexpr const char* kPluginName = "double_bp_q";

std::string storedPrecision(const StateReader& in) {
  try {
    return in.getString("precision");
  } catch (const FileFormatError&) {
    return "float64";
  }
}
}  // namespace

void DoubleBpQ::saveCheckpoint(const std::string& path) const {
  StateWriter out(kPluginName);
  out.putString("layers", architecture());
  out.putString("activation", toString(activation()));
  out.putString("dueling", dueling_ ? "true" : "false");
  if (precision() == Precision::Float32) out.putString("precision", "float32");
  out.putInt("learn_calls", learn_calls_);
  visit([&](const auto& nets) {
    const Eigen::VectorXd e = nets.eval.parameters().template cast<double>();
    const Eigen::VectorXd t = nets.target.parameters().template cast<double>();
    const Eigen::VectorXd anchor = nets.anchor.template cast<double>();
    out.putArray("eval", e.data(), static_cast<std::size_t>(e.size()));
    out.putArray("target", t.data(), static_cast<std::size_t>(t.size()));
    out.putInt("anchor_size", anchor.size());
    out.putArray("anchor", anchor.data(), static_cast<std::size_t>(anchor.size()));
    nets.optimizer.saveState(out, "optimizer.");
  });
  out.write(path);
}

void DoubleBpQ::loadCheckpoint(const std::string& path) {
  const StateReader in(path, kPluginName);
  auto expect = [&](const std::string& key, const std::string& got, const std::string& want) {
    if (got != want)
      throw FileFormatError(path + ": checkpoint has " + key + "=" + got +
                            ", but this policy has " + key + "=" + want);
  };
  expect("layers", in.getString("layers"), architecture());
  expect("activation", in.getString("activation"), toString(activation()));
  expect("dueling", in.getString("dueling"), dueling_ ? "true" : "false");
  expect("precision", storedPrecision(in),
         precision() == Precision::Float32 ? "float32" : "float64");
  const std::int64_t calls = in.getInt("learn_calls");
  if (calls < 0) throw FileFormatError(path + ": checkpoint has a negative learn_calls");
  const auto count = parameterCount();
  const auto e = in.getArray("eval", count);
  const auto t = in.getArray("target", count);
  const std::int64_t anchor_size = in.getInt("anchor_size");
  if (anchor_size != 0 && anchor_size != static_cast<std::int64_t>(count))
    throw FileFormatError(path + ": checkpoint anchor has " + std::to_string(anchor_size) +
                          " values, expected 0 or " + std::to_string(count));
  const auto anchor = in.getArray("anchor", static_cast<std::size_t>(anchor_size));
  visit([&](auto& nets) {
    using T = typename std::decay_t<decltype(nets.eval.parameters())>::Scalar;
    auto optimizer = nets.optimizer;
    optimizer.loadState(in, "optimizer.");
    // Everything read and checked: only now change state.
    auto cast = [](const std::vector<double>& v) {
      return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()))
          .template cast<T>()
          .eval();
    };
    nets.eval.parameters() = cast(e);
    nets.target.parameters() = cast(t);
    nets.anchor = cast(anchor);
    nets.optimizer = std::move(optimizer);
  });
  learn_calls_ = calls;
}

}  // namespace qplan::plugins
