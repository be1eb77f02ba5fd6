#pragma once
/// `peribeam table`: a comparison table of runs (model, FE DOFs, PD DOFs, −u_z at two probes), as
/// Markdown and CSV, with reference values (for example the seed paper's) beside them.
#include <filesystem>
#include <string>
#include <vector>

namespace peribeam {

/// Options of the table command.
struct TableOptions {
  std::vector<std::filesystem::path> runs;   ///< result folders (each with results.json) or results.json files
  std::filesystem::path reference;           ///< JSON with rows keyed by scene stem (may be empty)
  std::filesystem::path csv;                 ///< also write CSV here (atomically) when not empty
  std::string probe_a = "A", probe_b = "B";  ///< probes whose −u_z are tabulated
};

/// Builds the Markdown table (printed by the command) and writes the CSV. InputError on missing
/// files or probes.
std::string make_table(const TableOptions& options);

}  // namespace peribeam
