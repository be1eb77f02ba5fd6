#include "core/results.hpp"

#include <algorithm>
#include <fstream>

#include "core/error.hpp"

namespace peribeam {

namespace {

using nlohmann::json;

/// j[key] into v when present (older files lack newer fields).
template <class T>
void read(const json& j, const char* key, T& v) {
  if (auto it = j.find(key); it != j.end() && !it->is_null()) it->get_to(v);
}

/// An object's keys other than `known`, for plugin facts merged into it.
json facts_of(const json& j, std::initializer_list<const char*> known) {
  json out = json::object();
  for (const auto& [k, v] : j.items())
    if (std::none_of(known.begin(), known.end(), [&](const char* n) { return k == n; })) out[k] = v;
  return out;
}

json body_json(const BodyResult& b) {
  json j = b.facts;
  j["type"] = b.type;
  j["discretization"] = b.discretization;
  j["dofs"] = b.dofs;
  j["nodes"] = b.nodes;
  j["elements"] = b.elements;
  return j;
}

BodyResult body_of(const json& j) {
  BodyResult b;
  read(j, "type", b.type);
  read(j, "discretization", b.discretization);
  read(j, "dofs", b.dofs);
  read(j, "nodes", b.nodes);
  read(j, "elements", b.elements);
  b.facts = facts_of(j, {"type", "discretization", "dofs", "nodes", "elements"});
  // Files written before `discretization` existed: particle bodies report a particle count.
  if (b.discretization.empty()) b.discretization = b.facts.contains("particles") ? "particles" : "elements";
  return b;
}

json settings_json(const SolverSettings& settings) {
  json j = json::object();
  for (const auto& [k, v] : settings) std::visit([&, key = k](const auto& x) { j[key] = x; }, v);
  return j;
}

json solver_json(const SolverResult& s) {
  json j = {{"name", s.name},
            {"requested", s.requested},
            {"choice", s.choice},
            {"constraint_method", s.constraint_method},
            {"unknowns", s.unknowns},
            {"matrix_nnz", s.matrix_nnz},
            {"residual", s.residual},
            {"backward_error", s.backward_error},
            {"tolerance", s.tolerance},
            {"accepted_error", s.accepted_error},
            {"tolerance_kind", s.tolerance_kind},
            {"ordering", s.ordering},
            {"ordering_vertices", s.ordering_vertices},
            {"settings", settings_json(s.settings)},
            {"factor_nnz", s.factor_nnz},
            {"factor_mib", s.factor_mib},
            {"factor_seconds", s.factor_seconds},
            {"analyze_seconds", s.analyze_seconds},
            {"factor_flops", s.factor_flops},
            {"solve_seconds", s.solve_seconds},
            {"iterations", s.iterations},
            {"rcond", s.rcond},
            {"constraint_violation", s.constraint_violation}};
  if (!s.details.is_null()) j["details"] = s.details;
  return j;
}

SolverResult solver_of(const json& j) {
  SolverResult s;
  read(j, "name", s.name);
  read(j, "requested", s.requested);
  read(j, "choice", s.choice);
  read(j, "constraint_method", s.constraint_method);
  read(j, "unknowns", s.unknowns);
  read(j, "matrix_nnz", s.matrix_nnz);
  read(j, "residual", s.residual);
  read(j, "backward_error", s.backward_error);
  read(j, "tolerance", s.tolerance);
  read(j, "accepted_error", s.accepted_error);
  read(j, "tolerance_kind", s.tolerance_kind);
  read(j, "ordering", s.ordering);
  read(j, "ordering_vertices", s.ordering_vertices);
  if (j.contains("settings"))
    for (const auto& [k, v] : j["settings"].items()) {
      if (v.is_number()) s.settings[k] = v.get<double>();
      else if (v.is_string()) s.settings[k] = v.get<std::string>();
    }
  read(j, "factor_nnz", s.factor_nnz);
  read(j, "factor_mib", s.factor_mib);
  read(j, "factor_seconds", s.factor_seconds);
  read(j, "analyze_seconds", s.analyze_seconds);
  read(j, "factor_flops", s.factor_flops);
  read(j, "solve_seconds", s.solve_seconds);
  read(j, "iterations", s.iterations);
  read(j, "rcond", s.rcond);
  read(j, "constraint_violation", s.constraint_violation);
  if (j.contains("details")) s.details = j["details"];
  return s;
}

json operator_json(const OperatorResult& o) { return {{"seconds", o.seconds}, {"matrix_nnz", o.matrix_nnz}}; }

std::optional<OperatorResult> operator_of(const json& j, const char* key) {
  auto it = j.find(key);
  if (it == j.end()) return std::nullopt;
  OperatorResult o;
  read(*it, "seconds", o.seconds);
  read(*it, "matrix_nnz", o.matrix_nnz);
  return o;
}

json probe_json(const ProbeResult& p) {
  json j = {{"point", p.point}, {"body", p.body}, {"displacement", p.displacement}};
  if (p.strain) j["strain"] = *p.strain;
  if (p.stress) j["stress"] = *p.stress;
  return j;
}

ProbeResult probe_of(const json& j) {
  ProbeResult p;
  read(j, "point", p.point);
  read(j, "body", p.body);
  read(j, "displacement", p.displacement);
  if (j.contains("strain")) p.strain = j["strain"].get<std::array<double, 6>>();
  if (j.contains("stress")) p.stress = j["stress"].get<std::array<double, 6>>();
  return p;
}

json modal_json(const ModalResult& m) {
  json modes = json::array();
  for (const auto& md : m.modes)
    modes.push_back({{"mode", md.mode},
                     {"frequency_hz", md.frequency_hz},
                     {"eigenvalue", md.eigenvalue},
                     {"residual", md.residual},
                     {"participation", md.participation},
                     {"effective_mass", md.effective_mass},
                     {"effective_mass_fraction", md.effective_mass_fraction},
                     {"probes", md.probes}});
  return {{"modes_requested", m.modes_requested},
          {"shift", m.shift},
          {"total_mass", m.total_mass},
          {"movable_mass", m.movable_mass},
          {"cumulative_effective_mass_fraction", m.cumulative_effective_mass_fraction},
          {"lanczos",
           {{"subspace", m.lanczos_subspace},
            {"restarts", m.lanczos_restarts},
            {"operations", m.lanczos_operations},
            {"tolerance", m.lanczos_tolerance}}},
          {"modes", modes}};
}

ModalResult modal_of(const json& j) {
  ModalResult m;
  read(j, "modes_requested", m.modes_requested);
  read(j, "shift", m.shift);
  read(j, "total_mass", m.total_mass);
  read(j, "movable_mass", m.movable_mass);
  read(j, "cumulative_effective_mass_fraction", m.cumulative_effective_mass_fraction);
  if (auto it = j.find("lanczos"); it != j.end()) {
    read(*it, "subspace", m.lanczos_subspace);
    read(*it, "restarts", m.lanczos_restarts);
    read(*it, "operations", m.lanczos_operations);
    read(*it, "tolerance", m.lanczos_tolerance);
  }
  const json modes = j.value("modes", json::array());
  for (const auto& mj : modes) {
    ModeResult md;
    read(mj, "mode", md.mode);
    read(mj, "frequency_hz", md.frequency_hz);
    read(mj, "eigenvalue", md.eigenvalue);
    read(mj, "residual", md.residual);
    read(mj, "participation", md.participation);
    read(mj, "effective_mass", md.effective_mass);
    read(mj, "effective_mass_fraction", md.effective_mass_fraction);
    read(mj, "probes", md.probes);
    m.modes.push_back(std::move(md));
  }
  return m;
}

json fracture_json(const FractureResult& f) {
  json steps = json::array();
  for (const auto& s : f.steps)
    steps.push_back({{"step", s.step},
                     {"load_factor", s.load_factor},
                     {"load", s.load},
                     {"displacement", s.displacement},
                     {"break_load", s.break_load},
                     {"bonds_broken", s.bonds_broken},
                     {"resolves", s.resolves},
                     {"cg_iterations", s.cg_iterations},
                     {"factorizations", s.factorizations},
                     {"max_damage", s.max_damage},
                     {"seconds", s.seconds}});
  return {{"control", f.control},
          {"break", {{"mode", f.break_mode}, {"fraction", f.batch_fraction}}},
          {"reuse", f.reuse},
          {"initiation", {{"load_factor", f.initiation_load_factor}, {"load", f.initiation_load}}},
          {"peak", {{"load", f.peak_load}, {"load_factor", f.peak_load_factor}, {"displacement", f.peak_displacement}}},
          {"bonds_broken", f.bonds_broken},
          {"solves", f.solves},
          {"factorizations", f.factorizations},
          {"symbolic_analyses", f.symbolic_analyses},
          {"cg_iterations", f.cg_iterations},
          {"dissipated_energy", f.dissipated_energy},
          {"stop", {{"reason", f.stop}, {"detail", f.stop_detail}}},
          {"steps", steps}};
}

FractureResult fracture_of(const json& j) {
  FractureResult f;
  read(j, "control", f.control);
  if (auto b = j.find("break"); b != j.end()) {
    read(*b, "mode", f.break_mode);
    read(*b, "fraction", f.batch_fraction);
  }
  read(j, "reuse", f.reuse);
  if (auto i = j.find("initiation"); i != j.end()) {
    read(*i, "load_factor", f.initiation_load_factor);
    read(*i, "load", f.initiation_load);
  }
  if (auto p = j.find("peak"); p != j.end()) {
    read(*p, "load", f.peak_load);
    read(*p, "load_factor", f.peak_load_factor);
    read(*p, "displacement", f.peak_displacement);
  }
  read(j, "bonds_broken", f.bonds_broken);
  read(j, "solves", f.solves);
  read(j, "factorizations", f.factorizations);
  read(j, "symbolic_analyses", f.symbolic_analyses);
  read(j, "cg_iterations", f.cg_iterations);
  read(j, "dissipated_energy", f.dissipated_energy);
  if (auto s = j.find("stop"); s != j.end()) {
    read(*s, "reason", f.stop);
    read(*s, "detail", f.stop_detail);
  }
  for (const auto& sj : j.value("steps", json::array())) {
    FractureStep s;
    read(sj, "step", s.step);
    read(sj, "load_factor", s.load_factor);
    read(sj, "load", s.load);
    read(sj, "displacement", s.displacement);
    read(sj, "break_load", s.break_load);
    read(sj, "bonds_broken", s.bonds_broken);
    read(sj, "resolves", s.resolves);
    read(sj, "cg_iterations", s.cg_iterations);
    read(sj, "factorizations", s.factorizations);
    read(sj, "max_damage", s.max_damage);
    read(sj, "seconds", s.seconds);
    f.steps.push_back(s);
  }
  return f;
}

json accuracy_json(const AccuracyResult& a) {
  json models = json::array();
  for (const auto& m : a.models) {
    json mj{{"name", m.name},       {"overrides", m.overrides}, {"dofs", m.dofs},    {"unknowns", m.unknowns},
            {"seconds", m.seconds}, {"values", m.values},       {"status", m.status}};
    if (m.estimated_error) {
      mj["estimated_error"] = *m.estimated_error;
      mj["estimated_errors"] = m.estimated_errors;
      mj["section_part"] = m.section_part;
      mj["axial_part"] = m.axial_part;
    }
    models.push_back(mj);
  }
  return {{"target", a.target},
          {"probes", a.probes},
          {"quantity", a.quantity},
          {"met", a.met},
          {"message", a.message},
          {"chosen", a.chosen},
          {"estimated_errors", a.estimated_errors},
          {"extrapolated", a.extrapolated},
          {"budget", {{"unknowns", a.budget_unknowns}, {"seconds", a.budget_seconds}}},
          {"cost",
           {{"seconds", a.cost_seconds},
            {"solves", a.cost_solves},
            {"unknowns", a.cost_unknowns},
            {"max_unknowns", a.max_unknowns},
            {"reused_solve", a.reused_solve}}},
          {"models", models}};
}

AccuracyResult accuracy_of(const json& j) {
  AccuracyResult a;
  read(j, "target", a.target);
  read(j, "probes", a.probes);
  read(j, "quantity", a.quantity);
  read(j, "met", a.met);
  read(j, "message", a.message);
  read(j, "chosen", a.chosen);
  read(j, "estimated_errors", a.estimated_errors);
  read(j, "extrapolated", a.extrapolated);
  if (auto b = j.find("budget"); b != j.end()) {
    read(*b, "unknowns", a.budget_unknowns);
    read(*b, "seconds", a.budget_seconds);
  }
  if (auto c = j.find("cost"); c != j.end()) {
    read(*c, "seconds", a.cost_seconds);
    read(*c, "solves", a.cost_solves);
    read(*c, "unknowns", a.cost_unknowns);
    read(*c, "max_unknowns", a.max_unknowns);
    read(*c, "reused_solve", a.reused_solve);
  }
  for (const auto& mj : j.value("models", json::array())) {
    AccuracyModel m;
    read(mj, "name", m.name);
    read(mj, "overrides", m.overrides);
    read(mj, "dofs", m.dofs);
    read(mj, "unknowns", m.unknowns);
    read(mj, "seconds", m.seconds);
    read(mj, "values", m.values);
    read(mj, "status", m.status);
    if (mj.contains("estimated_error")) {
      m.estimated_error = mj["estimated_error"].get<double>();
      read(mj, "estimated_errors", m.estimated_errors);
      read(mj, "section_part", m.section_part);
      read(mj, "axial_part", m.axial_part);
    }
    a.models.push_back(std::move(m));
  }
  return a;
}

}  // namespace

double Results::stage_seconds(const std::string& name) const {
  for (const auto& [n, s] : stages_seconds)
    if (n == name) return s;
  return 0;
}

void to_json(json& j, const Results& r) {
  j = json::object();
  j["schema_version"] = r.schema_version;
  j["peribeam_version"] = r.peribeam_version;
  if (!r.git_commit.empty()) j["git_commit"] = r.git_commit;
  j["status"] = r.status;
  j["scene"] = r.scene;
  j["title"] = r.title;
  j["overrides"] = r.overrides;
  j["analysis"] = {{"type", r.analysis}};
  j["bodies"] = json::object();
  for (const auto& [name, b] : r.bodies) j["bodies"][name] = body_json(b);
  j["dofs"] = {{"total", r.dofs.total},
               {"fixed", r.dofs.fixed},
               {"free", r.dofs.free},
               {"multipliers", r.dofs.multipliers},
               {"unknowns_solved", r.dofs.unknowns_solved}};
  for (const auto& [name, n] : r.dofs.per_body) j["dofs"]["per_body"][name] = n;
  j["solver"] = solver_json(r.solver);
  j["assembly"] = {{"elements", r.assembly.elements},
                   {"pattern_seconds", r.assembly.pattern_seconds},
                   {"fill_seconds", r.assembly.fill_seconds},
                   {"matrix_nnz", r.assembly.matrix_nnz}};
  if (r.assembly.preconditioner_operator)
    j["assembly"]["preconditioner_operator"] = operator_json(*r.assembly.preconditioner_operator);
  if (r.assembly.mass_operator) j["assembly"]["mass_operator"] = operator_json(*r.assembly.mass_operator);
  j["loads"] = {{"count", r.loads.count}, {"applied_force", r.loads.applied_force}};
  j["probes"] = json::object();
  for (const auto& [name, p] : r.probes) j["probes"][name] = probe_json(p);
  j["couplings"] = json::array();
  for (const auto& c : r.couplings) {
    json cj = c.facts;
    cj["type"] = c.type;
    cj["constraints"] = c.constraints;
    j["couplings"].push_back(cj);
  }
  if (r.modal) j["modal"] = modal_json(*r.modal);
  if (r.fracture) j["fracture"] = fracture_json(*r.fracture);
  if (r.accuracy) j["accuracy"] = accuracy_json(*r.accuracy);
  j["files"] = r.files;
  j["warnings"] = r.warnings;
  j["stages_seconds"] = json::object();
  for (const auto& [name, s] : r.stages_seconds) j["stages_seconds"][name] = s;
  j["memory"] = {{"peak_rss_mib", r.peak_rss_mib}, {"minor_page_faults", r.minor_page_faults}, {"huge_pages", r.huge_pages}};
  j["cpu"] = {{"user_seconds", r.user_seconds}, {"system_seconds", r.system_seconds}};
  if (!r.estimate.empty()) j["estimate"] = r.estimate;
}

void from_json(const json& j, Results& r) {
  r = Results();
  r.schema_version = j.value("schema_version", 1);
  read(j, "peribeam_version", r.peribeam_version);
  read(j, "git_commit", r.git_commit);
  read(j, "status", r.status);
  read(j, "scene", r.scene);
  read(j, "title", r.title);
  read(j, "overrides", r.overrides);
  r.analysis = j.contains("analysis") ? j["analysis"].value("type", std::string()) : "linear_static";
  // (Named copies: a range-for over a temporary's items() would dangle.)
  const json bodies = j.value("bodies", json::object()), probes = j.value("probes", json::object());
  const json couplings = j.value("couplings", json::array());
  for (const auto& [name, b] : bodies.items()) r.bodies[name] = body_of(b);
  if (auto d = j.find("dofs"); d != j.end()) {
    read(*d, "total", r.dofs.total);
    read(*d, "fixed", r.dofs.fixed);
    read(*d, "free", r.dofs.free);
    read(*d, "multipliers", r.dofs.multipliers);
    read(*d, "unknowns_solved", r.dofs.unknowns_solved);
    read(*d, "per_body", r.dofs.per_body);
  }
  if (j.contains("solver")) r.solver = solver_of(j["solver"]);
  // Before layout 3, `tolerance` was the bound the check accepted (CG: 10× the scene's tolerance).
  if (r.schema_version < 3) r.solver.accepted_error = r.solver.tolerance;
  if (auto a = j.find("assembly"); a != j.end()) {
    read(*a, "elements", r.assembly.elements);
    read(*a, "matrix_nnz", r.assembly.matrix_nnz);
    read(*a, "pattern_seconds", r.assembly.pattern_seconds);
    read(*a, "fill_seconds", r.assembly.fill_seconds);
    r.assembly.preconditioner_operator = operator_of(*a, "preconditioner_operator");
    r.assembly.mass_operator = operator_of(*a, "mass_operator");
  }
  if (auto l = j.find("loads"); l != j.end()) {
    read(*l, "count", r.loads.count);
    read(*l, "applied_force", r.loads.applied_force);
  }
  for (const auto& [name, p] : probes.items()) r.probes[name] = probe_of(p);
  for (const auto& cj : couplings) {
    CouplingResult c;
    read(cj, "type", c.type);
    read(cj, "constraints", c.constraints);
    c.facts = facts_of(cj, {"type", "constraints"});
    r.couplings.push_back(std::move(c));
  }
  if (j.contains("modal")) r.modal = modal_of(j["modal"]);
  if (j.contains("fracture")) r.fracture = fracture_of(j["fracture"]);
  if (j.contains("accuracy")) r.accuracy = accuracy_of(j["accuracy"]);
  read(j, "files", r.files);
  read(j, "warnings", r.warnings);
  // nlohmann orders object keys alphabetically; stages keep pipeline order where it is known.
  static const char* kOrder[] = {"parse", "geometry", "build", "constrain", "assemble", "solve", "post", "output"};
  const json stages = j.value("stages_seconds", json::object());
  for (const char* s : kOrder)
    if (stages.contains(s)) r.stages_seconds.emplace_back(s, stages[s].get<double>());
  for (const auto& [name, s] : stages.items())
    if (name != "total" && std::none_of(std::begin(kOrder), std::end(kOrder), [&](const char* k) { return name == k; }))
      r.stages_seconds.emplace_back(name, s.get<double>());
  if (stages.contains("total")) r.stages_seconds.emplace_back("total", stages["total"].get<double>());
  if (auto m = j.find("memory"); m != j.end()) {
    read(*m, "peak_rss_mib", r.peak_rss_mib);
    read(*m, "minor_page_faults", r.minor_page_faults);
    read(*m, "huge_pages", r.huge_pages);
  }
  if (auto c = j.find("cpu"); c != j.end()) {
    read(*c, "user_seconds", r.user_seconds);
    read(*c, "system_seconds", r.system_seconds);
  }
  if (auto e = j.find("estimate"); e != j.end()) r.estimate = *e;
}

Results read_results(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in)
    throw InputError(file.parent_path().string() + ": no " + file.filename().string() +
                     " (not a result folder of peribeam run)");
  try {
    return nlohmann::json::parse(in).get<Results>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": " + e.what());
  }
}

}  // namespace peribeam
