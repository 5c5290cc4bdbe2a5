#pragma once
/// \file
/// Running a shell command with a time-out, capturing its standard output and error (the way
/// ltlcross runs its tools: the command line through /bin/sh -c, in its own process group).

#include <chrono>
#include <cstddef>
#include <optional>
#include <string>

namespace tlmp::crosscheck {

/// What became of a command.
struct ProcessResult {
  /// The exit status when the shell exited normally; nothing when it was killed by a signal or
  /// by the time-out.
  std::optional<int> exit_code;
  std::optional<int> signal;  ///< the signal that ended it, when it did not exit
  bool timed_out = false;
  bool output_truncated = false;  ///< it printed more than kMaxProcessOutput bytes and was killed
  std::string out;
  std::string err;
  double seconds = 0;  ///< wall-clock time from start to end
};

/// A command printing more than this on standard output (or error) is killed: a runaway tool
/// must not exhaust tlmp's memory.
inline constexpr std::size_t kMaxProcessOutput = std::size_t{256} << 20;

/// Runs `command` with `/bin/sh -c` in a new process group, standard input from /dev/null.
/// After `timeout` (or on exceeding kMaxProcessOutput) the whole group is killed (SIGKILL), so
/// children of the shell die too. Safe to call from several threads at once (posix_spawn, pipes
/// opened close-on-exec). Throws std::system_error if the process cannot be started.
ProcessResult run_shell(const std::string& command, std::chrono::milliseconds timeout);

/// `text` as one shell word: in single quotes, each `'` written as `'\''`.
std::string shell_quote(const std::string& text);

}  // namespace tlmp::crosscheck
