#pragma once
// Invalid user input (spec file, CLI option, query). The CLI turns it into a message
// naming the field and the value, and exit status 2, before anything is stored.
#include <stdexcept>
#include <string>

#include "common/printable_text.h"

namespace rheo {

class InputError : public std::runtime_error {
 public:
  InputError(std::string field, std::string value, const std::string& message)
      // The value as printed: a path with a newline or an ESC byte keeps the message on
      // its line and the terminal as it was.
      : std::runtime_error(field.empty() ? message
                                         : printable_text(field, 200) + " = " +
                                               printable_text(value, 200) + ": " + message),
        field_(std::move(field)), value_(std::move(value)) {}
  const std::string& field() const { return field_; }
  const std::string& value() const { return value_; }

 private:
  std::string field_;
  std::string value_;
};

}  // namespace rheo
