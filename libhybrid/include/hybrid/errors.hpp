#pragma once
// Errors raised for bad input. Every message names the offending field or
// value, so that the command line can print it as is (exit status 2).
#include <stdexcept>
#include <string>

namespace hybrid {

class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace hybrid
