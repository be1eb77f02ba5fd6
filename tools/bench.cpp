#include "tools/bench.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/results.hpp"
#include "core/version.hpp"
#include "render/figures.hpp"

extern char** environ;

namespace peribeam {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// Stages of results.json's `stages_seconds`, in pipeline order (`total` apart).
const std::vector<std::string> kStages{"parse", "geometry", "build", "constrain", "assemble", "solve", "post", "output"};

struct Model {
  std::string name, slug, group;
  fs::path scene;
  std::vector<std::string> set;  ///< PATH=VALUE, ladder-wide ones first
  bool slow = false;
  // Filled by the run.
  bool ran = false, ok = false;
  std::string failure;
  Results results;   ///< the fastest run's results.json
  double load = -1;  ///< 1-minute load average when the kept run started
  std::map<std::string, double> values, errors;
  double max_error = std::numeric_limits<double>::quiet_NaN();
  bool pareto = false, is_reference = false;
};

struct Ladder {
  std::string title;
  fs::path file;
  std::vector<std::string> probes;
  int component = 2;
  int repeat = 1;
  bool no_reference = false;
  std::string reference_source, reference_model;
  std::map<std::string, double> reference;
  std::vector<Model> models;
};

[[noreturn]] void fail_at(const fs::path& file, const YAML::Node& n, const std::string& message) {
  const auto m = n.Mark();
  throw InputError(file.string() + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ": " + message);
}

void check_keys(const fs::path& file, const YAML::Node& n, const std::set<std::string>& allowed) {
  if (!n.IsMap()) fail_at(file, n, "expected a map");
  for (const auto& kv : n) {
    const auto key = kv.first.as<std::string>();
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail_at(file, kv.first, "unknown key '" + key + "' (allowed: " + list + ")");
    }
  }
}

std::vector<std::string> string_list(const fs::path& file, const YAML::Node& n) {
  std::vector<std::string> out;
  if (!n) return out;
  if (!n.IsSequence()) fail_at(file, n, "expected a list of PATH=VALUE strings");
  for (const auto& e : n) {
    if (!e.IsScalar()) fail_at(file, e, "expected a PATH=VALUE string");
    const auto s = e.as<std::string>();
    if (s.find('=') == std::string::npos) fail_at(file, e, "expected PATH=VALUE, got '" + s + "'");
    out.push_back(s);
  }
  return out;
}

Ladder load_ladder(const fs::path& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::BadFile&) {
    throw InputError("cannot read ladder file '" + file.string() + "'");
  } catch (const YAML::Exception& e) {
    throw InputError(file.string() + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) + ": " +
                     e.msg);
  }
  check_keys(file, root, {"title", "scene", "set", "probes", "component", "reference", "repeat", "models"});
  Ladder l;
  l.file = file;
  l.title = root["title"] ? root["title"].as<std::string>() : file.stem().string();
  const fs::path dir = file.parent_path();
  const fs::path scene = root["scene"] ? dir / root["scene"].as<std::string>() : fs::path();
  const auto common = string_list(file, root["set"]);
  if (!root["probes"] || !root["probes"].IsSequence() || root["probes"].size() == 0)
    fail_at(file, root, "'probes' must list the probes whose values are compared");
  for (const auto& p : root["probes"]) l.probes.push_back(p.as<std::string>());
  if (const auto c = root["component"]) {
    const auto s = c.as<std::string>();
    l.component = s == "x" || s == "0" ? 0 : s == "y" || s == "1" ? 1 : s == "z" || s == "2" ? 2 : -1;
    if (l.component < 0) fail_at(file, c, "component must be x, y or z");
  }
  if (const auto r = root["repeat"]) {
    l.repeat = r.as<int>();
    if (l.repeat < 1) fail_at(file, r, "repeat must be at least 1");
  }
  if (const auto r = root["reference"]) {
    if (r.IsScalar() && r.as<std::string>() == "none") {
      l.no_reference = true;
    } else {
      check_keys(file, r, {"source", "values", "model"});
      l.reference_source = r["source"] ? r["source"].as<std::string>() : "";
      if (r["model"]) l.reference_model = r["model"].as<std::string>();
      if (const auto v = r["values"])
        for (const auto& kv : v) l.reference[kv.first.as<std::string>()] = kv.second.as<double>();
    }
  }
  if (!root["models"] || !root["models"].IsSequence() || root["models"].size() == 0)
    fail_at(file, root, "'models' must list at least one model");
  std::set<std::string> names;
  for (const auto& n : root["models"]) {
    check_keys(file, n, {"name", "scene", "set", "slow", "group"});
    Model m;
    if (!n["name"]) fail_at(file, n, "a model needs a name");
    m.name = n["name"].as<std::string>();
    if (!names.insert(m.name).second) fail_at(file, n["name"], "duplicate model name '" + m.name + "'");
    m.slug = slug_of(m.name);
    m.scene = n["scene"] ? dir / n["scene"].as<std::string>() : scene;
    if (m.scene.empty()) fail_at(file, n, "model '" + m.name + "' has no scene (and the ladder gives none)");
    if (!fs::exists(m.scene)) fail_at(file, n["scene"] ? n["scene"] : root["scene"], "no such scene: " + m.scene.string());
    m.set = common;
    for (auto& s : string_list(file, n["set"])) m.set.push_back(s);
    m.slow = n["slow"] && n["slow"].as<bool>();
    if (n["group"]) m.group = n["group"].as<std::string>();
    l.models.push_back(std::move(m));
  }
  if (!l.reference_model.empty() && !names.count(l.reference_model))
    fail_at(file, root["reference"]["model"], "reference model '" + l.reference_model + "' is not in the ladder");
  return l;
}

