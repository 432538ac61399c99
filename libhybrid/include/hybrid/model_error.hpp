#pragma once
// Faults of user code: a model's maps, sets and initial-state check, a
// certificate's V and gradient. Any exception they throw (a std::exception,
// or anything else: `throw 42`) ends that one solution with
// TerminationCause::model_error and the exception's message; the arc keeps
// every sample stored before it (docs/user_guide.md, "Termination causes").
//
// Where the exception is caught, and why there:
//   - the engine's loop (hybrid_loop.cpp) around everything a solution does
//     after its first sample: a try block costs nothing until a throw, so
//     the steps pay nothing for it;
//   - the CVODE right-hand side and root functions, which are called from C:
//     they keep the exception (std::exception_ptr), return CVODE's
//     unrecoverable flag (-1), and the integrator rethrows it once CVode()
//     has returned, so no exception unwinds through C frames;
//   - the Moreau loop (moreau_loop.hpp), and the certificate checks
//     (verification/lyapunov_check.cpp), which report the sample.
#include <exception>
#include <stdexcept>
#include <string>

namespace hybrid {

// The message of a caught exception: what() for a std::exception (a fixed
// text when that is empty), "the model threw a non-standard exception" for
// anything else.
std::string exception_message(const std::exception_ptr& error);

// The message of the exception being handled; call only inside a catch block.
inline std::string current_exception_message() { return exception_message(std::current_exception()); }

// An exception from user code, re-raised with its message where a caller
// must tell it apart from the library's own errors (InvalidArgument for bad
// input): the certificate checks.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace hybrid
