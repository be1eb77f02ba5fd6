#include "core/stage_timer.hpp"

#include "core/interrupt.hpp"

#include <cstdio>

namespace peribeam {

void StageTimes::add(const std::string& name, double seconds) {
  for (auto& [n, s] : entries_)
    if (n == name) {
      s += seconds;
      return;
    }
  entries_.emplace_back(name, seconds);
}

double StageTimes::seconds(const std::string& name) const {
  for (const auto& [n, s] : entries_)
    if (n == name) return s;
  return 0;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

StageTimer::StageTimer(StageTimes& times, std::string name, int verbosity, bool progress)
    : times_(times), name_(std::move(name)), progress_(progress), start_(std::chrono::steady_clock::now()) {
  set_interrupt_stage(name_);
  if (verbosity >= 2) std::fprintf(stderr, "stage %s\n", name_.c_str());
}

StageTimer::~StageTimer() {
  const double s = elapsed();
  times_.add(name_, s);
  if (progress_ && s > 0.5) std::fprintf(stderr, "stage %s: %.2f s\n", name_.c_str(), s);
}

double StageTimer::elapsed() const { return seconds_since(start_); }

}  // namespace peribeam
