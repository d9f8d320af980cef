#pragma once
// Status: the outcome of an operation that can fail on user input (paper-independent plumbing).
//
// Bad input (an unreadable photo, a malformed VRML file) is an expected outcome, not a crash: the
// functions that touch user data return a Status whose message names the file and, where it has
// one, the line. The CLI maps the code to a documented exit code (docs/cli.md).

#include <stdexcept>
#include <string>
#include <utility>

namespace headclone {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,  ///< options or arguments that make no sense (exit 2)
  kInputError,       ///< unreadable or malformed input file (exit 3)
  kProcessingError,  ///< the input was read but a stage failed on it (exit 4)
  kOutputError,      ///< an output could not be written (exit 5)
};

class Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return {}; }
  static Status InvalidArgument(std::string m) {
    return {StatusCode::kInvalidArgument, std::move(m)};
  }
  static Status InputError(std::string m) { return {StatusCode::kInputError, std::move(m)}; }
  static Status ProcessingError(std::string m) {
    return {StatusCode::kProcessingError, std::move(m)};
  }
  static Status OutputError(std::string m) { return {StatusCode::kOutputError, std::move(m)}; }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

/// Thrown inside readers and writers and turned into a Status at the public boundary. Never
/// escapes a function that returns Status.
struct StatusError {
  Status status;
};

/// Throws a StatusError unless `s` is ok (for chaining inside functions that catch it).
inline void ThrowIfError(const Status& s) {
  if (!s.ok()) throw StatusError{s};
}

/// Programmer-error check that survives Release builds.
#define HEADCLONE_CHECK(cond, msg)                                                            \
  do {                                                                                        \
    if (!(cond))                                                                              \
      throw std::logic_error(std::string("headclone check failed: ") + #cond + ": " + (msg)); \
  } while (0)

}  // namespace headclone
