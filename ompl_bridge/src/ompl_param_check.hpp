#pragma once
// The values `ompl` bench entries give OMPL planner parameters (`params`,
// `global_params`), checked against the type each parameter declares before
// OMPL parses them. OMPL's own parsing (ompl::base::SpecificParam) reads
// numbers with std::stod / std::stoul and friends, so on its own it accepts
// "nan" and trailing garbage ("2abc" is 2), wraps a negative count ("-5" is
// 4294967291), reads any text but "0"/"false"/"f" as true, and lets
// std::out_of_range escape for "1e400". Here a real parameter takes a finite
// number, an integer parameter a whole number within its type (0 and up for
// an unsigned one), a bool 0/1/true/false; numbers are written in decimal
// (strtod's hexadecimal "0x10" or "0x1p-2" is refused). Then a number must lie
// within the range OMPL declares for the parameter
// (GenericParam::getRangeSuggestion(), "lower:step:upper" or "lower:upper",
// e.g. goal_bias "0.:.05:1."; the step is a suggestion, not checked) where it
// declares one.
#include <string>

#include <ompl/base/GenericParam.h>

namespace qplan::bridge {

/// Checks `value` for `param` and rewrites it the way OMPL parses it
/// ("1e3" for an integer parameter becomes "1000", a bool "1" or "0").
/// Returns "" when valid, else what is wrong (naming the parameter's type and
/// the expected values; no file or key: the caller adds those).
std::string checkOmplParamValue(const ompl::base::GenericParam& param, std::string& value);

}  // namespace qplan::bridge
