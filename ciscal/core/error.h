#ifndef CISCAL_CORE_ERROR_H_
#define CISCAL_CORE_ERROR_H_

#include <stdexcept>
#include <string>

namespace ciscal {

// A problem with what the user gave us (a malformed file, degenerate
// geometry, too little rotation): reported with a clear message and a
// non-zero exit by the apps, never a crash. Contract violations inside the
// code use CHECK instead.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message)
      : std::runtime_error(message) {}
};

// Runs `body`; an InputError it throws comes out with "context: " before its
// message, so that a failure deep in a pipeline says where it happened.
template <typename Body>
auto WithContext(const std::string& context, const Body& body)
    -> decltype(body()) {
  try {
    return body();
  } catch (const InputError& error) {
    throw InputError(context + ": " + error.what());
  }
}

}  // namespace ciscal

#endif  // CISCAL_CORE_ERROR_H_
