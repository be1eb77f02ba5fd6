#pragma once
/// `peribeam bench`: speed against error (docs/benchmarks.md). Runs a ladder of models of one scene — each
/// model a `peribeam run` of a scene with `--set` overrides, in its own process so that its peak
/// memory is its own — and tabulates DOFs, time per stage, peak memory, probe values and their
/// relative error against a reference, with the Pareto front of (wall time, error) marked.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace peribeam {

/// Options of the bench command.
struct BenchOptions {
  std::filesystem::path ladder;             ///< ladder file (YAML), e.g. share/bench/ibeam.yaml
  std::filesystem::path out_dir;            ///< where runs, tables and figures go
  std::filesystem::path exe;                ///< the peribeam executable that runs each model
  bool slow = false;                        ///< also run models the ladder marks `slow: true`
  std::vector<std::string> only;            ///< run only these models (by name; empty: all)
  std::map<std::string, double> reference;  ///< probe → reference value (overrides the ladder's)
  int repeat = 0;                           ///< runs per model, fastest kept (0: the ladder's `repeat`, default 1)
  bool figures = true;                      ///< write the PNG plots
  int verbosity = 1;                        ///< 0: errors only; 1: one line per model
};

/// Parses "A=-0.984,B=-1.28" (probe=value pairs) for --reference. InputError on bad syntax.
std::map<std::string, double> parse_reference_values(const std::string& text);

/// A model name as a folder name: letters and digits lowercased, everything else '_'.
std::string slug_of(const std::string& name);

/// What a bench run produced.
struct BenchReport {
  std::string markdown;             ///< table, reference, fitted exponents
  std::vector<std::string> failed;  ///< models whose run failed (their rows say why)
};

/// Runs the ladder; writes OUT/ladder.md, ladder.csv, ladder.json, pareto.png (when a reference
/// exists) and scaling.png (when models form `group`s), and OUT/models/NAME/ per model.
/// InputError on a bad ladder file; a model that fails is reported, not thrown.
BenchReport run_bench(const BenchOptions& options);

}  // namespace peribeam
