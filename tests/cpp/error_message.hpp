#pragma once
// The message of the argument error a call throws, for tests that check what bad input is told.

#include <stdexcept>
#include <string>

namespace fracpp_test {

/// what() of the std::invalid_argument or std::domain_error that f() throws (the library's two
/// argument-error types), "<no exception>" when it throws none; any other exception propagates.
template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  } catch (const std::domain_error& e) {
    return e.what();
  }
  return "<no exception>";
}

}  // namespace fracpp_test
