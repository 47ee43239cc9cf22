#include "ompl_param_check.hpp"

#include <cctype>
#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace qplan::bridge {

namespace {

namespace ob = ompl::base;

template <class T>
bool declaredAs(const ob::GenericParam& p) {
  return dynamic_cast<const ob::SpecificParam<T>*>(&p) != nullptr;
}

/// strtod and strtold also read hexadecimal ("0x10" is 16, "0x1p-2" is
/// 0.25): a config's numbers are decimal, so an 'x' is refused.
bool hexadecimal(const std::string& text) {
  return text.find_first_of("xX") != std::string::npos;
}

/// The whole of `text` as a finite double (strtod's decimal syntax, no
/// overflow).
bool finiteNumber(const std::string& text, double& out) {
  if (hexadecimal(text)) return false;
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  out = std::strtod(begin, &end);
  return !text.empty() && end == begin + text.size() && errno != ERANGE && std::isfinite(out);
}

std::string realValue(std::string& value, double max, const char* type) {
  double v = 0.0;
  if (!finiteNumber(value, v) || std::fabs(v) > max)
    return std::string("a real number (") + type + "): expected a finite number, got '" + value +
           "'" + (hexadecimal(value) ? " (a number is written in decimal, not hexadecimal)" : "");
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  value = buf;
  return "";
}

/// A whole number within T: digits, or an integral number written as 1e4
/// or 20000.0 (as qplan's config getters accept).
template <class T>
std::string integerValue(std::string& value, const char* type) {
  const long double lo = static_cast<long double>(std::numeric_limits<T>::min());
  const long double hi = static_cast<long double>(std::numeric_limits<T>::max());
  const std::string expected = std::string("an integer (") + type + "): expected a whole number " +
                               "from " + std::to_string(std::numeric_limits<T>::min()) + " to " +
                               std::to_string(std::numeric_limits<T>::max()) + ", got '" + value +
                               "'";
  const char* begin = value.c_str();
  char* end = nullptr;
  errno = 0;
  const long double v = std::strtold(begin, &end);
  if (value.empty() || hexadecimal(value) || end != begin + value.size() || errno == ERANGE ||
      !std::isfinite(v) || std::floor(v) != v || v < lo || v > hi)
    return expected;
  value = std::to_string(static_cast<T>(v));  // exact: long double holds 64-bit integers
  return "";
}

std::string boolValue(std::string& value) {
  std::string lower;
  for (const char c : value)
    lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == "1" || lower == "true")
    value = "1";
  else if (lower == "0" || lower == "false")
    value = "0";
  else
    return "a bool: expected true, false, 1 or 0, got '" + value + "'";
  return "";
}

/// The bounds of OMPL's range suggestion "lo:step:hi" or "lo:hi" (false
/// for another form: "0,1" lists a bool's values, "" suggests nothing).
bool rangeBounds(const std::string& range, double& lo, double& hi) {
  const std::size_t first = range.find(':');
  if (first == std::string::npos) return false;
  const std::size_t last = range.rfind(':');
  return finiteNumber(range.substr(0, first), lo) && finiteNumber(range.substr(last + 1), hi) &&
         lo <= hi;
}

/// The type check, then the value (as OMPL parses it) against the range
/// OMPL declares for the parameter, where it declares one.
std::string checkType(const ob::GenericParam& param, std::string& value) {
  if (declaredAs<double>(param)) return realValue(value, DBL_MAX, "double");
  if (declaredAs<float>(param)) return realValue(value, FLT_MAX, "float");
  if (declaredAs<long double>(param)) return realValue(value, DBL_MAX, "long double");
  if (declaredAs<bool>(param)) return boolValue(value);
  if (declaredAs<int>(param)) return integerValue<int>(value, "int");
  if (declaredAs<long>(param)) return integerValue<long>(value, "long");
  if (declaredAs<long long>(param)) return integerValue<long long>(value, "long long");
  if (declaredAs<unsigned int>(param)) return integerValue<unsigned int>(value, "unsigned int");
  if (declaredAs<unsigned long>(param)) return integerValue<unsigned long>(value, "unsigned long");
  if (declaredAs<unsigned long long>(param))
    return integerValue<unsigned long long>(value, "unsigned long long");
  return "";  // a string or another type: OMPL's own parsing decides
}

}  // namespace

std::string checkOmplParamValue(const ob::GenericParam& param, std::string& value) {
  const std::string wrong = checkType(param, value);
  if (!wrong.empty()) return wrong;
  const std::string& range = param.getRangeSuggestion();
  double lo = 0.0, hi = 0.0, v = 0.0;
  if (declaredAs<bool>(param) || declaredAs<std::string>(param) || !rangeBounds(range, lo, hi) ||
      !finiteNumber(value, v))
    return "";
  if (v >= lo && v <= hi) return "";
  char bounds[96];
  std::snprintf(bounds, sizeof bounds, "from %.17g to %.17g", lo, hi);
  return "out of the range OMPL declares for it (\"" + range + "\": " + bounds + "), got " + value;
}

}  // namespace qplan::bridge
