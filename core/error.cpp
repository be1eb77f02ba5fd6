#include "core/error.hpp"

namespace peribeam {

std::string SourceLocation::str() const {
  if (line <= 0) return file;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

InputError::InputError(const std::string& message) : std::runtime_error(message), message_(message) {}

InputError::InputError(const SourceLocation& where, const std::string& message)
    : std::runtime_error(where.file.empty() ? message : where.str() + ": " + message), where_(where), message_(message) {}

}  // namespace peribeam
