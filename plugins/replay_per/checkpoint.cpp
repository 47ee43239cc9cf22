// PrioritizedReplay's checkpoint: everything later samples depend on
// (docs/reliability.md).
#include "prioritized_replay.hpp"
#include "qplan/errors.hpp"
#include "qplan/state_file.hpp"

namespace qplan::plugins {

namespace {
constexpr const char* kPluginName = "replay_per";
// 2: the proportional variant stores α ln p per slot ("tree.log_leaves"),
// whence its leaves; format 1 (no "format" key) stored the leaves p^α.
constexpr std::uint64_t kFormat = 2;
}  // namespace

void RankOrder::saveState(StateWriter& out) const {
  const std::size_t n = nodes_.size();
  std::vector<double> priority(n), stamp(n), left(n), right(n), count(n), linked(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Node& node = nodes_[i];
    priority[i] = node.priority;
    stamp[i] = static_cast<double>(node.stamp);
    left[i] = node.left;
    right[i] = node.right;
    count[i] = node.count;
    linked[i] = node.linked ? 1.0 : 0.0;
  }
  out.putUint("rank.root", root_);
  out.putUint("rank.clock", clock_);
  out.putArray("rank.priority", priority.data(), n);
  out.putArray("rank.stamp", stamp.data(), n);
  out.putArray("rank.left", left.data(), n);
  out.putArray("rank.right", right.data(), n);
  out.putArray("rank.count", count.data(), n);
  out.putArray("rank.linked", linked.data(), n);
}

void RankOrder::loadState(const StateReader& in) {
  const std::size_t n = nodes_.size();
  const std::uint64_t root = in.getUint("rank.root");
  const std::uint64_t clock = in.getUint("rank.clock");
  const auto priority = in.getArray("rank.priority", n);
  const auto stamp = in.getArray("rank.stamp", n);
  const auto left = in.getArray("rank.left", n);
  const auto right = in.getArray("rank.right", n);
  const auto count = in.getArray("rank.count", n);
  const auto linked = in.getArray("rank.linked", n);
  auto link_ok = [&](double v) { return v == kNil || (v >= 0 && v < static_cast<double>(n)); };
  if (!(root == kNil || root < n))
    throw FileFormatError(in.path() + ": checkpoint rank order: root out of range");
  std::vector<Node> nodes(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!link_ok(left[i]) || !link_ok(right[i]) || !(count[i] >= 0 && count[i] <= n) ||
        !(stamp[i] >= 0 && stamp[i] <= static_cast<double>(clock)))
      throw FileFormatError(in.path() + ": checkpoint rank order: bad node " + std::to_string(i));
    Node& node = nodes[i];
    node.priority = priority[i];
    node.stamp = static_cast<std::uint64_t>(stamp[i]);
    std::uint64_t mix = (static_cast<std::uint64_t>(i) << 32) ^ node.stamp;
    node.heap = node.stamp == 0 ? 0 : splitmix64(mix);
    node.left = static_cast<std::uint32_t>(left[i]);
    node.right = static_cast<std::uint32_t>(right[i]);
    node.count = static_cast<std::uint32_t>(count[i]);
    node.linked = linked[i] != 0.0;
  }
  nodes_ = std::move(nodes);
  root_ = static_cast<std::uint32_t>(root);
  clock_ = clock;
}

void PrioritizedReplay::saveCheckpoint(const std::string& path) const {
  StateWriter out(kPluginName);
  out.putUint("format", kFormat);
  out.putString("variant", variant_ == Variant::Rank ? "rank" : "proportional");
  out.putDouble("max_priority", max_priority_);
  out.putDouble("beta", beta_);
  ring_.saveState(out);
  if (variant_ == Variant::Proportional) {
    out.putArray("tree.log_leaves", log_leaf_.data(), ring_.size());
  } else {
    order_.saveState(out);
    out.putArray("rank.mass", rank_mass_.data(), rank_mass_.size());
  }
  out.write(path);
}

void PrioritizedReplay::loadCheckpoint(const std::string& path) {
  const StateReader in(path, kPluginName);
  std::uint64_t format = 1;
  try {
    format = in.getUint("format");
  } catch (const FileFormatError&) {
    // A format 1 file has no "format" key.
  }
  if (format != kFormat)
    throw FileFormatError(path + ": checkpoint of replay_per format " + std::to_string(format) +
                          ", this build reads format " + std::to_string(kFormat) +
                          " only (the sum tree changed); start the run afresh");
  const std::string variant = in.getString("variant");
  if (variant != (variant_ == Variant::Rank ? "rank" : "proportional"))
    throw FileFormatError(path + ": checkpoint of variant " + variant +
                          ", this buffer is configured with the other variant");
  const double max_priority = in.getDouble("max_priority");
  const double beta = in.getDouble("beta");
  if (!std::isfinite(max_priority) || !(max_priority > 0) || !(beta >= 0 && beta <= 1))
    throw FileFormatError(path + ": checkpoint has a bad max_priority or beta");
  replay::TransitionRing ring = ring_;
  ring.loadState(in);
  if (variant_ == Variant::Proportional) {
    auto log_leaves = in.getArray("tree.log_leaves", ring.size());
    std::vector<std::size_t> slots(log_leaves.size());
    std::vector<double> leaves(log_leaves.size());
    for (std::size_t i = 0; i < leaves.size(); ++i) {
      leaves[i] = std::exp(log_leaves[i]);  // as add() and updatePriorities() compute it
      if (!std::isfinite(log_leaves[i]) || !std::isfinite(leaves[i]))
        throw FileFormatError(path + ": checkpoint log priority " + std::to_string(i) +
                              " (tree.log_leaves) is not finite, or its exp overflows");
      slots[i] = i;
    }
    log_leaves.resize(ring.capacity(), 0.0);
    // The tree is a function of its leaves (sum_tree.hpp), so it equals the
    // saved one.
    SumTree<double> tree(ring.capacity());
    tree.setBatch(slots.data(), leaves.data(), leaves.size());
    tree_ = std::move(tree);
    log_leaf_ = std::move(log_leaves);
  } else {
    RankOrder order = order_;
    order.loadState(in);
    auto mass = in.getArray("rank.mass", rank_mass_.size());
    order_ = std::move(order);
    rank_mass_ = std::move(mass);
  }
  ring_ = std::move(ring);
  setMaxPriority(max_priority);
  beta_ = beta;
}

}  // namespace qplan::plugins
