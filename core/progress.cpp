#include "core/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace peribeam {

Progress::Progress(std::string label, std::size_t total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled && total > 0), start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() { done(); }

bool Progress::stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

void Progress::tick(std::size_t n) {
  if (!enabled_) return;
  const std::size_t v = count_.fetch_add(n) + n;
  const long ms = static_cast<long>(
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - start_).count());
  long last = last_print_ms_.load();
  if (ms - last < 100) return;
  if (!last_print_ms_.compare_exchange_strong(last, ms)) return;
  print(v);
}

void Progress::print(std::size_t value) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  const double pct = total_ ? 100.0 * static_cast<double>(value) / static_cast<double>(total_) : 100.0;
  std::fprintf(stderr, "\r%s: %5.1f %%", label_.c_str(), pct > 100 ? 100.0 : pct);
  std::fflush(stderr);
}

void Progress::done() {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  // Only leave a line behind for stages long enough to have shown progress.
  if (last_print_ms_.load() >= 0) std::fprintf(stderr, "\r%s: done in %.2f s\n", label_.c_str(), s);
}

}  // namespace peribeam