double load_average() {
  double v = -1;
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &v) != 1) v = -1;
    std::fclose(f);
  }
  return v;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

/// Runs `exe args...` with stdout and stderr into `log`; returns the exit code (128 + signal when killed).
int spawn(const fs::path& exe, const std::vector<std::string>& args, const fs::path& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::vector<std::string> all{exe.string()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw InputError("cannot start " + exe.string() + ": " + std::strerror(rc));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw InputError(std::string("waitpid failed: ") + std::strerror(errno));
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

std::string last_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

double stage(const Model& m, const std::string& s) { return m.results.stage_seconds(s); }

long dofs_of(const Model& m, bool pd) {
  long n = 0;
  for (const auto& [name, b] : m.results.bodies)
    if ((b.discretization == "particles") == pd) n += static_cast<long>(b.dofs);
  return n;
}

long unknowns(const Model& m) {
  const auto& d = m.results.dofs;
  return static_cast<long>(d.unknowns_solved ? d.unknowns_solved : d.free);
}

void run_model(Model& m, const Ladder& l, const BenchOptions& o, int repeat) {
  const fs::path dir = o.out_dir / "models" / m.slug;
  fs::remove_all(dir);
  fs::create_directories(dir);
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < repeat; ++r) {
    const fs::path run_dir = dir / ("run" + std::to_string(r));
    std::vector<std::string> args{"run", m.scene.string(), "-o", run_dir.string(), "-q", "--no-progress"};
    for (const auto& s : m.set) args.insert(args.end(), {"--set", s});
    const double load = load_average();
    const int code = spawn(o.exe, args, dir / "log.txt");
    m.ran = true;
    if (code != 0) {
      m.ok = false;
      m.failure = "exit " + std::to_string(code) + ": " + last_line(dir / "log.txt");
      return;
    }
    Results res = read_results(run_dir / "results.json");
    const double total = res.stage_seconds("total");
    if (total < best) {
      best = total;
      m.results = std::move(res);
      m.load = load;
      fs::remove_all(dir / "results");
      fs::rename(run_dir, dir / "results");
    } else {
      fs::remove_all(run_dir);
    }
  }
  m.ok = true;
  for (const auto& p : l.probes) {
    auto it = m.results.probes.find(p);
    if (it == m.results.probes.end()) {
      m.ok = false;
      m.failure = "no probe '" + p + "' in results.json";
      return;
    }
    m.values[p] = it->second.displacement[static_cast<std::size_t>(l.component)];
  }
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string fmt_time(double s) { return s >= 100 ? fmt("%.0f", s) : s >= 1 ? fmt("%.2f", s) : fmt("%.3f", s); }
std::string fmt_error(double e) {
  if (!std::isfinite(e)) return "-";
  const double pct = 100 * e;
  return pct >= 10 ? fmt("%.1f %%", pct) : pct >= 0.1 ? fmt("%.2f %%", pct) : fmt("%.3f %%", pct);
}

/// Least-squares slope of log t against log n: the exponent p of t ≈ c nᵖ.
double power_law(const std::vector<double>& n, const std::vector<double>& t) {
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < n.size(); ++k) mx += std::log(n[k]), my += std::log(t[k]);
  mx /= double(n.size()), my /= double(n.size());
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < n.size(); ++k) {
    const double dx = std::log(n[k]) - mx;
    sxy += dx * (std::log(t[k]) - my), sxx += dx * dx;
  }
  return sxx > 0 ? sxy / sxx : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

std::string slug_of(const std::string& name) {
  std::string s;
  for (unsigned char c : name) s += std::isalnum(c) ? static_cast<char>(std::tolower(c)) : '_';
  return s;
}

std::map<std::string, double> parse_reference_values(const std::string& text) {
  std::map<std::string, double> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("--reference expects PROBE=VALUE[,PROBE=VALUE...], got '" + text + "'");
    try {
      std::size_t used = 0;
      out[item.substr(0, eq)] = std::stod(item.substr(eq + 1), &used);
      if (used != item.size() - eq - 1) throw std::invalid_argument("trailing characters");
    } catch (const std::exception&) {
      throw InputError("--reference: '" + item.substr(eq + 1) + "' is not a number");
    }
  }
  return out;
}

