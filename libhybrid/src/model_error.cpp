#include "hybrid/model_error.hpp"

namespace hybrid {

std::string exception_message(const std::exception_ptr& error) {
  if (!error) return "the model threw a non-standard exception";  // (no exception: not reached from a catch)
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    const std::string what = e.what();
    return what.empty() ? "the model threw an exception with an empty message" : what;
  } catch (...) {
    return "the model threw a non-standard exception";
  }
}

}  // namespace hybrid
