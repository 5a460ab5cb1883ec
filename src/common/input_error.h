#pragma once
// Invalid user input (spec file, CLI option, query). The CLI turns it into a message
// naming the field and the value, and exit status 2, before anything is stored. Field and
// value are kept up to kMaxQuotedBytes, the message up to kMaxMessageBytes (printable_text.h).
#include <stdexcept>
#include <string>

#include "common/printable_text.h"

namespace rheo {

inline constexpr std::size_t kMaxMessageBytes = 1000;

class InputError : public std::runtime_error {
 public:
  InputError(const std::string& field, const std::string& value, const std::string& message)
      // The value as printed: a path with a newline or an ESC byte keeps the message on
      // its line and the terminal as it was.
      : std::runtime_error(field.empty() ? shortened(message, kMaxMessageBytes)
                                         : printable_text(field, 200) + " = " +
                                               printable_text(value, 200) + ": " +
                                               shortened(message, kMaxMessageBytes)),
        field_(shortened(field)), value_(shortened(value)) {}
  const std::string& field() const { return field_; }
  const std::string& value() const { return value_; }

 private:
  std::string field_;
  std::string value_;
};

}  // namespace rheo
