#include "qplan/runtime/clip_watch.hpp"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace qplan::runtime {

void ClipWatch::watch(const Environment& env, std::string label) {
  if (const ClippedReadings* clipped = env.clippedReadings())
    watch(*clipped, env.observationSpace(), std::move(label));
}

void ClipWatch::watch(const ClippedReadings& clipped, const BoxSpace& space, std::string label) {
  Source s;
  s.clipped = &clipped;
  s.names = space.names;
  s.names.resize(static_cast<std::size_t>(clipped.dim()));
  for (std::size_t i = 0; i < s.names.size(); ++i)
    if (s.names[i].empty()) s.names[i] = "feature " + std::to_string(i);
  s.label = std::move(label);
  s.baseline.resize(s.names.size());
  for (int i = 0; i < clipped.dim(); ++i)
    s.baseline[static_cast<std::size_t>(i)] = clipped.count(i);
  s.warned.assign(s.names.size(), 0);
  s.seen_total = clipped.total();
  sources_.push_back(std::move(s));
}

bool ClipWatch::warned(const std::string& feature) const {
  return std::find(warned_.begin(), warned_.end(), feature) != warned_.end();
}

void ClipWatch::poll() {
  for (Source& s : sources_) {
    if (s.clipped->total() == s.seen_total) continue;
    s.seen_total = s.clipped->total();
    for (std::size_t i = 0; i < s.names.size(); ++i) {
      const int feature = static_cast<int>(i);
      if (s.warned[i] || s.clipped->count(feature) == s.baseline[i]) continue;
      s.warned[i] = 1;
      if (warned(s.names[i])) continue;
      warned_.push_back(s.names[i]);
      if (!warn_) continue;
      const ClippedReading& r = s.clipped->first(feature);
      std::fprintf(stderr,
                   "qplan: warning: %s%sfeature %d '%s' read %.6g, %s its declared bound %.6g, "
                   "at pose (%.6g, %.6g, yaw %.4g); normalisation clips it to the bound (warned "
                   "once; every such reading is counted in the run's clipped_readings)\n",
                   s.label.c_str(), s.label.empty() ? "" : ": ", feature, s.names[i].c_str(),
                   r.value, r.value < r.bound ? "below" : "above", r.bound, r.pose.x, r.pose.y,
                   r.pose.yaw);
    }
  }
}

ClipCounts ClipWatch::counts() const {
  ClipCounts out = restored_;
  const auto add = [&out](const std::string& feature, std::int64_t n) {
    auto it = std::find_if(out.begin(), out.end(),
                           [&](const ClipCount& c) { return c.feature == feature; });
    if (it == out.end())
      out.push_back({feature, n});
    else
      it->count += n;
  };
  for (const Source& s : sources_)
    for (std::size_t i = 0; i < s.names.size(); ++i) {
      const std::int64_t n = s.clipped->count(static_cast<int>(i)) - s.baseline[i];
      if (n > 0) add(s.names[i], n);
    }
  return out;
}

void ClipWatch::restore(const ClipCounts& earlier) {
  for (const ClipCount& c : earlier) {
    if (c.count <= 0) continue;
    restored_.push_back(c);
    if (!warned(c.feature)) warned_.push_back(c.feature);
  }
}

std::string toJson(const ClipCounts& counts) {
  nlohmann::json j = nlohmann::json::object();
  for (const ClipCount& c : counts) j[c.feature] = j.value(c.feature, std::int64_t{0}) + c.count;
  return j.dump();
}

ClipCounts clipCountsFromJson(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_object()) throw std::invalid_argument("clipped_readings: expected an object");
  ClipCounts out;
  for (const auto& [feature, count] : j.items()) {
    if (!count.is_number_unsigned())
      throw std::invalid_argument("clipped_readings: '" + feature + "': expected a count, got " +
                                  count.dump());
    out.push_back({feature, count.get<std::int64_t>()});
  }
  return out;
}

}  // namespace qplan::runtime
