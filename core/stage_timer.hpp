#pragma once
/// Wall time of a run's named stages, each measured by one scoped timer.
#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace peribeam {

/// Seconds per named stage in the order the stages first ran; a stage entered twice accumulates.
class StageTimes {
 public:
  /// Adds `seconds` to stage `name` (appended when new).
  void add(const std::string& name, double seconds);
  /// Seconds of a stage (0 when it did not run).
  double seconds(const std::string& name) const;
  /// (stage, seconds) in first-run order.
  const std::vector<std::pair<std::string, double>>& entries() const { return entries_; }

 private:
  std::vector<std::pair<std::string, double>> entries_;
};

/// Times one stage from construction to destruction into a StageTimes. At verbosity 2 it names the
/// stage on stderr when it starts; with progress on (a terminal) it prints "stage NAME: 1.23 s" when a
/// stage took longer than half a second, so that a long run shows where it is.
class StageTimer {
 public:
  StageTimer(StageTimes& times, std::string name, int verbosity, bool progress);
  ~StageTimer();
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;
  /// Seconds since the timer started.
  double elapsed() const;

 private:
  StageTimes& times_;
  std::string name_;
  bool progress_;
  std::chrono::steady_clock::time_point start_;
};

/// Seconds on the steady clock since `t0`.
double seconds_since(std::chrono::steady_clock::time_point t0);

}  // namespace peribeam
