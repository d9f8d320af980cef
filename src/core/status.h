#pragma once
// Status: the outcome of an operation that can fail on user input (paper-independent plumbing).
//
// Bad input (an unreadable photo, a malformed VRML file) is an expected outcome, not a crash: the
// functions that touch user data return a Status whose message names the file and, where it has
// one, the line. Its code maps to a documented exit code (ExitCodeFor, docs/cli.md).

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

/// The process exit codes (docs/cli.md): what a failed Status ends headclone with, and what
/// batch.json records for each input.
enum ExitCode : int {
  kExitOk = 0,
  kExitInternal = 1,    ///< a bug: an unexpected exception
  kExitUsage = 2,       ///< bad arguments or options
  kExitInput = 3,       ///< an input file is missing, unreadable or malformed
  kExitProcessing = 4,  ///< the input was read but a stage failed on it
  kExitOutput = 5,      ///< an output could not be written
};

inline int ExitCodeFor(const Status& status) {
  switch (status.code()) {
    case StatusCode::kOk:
      return kExitOk;
    case StatusCode::kInvalidArgument:
      return kExitUsage;
    case StatusCode::kInputError:
      return kExitInput;
    case StatusCode::kProcessingError:
      return kExitProcessing;
    case StatusCode::kOutputError:
      return kExitOutput;
  }
  return kExitInternal;
}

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
