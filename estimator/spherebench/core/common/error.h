// Error type for bad input: configuration files, datasets and command-line arguments.
//
// Every message names the file (when there is one), the field and what was expected, so that a
// user can fix the input without reading the code. Library code throws; only main() catches.
#pragma once

#include <stdexcept>
#include <string>

namespace sb {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sb
