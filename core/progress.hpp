#pragma once
/// Progress of long stages on a terminal; silent when stderr is not a terminal or when quiet.
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace peribeam {

/// Reports "label: 42 %" on stderr, rewritten in place, at most ~10 times a second.
/// tick() may be called from several threads.
class Progress {
 public:
  /// enabled = false makes every call a no-op (quiet runs, tests, pipes).
  Progress(std::string label, std::size_t total, bool enabled);
  ~Progress();
  void tick(std::size_t n = 1);
  /// Prints the final line ("label: done in 1.2 s").
  void done();
  /// True when stderr is a terminal.
  static bool stderr_is_terminal();

 private:
  void print(std::size_t value);
  std::string label_;
  std::size_t total_;
  bool enabled_;
  bool finished_ = false;
  std::atomic<std::size_t> count_{0};
  std::atomic<long> last_print_ms_{-1000};
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
};

}  // namespace peribeam
