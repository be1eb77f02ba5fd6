#pragma once
/// A solver's settings as it used them, by scene parameter name (results.json's solver.settings).
#include <map>
#include <string>
#include <variant>

namespace peribeam {

/// A solver setting: a number or a name.
using SolverSetting = std::variant<double, std::string>;
/// The settings of a solver by scene parameter name.
using SolverSettings = std::map<std::string, SolverSetting>;

}  // namespace peribeam
