#pragma once
/// \file
/// \brief The project's one exception base. Bad input (API misuse, malformed
/// data) throws a type deriving from canny::Error with a message naming the
/// offending element; "could not certify" is a result value, never an exception.

#include <stdexcept>

namespace canny {

struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace canny