BenchReport run_bench(const BenchOptions& o) {
  Ladder l = load_ladder(o.ladder);
  const int repeat = o.repeat > 0 ? o.repeat : l.repeat;
  for (const auto& n : o.only)
    if (std::none_of(l.models.begin(), l.models.end(), [&](const Model& m) { return m.name == n; }))
      throw InputError("--only: no model named '" + n + "' in " + o.ladder.string());
  fs::create_directories(o.out_dir);
  const auto start = std::chrono::system_clock::now();
  const double load_start = load_average();

  // Run.
  std::vector<Model*> selected;
  for (auto& m : l.models) {
    const bool chosen =
        o.only.empty() ? (!m.slow || o.slow) : std::find(o.only.begin(), o.only.end(), m.name) != o.only.end();
    if (chosen) selected.push_back(&m);
  }
  for (std::size_t k = 0; k < selected.size(); ++k) {
    Model& m = *selected[k];
    if (o.verbosity > 0) std::fprintf(stderr, "[%zu/%zu] %s ...", k + 1, selected.size(), m.name.c_str());
    run_model(m, l, o, repeat);
    if (o.verbosity > 0) {
      if (m.ok) std::fprintf(stderr, " %s s, %ld unknowns\n", fmt_time(stage(m, "total")).c_str(), unknowns(m));
      else std::fprintf(stderr, " FAILED (%s)\n", m.failure.c_str());
    }
  }

  // Reference: command line, else the ladder's values or model, else the most refined model run.
  std::map<std::string, double> ref = o.reference;
  std::string ref_source = ref.empty() ? "" : "given on the command line";
  if (ref.empty() && !l.no_reference) {
    ref = l.reference;
    ref_source = l.reference_source;
    std::string ref_model = l.reference_model;
    if (ref.empty() && ref_model.empty()) {
      long most = -1;
      for (auto* m : selected)
        if (m->ok && unknowns(*m) > most) most = unknowns(*m), ref_model = m->name;
      if (!ref_model.empty()) ref_source = "the most refined model of the ladder (" + ref_model + ")";
    }
    if (!ref_model.empty()) {
      for (auto* m : selected)
        if (m->name == ref_model && m->ok) ref = m->values, m->is_reference = true;
      if (ref.empty()) ref_source = "reference model '" + ref_model + "' was not run";
      else if (ref_source.empty()) ref_source = "model " + ref_model + " of the ladder";
    }
  }
  for (auto* m : selected) {
    if (!m->ok) continue;
    for (const auto& p : l.probes)
      if (ref.count(p) && ref.at(p) != 0) {
        const double e = std::abs(m->values[p] - ref.at(p)) / std::abs(ref.at(p));
        m->errors[p] = e;
        m->max_error = std::isfinite(m->max_error) ? std::max(m->max_error, e) : e;
      }
  }
  // Pareto front of (wall time, max error): nobody else is at least as fast and as accurate.
  std::vector<Model*> candidates;
  for (auto* m : selected)
    if (m->ok && std::isfinite(m->max_error) && !m->is_reference) candidates.push_back(m);
  for (auto* m : candidates) {
    m->pareto = std::none_of(candidates.begin(), candidates.end(), [&](const Model* q) {
      const double tq = stage(*q, "total"), tm = stage(*m, "total");
      return q != m && tq <= tm && q->max_error <= m->max_error && (tq < tm || q->max_error < m->max_error);
    });
  }

  // Markdown and CSV.
  const char* comp = l.component == 0 ? "x" : l.component == 1 ? "y" : "z";
  std::ostringstream md, csv;
  md << "| model | FE DOFs | PD DOFs | solved | geometry [s] | build [s] | assemble [s] | solve [s] | total [s] | peak [MiB] | load |";
  csv << "model,group,fe_dofs,pd_dofs,unknowns";
  for (const auto& s : kStages) csv << ',' << s << "_s";
  csv << ",total_s,peak_mib,load_at_start,solver,factor_mib";
  for (const auto& p : l.probes) {
    md << " u_" << comp << "(" << p << ") |";
    csv << ",u_" << comp << "_" << p;
  }
  for (const auto& p : l.probes) {
    md << " err(" << p << ") |";
    csv << ",rel_error_" << p;
  }
  md << " dominant | Pareto |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|";
  csv << ",max_rel_error,dominant_stage,dominant_share,pareto,status\n";
  for (std::size_t k = 0; k < 2 * l.probes.size(); ++k) md << "---:|";
  md << "---|:---:|\n";
  json models = json::array();
  for (auto* m : selected) {
    json jm{{"name", m->name},
            {"group", m->group},
            {"scene", m->scene.string()},
            {"overrides", m->set},
            {"status", m->ok ? "ok" : "failed"}};
    if (!m->ok) {
      md << "| " << m->name << " | failed: " << m->failure << " |\n";
      csv << '"' << m->name << "\"," << m->group << ",,,,,,,,,,,,,,,";
      for (std::size_t k = 0; k < 2 * l.probes.size(); ++k) csv << ',';
      csv << ",,,,\"failed: " << m->failure << "\"\n";
      jm["failure"] = m->failure;
      models.push_back(jm);
      continue;
    }
    std::string dominant;
    double dom = -1;
    for (const auto& s : kStages)
      if (stage(*m, s) > dom) dom = stage(*m, s), dominant = s;
    const double total = stage(*m, "total");
    const double share = total > 0 ? dom / total : 0;
    const long fe = dofs_of(*m, false), pd = dofs_of(*m, true);
    const double peak = m->results.peak_rss_mib;
    const json written = m->results;
    md << "| " << m->name << " | " << fe << " | " << (pd ? std::to_string(pd) : "-") << " | " << unknowns(*m) << " | "
       << fmt_time(stage(*m, "geometry")) << " | " << fmt_time(stage(*m, "build")) << " | "
       << fmt_time(stage(*m, "constrain") + stage(*m, "assemble")) << " | " << fmt_time(stage(*m, "solve")) << " | "
       << fmt_time(total) << " | " << fmt("%.0f", peak) << " | " << fmt("%.2f", m->load) << " |";
    csv << '"' << m->name << "\"," << m->group << ',' << fe << ',' << pd << ',' << unknowns(*m);
    for (const auto& s : kStages) csv << ',' << fmt("%.6g", stage(*m, s));
    csv << ',' << fmt("%.6g", total) << ',' << fmt("%.1f", peak) << ',' << fmt("%.2f", m->load) << ','
        << m->results.solver.name << ',' << fmt("%.1f", m->results.solver.factor_mib);
    for (const auto& p : l.probes) {
      md << ' ' << fmt("%.6g", m->values[p]) << " |";
      csv << ',' << fmt("%.9g", m->values[p]);
    }
    for (const auto& p : l.probes) {
      md << ' ' << (m->is_reference ? std::string("ref") : m->errors.count(p) ? fmt_error(m->errors[p]) : "-") << " |";
      csv << ',' << (m->errors.count(p) ? fmt("%.6g", m->errors[p]) : "");
    }
    md << ' ' << dominant << ' ' << fmt("%.0f %%", 100 * share) << " | " << (m->pareto ? "●" : "") << " |\n";
    csv << ',' << (std::isfinite(m->max_error) ? fmt("%.6g", m->max_error) : "") << ',' << dominant << ','
        << fmt("%.3f", share) << ',' << (m->pareto ? 1 : 0) << ",ok\n";
    jm["fe_dofs"] = fe;
    jm["pd_dofs"] = pd;
    jm["unknowns"] = unknowns(*m);
    jm["stages_seconds"] = written["stages_seconds"];
    jm["peak_rss_mib"] = peak;
    jm["load_at_start"] = m->load;
    jm["solver"] = written["solver"];
    jm["values"] = m->values;
    jm["errors"] = m->errors;
    jm["max_error"] = std::isfinite(m->max_error) ? json(m->max_error) : json(nullptr);
    jm["dominant_stage"] = dominant;
    jm["dominant_share"] = share;
    jm["pareto"] = m->pareto;
    jm["is_reference"] = m->is_reference;
    models.push_back(jm);
  }
  std::ostringstream head;
  const std::time_t t0 = std::chrono::system_clock::to_time_t(start);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&t0));
  errno = 0;
  const int nice_level = getpriority(PRIO_PROCESS, 0);
  head << "Ladder `" << o.ladder.string() << "` (" << l.title << "), " << date << ", peribeam " << version() << ", "
       << cpu_model() << " × " << std::thread::hardware_concurrency() << ", nice " << nice_level
       << ", load average at start " << fmt("%.2f", load_start) << "; fastest of " << repeat
       << (repeat == 1 ? " run" : " runs") << " per model.\n\n";
  std::string ref_line;
  if (!ref.empty()) {
    ref_line = "\nReference: " + (ref_source.empty() ? std::string("values of the ladder file") : ref_source) + ":";
    for (const auto& [p, v] : ref) ref_line += " u_" + std::string(comp) + "(" + p + ") = " + fmt("%.8g", v) + ";";
    ref_line.back() = '.';
    ref_line +=
        " err = |u − u_ref| / |u_ref|; Pareto ● = no other model is both faster and more accurate"
        " (error = the larger over the probes).\n";
  } else {
    ref_line = "\nNo reference: errors not computed.\n";
  }

  // Power-law fits per group: t ≈ c nᵖ against the solved unknowns.
  std::map<std::string, std::vector<Model*>> groups;
  for (auto* m : selected)
    if (m->ok && !m->group.empty()) groups[m->group].push_back(m);
  std::ostringstream fits;
  json jfits = json::array();
  for (auto& [g, ms] : groups) {
    if (ms.size() < 3) continue;
    std::sort(ms.begin(), ms.end(), [](const Model* a, const Model* b) { return unknowns(*a) < unknowns(*b); });
    if (fits.tellp() == 0)
      fits << "\nFitted power laws t ≈ c·nᵖ (least squares in log–log, n = solved unknowns):\n\n"
              "| group | models | n | p(build) | p(assemble) | p(solve) | p(total) |\n|---|---:|---|---:|---:|---:|---:|\n";
    fits << "| " << g << " | " << ms.size() << " | " << unknowns(*ms.front()) << " … " << unknowns(*ms.back()) << " |";
    json jf{{"group", g}, {"models", ms.size()}, {"n_min", unknowns(*ms.front())}, {"n_max", unknowns(*ms.back())}};
    for (const char* s : {"build", "assemble", "solve", "total"}) {
      std::vector<double> n, t;
      for (auto* m : ms)
        if (stage(*m, s) > 0) n.push_back(double(unknowns(*m))), t.push_back(stage(*m, s));
      const double p = n.size() >= 3 ? power_law(n, t) : std::numeric_limits<double>::quiet_NaN();
      fits << ' ' << (std::isfinite(p) ? fmt("%.2f", p) : "-") << " |";
      jf[std::string("exponent_") + s] = std::isfinite(p) ? json(p) : json(nullptr);
    }
    fits << "\n";
    jfits.push_back(jf);
  }

  BenchReport report;
  report.markdown = head.str() + md.str() + ref_line + fits.str();
  for (auto* m : selected)
    if (!m->ok) report.failed.push_back(m->name);
  write_file_atomic(o.out_dir / "ladder.md", report.markdown);
  write_file_atomic(o.out_dir / "ladder.csv", csv.str());
  json doc{{"ladder", o.ladder.string()},
           {"title", l.title},
           {"date", date},
           {"peribeam_version", version()},
           {"machine", {{"cpu", cpu_model()}, {"threads", std::thread::hardware_concurrency()}, {"nice", nice_level}}},
           {"load_at_start", load_start},
           {"repeat", repeat},
           {"probes", l.probes},
           {"component", comp},
           {"reference", {{"source", ref_source}, {"values", ref}}},
           {"models", models},
           {"fits", jfits}};
  write_file_atomic(o.out_dir / "ladder.json", doc.dump(2) + "\n");

  // Figures.
  if (o.figures) {
    FigureStyle style;
    style.width = 1400;
    style.height = 1000;
    if (!candidates.empty()) {
      LinePlot plot;
      plot.x_label = "wall time [s]";
      plot.y_label = "max relative error over probes [%]";
      plot.log_x = plot.log_y = true;
      std::vector<Model*> front;
      for (auto* m : candidates) {
        if (!(m->max_error > 0) || !(stage(*m, "total") > 0)) continue;  // log axes
        plot.series.push_back({m->name, {stage(*m, "total")}, {100 * m->max_error}, false, true});
        if (m->pareto) front.push_back(m);
      }
      std::sort(front.begin(), front.end(),
                [](const Model* a, const Model* b) { return stage(*a, "total") < stage(*b, "total"); });
      LineSeries f{"Pareto front", {}, {}, true, false};  // no markers: the models' own stay visible
      for (auto* m : front) f.x.push_back(stage(*m, "total")), f.y.push_back(100 * m->max_error);
      f.line = f.x.size() >= 2;  // VTK refuses a line of one point
      f.markers = !f.line;
      if (!f.x.empty()) plot.series.push_back(f);
      style.title = l.title + ": time against error";
      if (!plot.series.empty()) render_line_plot(plot, style, o.out_dir / "pareto.png");
    }
    bool any_group = false;
    LinePlot sc;
    sc.x_label = "solved unknowns";
    sc.y_label = "time [s]";
    sc.log_x = sc.log_y = true;
    for (auto& [g, ms] : groups) {
      if (ms.size() < 2) continue;
      std::sort(ms.begin(), ms.end(), [](const Model* a, const Model* b) { return unknowns(*a) < unknowns(*b); });
      for (const char* s : {"assemble", "solve"}) {
        LineSeries ser{g + ": " + s, {}, {}, true, true};
        for (auto* m : ms)
          if (stage(*m, s) > 0) ser.x.push_back(double(unknowns(*m))), ser.y.push_back(stage(*m, s));
        if (ser.x.size() >= 2) sc.series.push_back(ser), any_group = true;
      }
    }
    if (any_group) {
      style.title = l.title + ": scaling";
      render_line_plot(sc, style, o.out_dir / "scaling.png");
    }
  }
  return report;
}

}  // namespace peribeam
