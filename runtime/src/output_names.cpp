#include "qplan/runtime/output_names.hpp"

#include <cstdio>

#include "qplan/params.hpp"

namespace qplan::runtime {

namespace {

bool allowedChar(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' ||
         c == '_' || c == '+' || c == '-';
}

/// The character for a message: itself when printable, else its code.
std::string shown(char c) {
  const auto u = static_cast<unsigned char>(c);
  if (u >= 0x21 && u < 0x7f) return std::string("'") + c + "'";
  if (c == ' ') return "a space";
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02x", u);
  return std::string("the byte ") + hex;
}

}  // namespace

std::string outputNameRule(std::size_t max_length) {
  return "1 to " + std::to_string(max_length) +
         " of the characters A-Z a-z 0-9 . _ + -, and not '.' or '..' (it becomes a file name)";
}

std::string outputNameProblem(std::string_view name, std::size_t max_length) {
  if (name.empty()) return "an empty name";
  if (name.size() > max_length)
    return std::to_string(name.size()) + " characters, over the " + std::to_string(max_length) +
           " allowed";
  if (name == "." || name == "..") return "'" + std::string(name) + "' names a folder, not a file";
  for (const char c : name)
    if (!allowedChar(c)) {
      const std::string head(name.substr(0, 40));
      return "'" + head + (name.size() > 40 ? "...'" : "'") + " holds " + shown(c);
    }
  return {};
}

void requireOutputName(const Params& section, const std::string& key, std::string_view name,
                       const std::string& what) {
  const std::string problem = outputNameProblem(name);
  if (!problem.empty()) section.fail(key, what + ": " + problem + "; expected " + outputNameRule());
}

}  // namespace qplan::runtime
