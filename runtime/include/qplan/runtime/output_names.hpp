#pragma once
// The one rule for names that become file or folder names (docs/reliability.md,
// "Names are not paths"): bench task sets and planner entries, curriculum
// stages and algorithms, sweep names, config labels, variants and job ids.
//
// A name is 1 to kMaxOutputNameLength characters of [A-Za-z0-9._+-], and is
// neither "." nor "..". So a name can never leave the folder it is joined to,
// never holds a CSV or shell separator, and fits a file name with room for
// the suffixes qplan adds (".experiments.jsonl.gz", ".partial").
//
// Checked while a config is read, before any output exists.
// Thread safety: pure functions.
#include <cstddef>
#include <string>
#include <string_view>

namespace qplan {
class Params;
}

namespace qplan::runtime {

inline constexpr std::size_t kMaxOutputNameLength = 100;

/// The documented pattern, for messages: "1 to 100 of A-Z a-z 0-9 . _ + -, not . or ..".
/// `max_length`: the same rule for names allowed to be longer (sweep job ids,
/// made of names, are at most 200 characters).
std::string outputNameRule(std::size_t max_length = kMaxOutputNameLength);

/// Empty when `name` follows the rule; otherwise what is wrong with it
/// ("'a/b' holds '/'", "301 characters, over the 100 allowed", ...).
std::string outputNameProblem(std::string_view name, std::size_t max_length = kMaxOutputNameLength);

/// Throws ConfigError through `section.fail(key, ...)` (naming the file, line
/// and key) when `name` breaks the rule; `what` names its role ("a task set
/// name"). `key` is the key whose value or name `name` is.
void requireOutputName(const Params& section, const std::string& key, std::string_view name,
                       const std::string& what);

}  // namespace qplan::runtime
