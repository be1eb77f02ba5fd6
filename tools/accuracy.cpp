#include "tools/accuracy.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "core/build_context.hpp"
#include "core/cost_estimate.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "core/object_factory.hpp"
#include "tools/bench.hpp"

namespace peribeam {

namespace {

namespace fs = std::filesystem;

/// The smallest observed order q kept in Richardson's error model C·h^q, and the order assumed with two levels.
constexpr double kMinOrder = 0.5, kAssumedOrder = 1;
/// Element counts of the axis levels, as multiples of the scene's.
constexpr double kAxisFactors[] = {0.5, 0.75, 1, 1.5, 2, 3, 4, 6, 8};

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string pct(double e) {
  if (!std::isfinite(e)) return "-";
  const double p = 100 * e;
  return p >= 10 ? fmt("%.1f %%", p) : p >= 0.1 ? fmt("%.2f %%", p) : fmt("%.3f %%", p);
}

/// True when the key's value was written in the scene (or by --set), not filled in from the schema.
bool written(const ParamSet& p, const std::string& key) {
  const auto it = p.defaulted.find(key);
  return p.has(key) && it != p.defaulted.end() && !it->second;
}

const ParamSet* find_entry(const std::vector<ParamSet>& list, const std::string& name) {
  for (const auto& p : list)
    if (p.name == name) return &p;
  return nullptr;
}

/// A division count (integer or list of integers) times m, as YAML.
std::optional<std::string> scaled(const ParamValue& v, int m) {
  if (const auto* n = std::get_if<long>(&v)) return std::to_string(*n * m);
  if (const auto* d = std::get_if<double>(&v)) return fmt("%.0f", *d * m);
  if (const auto* l = std::get_if<std::vector<double>>(&v)) {
    std::string s = "[";
    for (std::size_t k = 0; k < l->size(); ++k) s += (k ? ", " : "") + fmt("%.0f", (*l)[k] * m);
    return s + "]";
  }
  return std::nullopt;
}

/// LE levels of a section entry: L4, L9, L16 cells on the scene's mesh, then L16 on the mesh refined
/// ×2, ×3, ×4 (divisions multiplied, or the element size divided).
AccuracyDimension section_dimension(const ParamSet& section) {
  AccuracyDimension d;
  d.name = "section " + section.name;
  const std::string base = "sections." + section.name + ".mesh";
  const ParamSet* mesh = section.has("mesh") ? &section.object("mesh") : nullptr;
  const bool sized = mesh && written(*mesh, "element_size");
  const ParamSet* div = mesh && mesh->has("divisions") ? &mesh->object("divisions") : nullptr;
  const bool refinable = sized || (div && !div->values.empty());
  const std::pair<const char*, int> steps[] = {{"L4", 1}, {"L9", 1}, {"L16", 1}, {"L16", 2}, {"L16", 3}, {"L16", 4}};
  for (const auto& [cell, m] : steps) {
    if (m > 1 && !refinable) break;
    AccuracyLevel l;
    l.label = std::string(cell) + " ×" + std::to_string(m);
    l.size = 1.0 / (m * (cell == std::string("L4") ? 1 : cell == std::string("L9") ? 2 : 3));
    l.set.push_back(base + ".element=" + cell);
    if (m > 1 && sized) l.set.push_back(base + ".element_size=" + fmt("%.17g", mesh->real("element_size") / m));
    if (m > 1 && div)
      for (const auto& [key, value] : div->values)
        if (!sized || written(*div, key))
          if (auto s = scaled(value, m)) l.set.push_back(base + ".divisions." + key + "=" + *s);
    d.levels.push_back(l);
  }
  return d;
}

/// TE levels of an expansion at `path`: orders 1 (when TE-1 uses the 3D law like the others) or 2 … 8.
AccuracyDimension taylor_dimension(const std::string& name, const std::string& path, const ParamSet& expansion) {
  AccuracyDimension d;
  d.name = name;
  // auto decouples the normal stresses at TE-1 only: TE-1 is then another law, not the first
  // member of the hierarchy the higher orders form (docs/cuf_beam.md, "Poisson locking").
  const std::string pc = expansion.has("poisson_correction") ? expansion.string("poisson_correction") : "auto";
  for (int n = pc == "auto" ? 2 : 1; n <= 8; ++n)
    d.levels.push_back({"TE-" + std::to_string(n), {path + ".order=" + std::to_string(n)}, 1.0 / n});
  return d;
}

/// Axis levels of a beam: ½ … 8 times its elements; equal elements are given as nodes (the last
/// one exactly at `to`), graded ones keep their grading.
std::optional<AccuracyDimension> axis_dimension(const ParamSet& body) {
  const ParamSet& axis = body.object("axis");
  if (written(axis, "nodes")) return std::nullopt;  // explicit nodes: the scene fixed the axis
  AccuracyDimension d;
  d.name = "axis of " + body.name;
  d.axial = true;
  const long n0 = axis.integer("elements");
  const bool graded = axis.has("grading") && axis.object("grading").real("ratio") > 1;
  // Equal elements longer than the boundary layers at the clamp and the loaded end (about a section
  // depth, docs/cuf_beam.md "Clamp boundary layer") gain what the end elements resolve of them:
  // first order in the element length until they are resolved; graded elements converge faster.
  d.max_order = graded ? 2 : 1;
  const std::string element = axis.string("element"), path = "bodies." + body.name + ".axis";
  const double from = axis.real("from"), to = axis.real("to");
  std::set<long> seen;
  for (double f : kAxisFactors) {
    const long n = std::max(1L, std::lround(f * double(n0)));
    if (!seen.insert(n).second) continue;
    AccuracyLevel l;
    l.label = std::to_string(n) + " " + element;
    l.size = 1.0 / double(n);
    if (graded) {
      l.label += " graded " + fmt("%g", axis.object("grading").real("ratio")) + ":1";
      l.set.push_back(path + ".elements=" + std::to_string(n));
    } else {
      std::string nodes = "[";
      for (long k = 0; k <= n; ++k)
        nodes += (k ? ", " : "") + fmt("%.17g", k == n ? to : from + (to - from) * double(k) / double(n));
      std::string v = "{from: " + fmt("%.17g", from) + ", to: " + fmt("%.17g", to) + ", element: " + element +
                      ", integration: " + axis.string("integration") + ", nodes: " + nodes + "]}";
      l.set.push_back(path + "=" + v);
    }
    d.levels.push_back(l);
  }
  return d;
}

/// The compared quantity of a probe: the displacement's magnitude or one component.
double quantity_of(const ProbeResult& p, const std::string& q) {
  const auto& u = p.displacement;
  if (q == "x") return u[0];
  if (q == "y") return u[1];
  if (q == "z") return u[2];
  return std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
}

using Key = std::vector<int>;

/// A model of the grid once its run was tried.
struct Solved {
  bool ok = false;
  bool over_budget = false;
  std::string failure;
  AccuracyModel model;  ///< name, overrides, sizes, time, values
  Results results;
  fs::path dir;
};

/// A formed estimate: per probe the signed corrections per dimension and the relative error.
struct Estimate {
  std::map<std::string, double> error, extrapolated, section, axial;
  std::vector<double> share;  ///< per dimension: max over probes of |correction| / |extrapolated|
  double max_error = 0;
};

class Walk {
 public:
  Walk(const Kernel& kernel, const Scene& scene, const AccuracyOptions& o, std::vector<AccuracyDimension> dims)
      : kernel_(kernel), scene_(scene), o_(o), a_(*scene.accuracy), dims_(std::move(dims)) {}

  std::string name_of(const Key& k) const {
    std::string s;
    for (std::size_t d = 0; d < dims_.size(); ++d) {
      std::string part = dims_[d].levels[static_cast<std::size_t>(k[d])].label;
      if (!dims_[d].axial && sections_ > 1) part = dims_[d].name + " " + part;
      s += (s.empty() ? "" : ", ") + part;
    }
    return s;
  }

  bool valid(const Key& k) const {
    for (std::size_t d = 0; d < dims_.size(); ++d)
      if (k[d] < 0 || k[d] >= static_cast<int>(dims_[d].levels.size())) return false;
    return true;
  }

  /// The model's run (memoized); nullptr when it cannot be tried (outside the grid).
  const Solved* solve(const Key& k) {
    if (!valid(k)) return nullptr;
    if (auto it = solved_.find(k); it != solved_.end()) return &it->second;
    Solved s;
    s.model.name = name_of(k);
    for (std::size_t d = 0; d < dims_.size(); ++d)
      for (const auto& x : dims_[d].levels[static_cast<std::size_t>(k[d])].set) s.model.overrides.push_back(x);
    std::vector<Override> ov = o_.overrides;
    ov.push_back({"outputs", "[]"});
    for (const auto& x : s.model.overrides) ov.push_back(parse_override(x));
    try {
      auto scene = std::make_shared<const Scene>(load_scene(scene_.file, ov, kernel_.registry()));
      // Budget: the model's size before anything heavy (the estimate `peribeam check` prints).
      BuildContext ctx = build_context(*scene, 0, false);
      ObjectFactory(kernel_.registry(), ctx).make_geometry(*scene);
      const double dofs = estimate_cost(*scene, kernel_.registry(), ctx).dofs;
      const double elapsed = seconds();
      if (dofs > double(a_.max_unknowns)) {
        s.over_budget = true;
        s.failure = "over the budget: " + format_count(dofs) + " dofs > " + std::to_string(a_.max_unknowns);
      } else if (elapsed + predicted_seconds(dofs) > a_.max_seconds) {
        s.over_budget = true;
        s.failure = "over the budget: " + fmt("%.1f", elapsed) + " s spent, ≈ " + fmt("%.1f", predicted_seconds(dofs)) +
                    " s more predicted, budget " + fmt("%g", a_.max_seconds) + " s";
      } else {
        s.dir = o_.out_dir / "accuracy" / slug_of(s.model.name);
        fs::remove_all(s.dir);
        RunOptions ro;
        ro.out_dir = s.dir;
        ro.verbosity = 0;
        ro.show_progress = false;
        ro.force = o_.force;
        const auto t0 = std::chrono::steady_clock::now();
        RunResult rr = kernel_.run(scene, ro, 0);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        s.results = std::move(rr.results);
        s.model.dofs = s.results.dofs.total;
        s.model.unknowns = s.results.dofs.unknowns_solved ? s.results.dofs.unknowns_solved : s.results.dofs.free;
        s.model.seconds = wall;
        cost_seconds_ += wall;
        ++cost_solves_;
        cost_unknowns_ += s.model.unknowns;
        max_unknowns_ = std::max(max_unknowns_, s.model.unknowns);
        largest_ = std::max(largest_, std::make_pair(double(s.model.dofs), wall));
        s.ok = true;
        for (const auto& p : a_.probes) {
          const auto it = s.results.probes.find(p);
          if (it == s.results.probes.end()) {
            s.ok = false;
            s.failure = "no probe '" + p + "' in the results";
            break;
          }
          s.model.values[p] = quantity_of(it->second, a_.quantity);
        }
      }
    } catch (const InputError& e) {
      s.failure = std::string("invalid model: ") + e.what();
    } catch (const NumericalError& e) {
      s.failure = std::string("numerical failure: ") + e.what();
    }
    if (o_.verbosity > 0) {
      if (s.ok)
        std::fprintf(stderr, "accuracy: solved %s: %zu dofs, %.2f s\n", s.model.name.c_str(), s.model.dofs, s.model.seconds);
      else std::fprintf(stderr, "accuracy: %s: %s\n", s.model.name.c_str(), s.failure.c_str());
    }
    order_.push_back(k);
    return &solved_.emplace(k, std::move(s)).first->second;
  }

  /// The estimate of model k; nullopt when a model it needs could not be solved (or, with
  /// `solve_missing` false, was not solved already).
  std::optional<Estimate> estimate(const Key& k, bool solve_missing) {
    auto get = [&](const Key& q) -> const Solved* {
      if (!valid(q)) return nullptr;
      if (!solve_missing) {
        const auto it = solved_.find(q);
        return it == solved_.end() ? nullptr : &it->second;
      }
      return solve(q);
    };
    const Solved* c = get(k);
    if (!c || !c->ok) return std::nullopt;
    Estimate e;
    e.share.assign(dims_.size(), 0);
    std::map<std::string, double> total;
    std::vector<std::map<std::string, double>> corr(dims_.size());
    for (std::size_t d = 0; d < dims_.size(); ++d) {
      Key up = k, down = k;
      ++up[d];
      --down[d];
      const Solved* u = get(up);
      if (!u || !u->ok) return std::nullopt;
      const Solved* l = get(down);
      const auto& lv = dims_[d].levels;
      const std::size_t i = static_cast<std::size_t>(k[d]);
      for (const auto& p : a_.probes) {
        const double v = c->model.values.at(p);
        const double lo = l && l->ok ? l->model.values.at(p) : 0;
        corr[d][p] = extrapolated_correction(v, lv[i].size, u->model.values.at(p), lv[i + 1].size,
                                             l && l->ok ? &lo : nullptr, i > 0 ? lv[i - 1].size : 0, dims_[d].max_order);
        total[p] += corr[d][p];
      }
    }
    e.max_error = 0;
    for (const auto& p : a_.probes) {
      const double ext = c->model.values.at(p) + total[p];
      const double scale = std::abs(ext) > 0 ? std::abs(ext) : std::numeric_limits<double>::min();
      e.extrapolated[p] = ext;
      e.error[p] = std::abs(total[p]) / scale;
      e.max_error = std::max(e.max_error, e.error[p]);
      for (std::size_t d = 0; d < dims_.size(); ++d) {
        e.share[d] = std::max(e.share[d], std::abs(corr[d][p]) / scale);
        (dims_[d].axial ? e.axial : e.section)[p] += corr[d][p] / scale;
      }
    }
    return e;
  }

  AccuracyOutcome run() {
    start_ = std::chrono::steady_clock::now();
    sections_ = static_cast<int>(std::count_if(dims_.begin(), dims_.end(), [](const auto& d) { return !d.axial; }));
    Key k(dims_.size(), 0);
    std::optional<Key> chosen;
    std::map<Key, Estimate> estimates;
    std::string stop;
    while (true) {
      const auto e = estimate(k, true);
      if (!e) {
        const Solved* c = solve(k);
        // A model that cannot be built (an axis too coarse for the scene's spans): one step richer along the axis.
        if (c && !c->ok && !c->over_budget && step_axis(k)) continue;
        stop = blocked(k);
        break;
      }
      estimates[k] = *e;
      if (o_.verbosity > 0)
        std::fprintf(stderr, "accuracy: %s: estimated error %s (target %s)\n", name_of(k).c_str(), pct(e->max_error).c_str(),
                     pct(a_.target).c_str());
      if (e->max_error <= a_.target) {
        chosen = k;
        break;
      }
      // Next: one step in the dimension with the largest share of the estimated error.
      std::size_t best = dims_.size();
      for (std::size_t d = 0; d < dims_.size(); ++d) {
        Key up = k;
        ++up[d];
        if (!valid(up)) continue;
        if (best == dims_.size() || e->share[d] > e->share[best]) best = d;
      }
      if (best == dims_.size()) {
        stop = "every dimension is at its richest level";
        break;
      }
      ++k[best];
    }
    // Blocked before a model met the target (an enrichment over the budget): the models solved so far
    // as enrichments, cheapest first, each judged with the solves it still needs, while the budget lasts.
    if (!chosen) {
      std::vector<Key> pool;
      for (const auto& q : order_)
        if (solved_.at(q).ok && !estimates.count(q)) pool.push_back(q);
      std::stable_sort(pool.begin(), pool.end(), [&](const Key& x, const Key& y) {
        return solved_.at(x).model.unknowns < solved_.at(y).model.unknowns;
      });
      for (const auto& q : pool) {
        if (seconds() > a_.max_seconds) break;
        const auto e = estimate(q, true);
        if (!e) continue;
        estimates[q] = *e;
        if (o_.verbosity > 0)
          std::fprintf(stderr, "accuracy: %s: estimated error %s (target %s)\n", name_of(q).c_str(),
                       pct(e->max_error).c_str(), pct(a_.target).c_str());
        if (e->max_error <= a_.target) {
          chosen = q;
          break;
        }
      }
    }
    // A cheaper model whose estimate the solves made so far already form, and that meets the target.
    if (chosen) {
      for (const auto& q : order_) {
        const Solved& s = solved_.at(q);
        if (!s.ok || s.model.unknowns >= solved_.at(*chosen).model.unknowns) continue;
        if (!estimates.count(q))
          if (auto e = estimate(q, false)) estimates[q] = *e;
        if (estimates.count(q) && estimates[q].max_error <= a_.target) chosen = q;
      }
    }
    return finish(chosen, estimates, stop);
  }

 private:
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

  /// Time of a model of `dofs` predicted from the largest one solved (direct solves: ≈ n^1.4).
  double predicted_seconds(double dofs) const {
    if (largest_.first <= 0) return 0;
    return largest_.second * std::pow(std::max(dofs, 1.0) / largest_.first, dofs > largest_.first ? 1.4 : 1.0);
  }

  bool step_axis(Key& k) {
    for (std::size_t d = 0; d < dims_.size(); ++d)
      if (dims_[d].axial) {
        Key up = k;
        ++up[d];
        if (!valid(up)) return false;
        k = up;
        return true;
      }
    return false;
  }

  /// Why model k's estimate could not be formed.
  std::string blocked(const Key& k) {
    const Solved* c = solve(k);
    if (c && !c->ok) return c->model.name + ": " + c->failure;
    for (std::size_t d = 0; d < dims_.size(); ++d) {
      Key up = k;
      ++up[d];
      if (!valid(up))
        return c->model.name + " is the richest level of " + dims_[d].name + ": nothing to estimate it against";
      const Solved* u = solve(up);
      if (u && !u->ok) return u->model.name + " (to estimate " + c->model.name + "): " + u->failure;
    }
    return "no estimate";
  }

  AccuracyOutcome finish(const std::optional<Key>& chosen, const std::map<Key, Estimate>& estimates,
                         const std::string& stop) {
    AccuracyResult acc;
    acc.target = a_.target;
    acc.probes = a_.probes;
    acc.quantity = a_.quantity;
    acc.budget_unknowns = a_.max_unknowns;
    acc.budget_seconds = a_.max_seconds;
    // The model reported: the chosen one, else the one with the smallest estimate.
    std::optional<Key> reported = chosen;
    if (!reported)
      for (const auto& [q, e] : estimates)
        if (!reported || e.max_error < estimates.at(*reported).max_error) reported = q;
    for (const auto& q : order_) {
      const Solved& s = solved_.at(q);
      AccuracyModel m = s.model;
      if (const auto it = estimates.find(q); it != estimates.end()) {
        m.estimated_error = it->second.max_error;
        m.estimated_errors = it->second.error;
        m.section_part = it->second.section;
        m.axial_part = it->second.axial;
      }
      if (!s.ok) m.status = s.over_budget ? "over budget: " + s.failure : "failed: " + s.failure;
      else if (chosen && q == *chosen) m.status = "chosen";
      else if (m.estimated_error && *m.estimated_error <= a_.target) m.status = "meets the target, not the cheapest";
      else if (m.estimated_error) m.status = "rejected: estimate above the target";
      else m.status = "enrichment";
      acc.models.push_back(m);
    }
    const std::string budget = std::to_string(a_.max_unknowns) + " unknowns, " + fmt("%g", a_.max_seconds) + " s";
    const std::string cost_text = std::to_string(cost_solves_) + " solves, " + fmt("%.1f", cost_seconds_) + " s";
    AccuracyOutcome out;
    if (!reported) {
      acc.message = "target error " + pct(a_.target) + " not met within the budget (" + budget +
                    "): no estimate could be formed (" + stop + "); " + cost_text;
      acc.met = false;
      const fs::path f = o_.out_dir / "results.json";
      Results r;
      r.scene = scene_.file.string();
      r.title = scene_.title;
      r.status = "target_not_met";
      r.analysis = scene_.analysis.type;
      fill_cost(acc);
      r.accuracy = acc;
      fs::create_directories(o_.out_dir);
      write_file_atomic(f, nlohmann::json(r).dump(2) + "\n");
      out.results = std::move(r);
      out.message = acc.message;
      return out;
    }
    const Solved& s = solved_.at(*reported);
    const Estimate& e = estimates.at(*reported);
    acc.met = chosen.has_value();
    acc.chosen = s.model.name;
    acc.estimated_errors = e.error;
    acc.extrapolated = e.extrapolated;
    std::string per_probe;
    for (const auto& p : a_.probes) per_probe += (per_probe.empty() ? "" : ", ") + p + " " + pct(e.error.at(p));
    const std::string what = s.model.name + " (" + std::to_string(s.model.unknowns) + " unknowns), estimated error " +
                             pct(e.max_error) + " (" + per_probe + ")";
    // Results: the chosen model's run, again with the scene's outputs when it has any.
    Results r;
    if (scene_.outputs.empty() || !acc.met) {
      r = s.results;
      acc.reused_solve = true;
      std::error_code ec;
      fs::copy_file(s.dir / "scene.resolved.yaml", o_.out_dir / "scene.resolved.yaml", fs::copy_options::overwrite_existing,
                    ec);
    } else {
      std::vector<Override> ov = o_.overrides;
      for (const auto& x : s.model.overrides) ov.push_back(parse_override(x));
      auto scene = std::make_shared<const Scene>(load_scene(scene_.file, ov, kernel_.registry()));
      RunOptions ro;
      ro.out_dir = o_.out_dir;
      ro.verbosity = 0;
      ro.show_progress = false;
      ro.force = o_.force;
      const auto t0 = std::chrono::steady_clock::now();
      r = kernel_.run(scene, ro, 0).results;
      cost_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ++cost_solves_;
      cost_unknowns_ += s.model.unknowns;
    }
    fill_cost(acc);
    const std::string cost_line = std::to_string(cost_solves_) + " solves, " + fmt("%.1f", cost_seconds_) + " s, " +
                                  std::to_string(cost_unknowns_) + " unknowns in all";
    acc.message = acc.met ? "target error " + pct(a_.target) + " met: " + what + "; " + cost_line
                          : "target error " + pct(a_.target) + " not met within the budget (" + budget + "; " + stop +
                                "): the best estimate is " + what + "; " + cost_line;
    r.accuracy = acc;
    r.scene = scene_.file.string();
    r.overrides.clear();
    for (const auto& x : o_.overrides) r.overrides.push_back(x.path + "=" + x.value);
    for (const auto& x : s.model.overrides) r.overrides.push_back(x);
    write_file_atomic(o_.out_dir / "results.json", nlohmann::json(r).dump(2) + "\n");
    out.results = std::move(r);
    out.met = acc.met;
    out.message = acc.message;
    return out;
  }

  void fill_cost(AccuracyResult& acc) const {
    acc.cost_seconds = cost_seconds_;
    acc.cost_solves = cost_solves_;
    acc.cost_unknowns = cost_unknowns_;
    acc.max_unknowns = max_unknowns_;
  }

  const Kernel& kernel_;
  const Scene& scene_;
  const AccuracyOptions& o_;
  const AccuracyRequest& a_;
  std::vector<AccuracyDimension> dims_;
  int sections_ = 0;
  std::map<Key, Solved> solved_;
  std::vector<Key> order_;  ///< models in the order tried
  std::chrono::steady_clock::time_point start_;
  double cost_seconds_ = 0;
  std::size_t cost_solves_ = 0, cost_unknowns_ = 0, max_unknowns_ = 0;
  std::pair<double, double> largest_{0, 0};  ///< dofs and seconds of the largest model solved
};

}  // namespace

double extrapolated_correction(double u, double h, double up, double h_up, const double* down, double h_down,
                               double max_order) {
  const double kMaxOrder = std::max(max_order, kMinOrder);
  const double d1 = up - u;
  double q = kAssumedOrder;
  if (down && h_down > h && h > h_up && (u - *down) * d1 > 0) {
    // (h^q − h_up^q)/(h_down^q − h^q) falls with q: bisection for the observed ratio of differences.
    const double ratio = d1 / (u - *down);
    auto f = [&](double x) { return (std::pow(h, x) - std::pow(h_up, x)) / (std::pow(h_down, x) - std::pow(h, x)); };
    if (ratio >= f(kMinOrder)) q = kMinOrder;
    else if (ratio <= f(kMaxOrder)) q = kMaxOrder;
    else {
      double lo = kMinOrder, hi = kMaxOrder;
      for (int it = 0; it < 100; ++it) {
        const double mid = 0.5 * (lo + hi);
        (f(mid) > ratio ? lo : hi) = mid;
      }
      q = 0.5 * (lo + hi);
    }
  }
  const double hq = std::pow(h, q), uq = std::pow(h_up, q);
  return d1 * hq / (hq - uq);
}

std::vector<AccuracyDimension> accuracy_dimensions(const Scene& scene) {
  std::vector<AccuracyDimension> sections, expansions, axes;
  std::set<std::string> le_sections;
  for (const auto& body : scene.bodies) {
    if (body.type != "cuf_beam") continue;
    const std::string path = "bodies." + body.name;
    auto region = [&](const ParamSet& expansion, const std::string& section, const std::string& at,
                      const std::string& name) {
      if (expansion.type == "taylor") expansions.push_back(taylor_dimension(name, at, expansion));
      else if (le_sections.insert(section).second)
        if (const ParamSet* s = find_entry(scene.sections, section)) sections.push_back(section_dimension(*s));
    };
    region(body.object("expansion"), body.string("section"), path + ".expansion", "expansion of " + body.name);
    if (body.has("kinematics")) {
      const auto& spans = body.objects("kinematics");
      for (std::size_t k = 0; k < spans.size(); ++k) {
        const ParamSet& span = *spans[k];
        const std::string section = span.has("section") ? span.string("section") : body.string("section");
        region(span.object("expansion"), section, path + ".kinematics." + std::to_string(k) + ".expansion",
               "expansion of " + body.name + " on [" + fmt("%g", span.real("from")) + ", " + fmt("%g", span.real("to")) +
                   "]");
      }
    }
    if (auto a = axis_dimension(body)) axes.push_back(*a);
  }
  std::vector<AccuracyDimension> out;
  for (auto* list : {&sections, &expansions, &axes})
    for (auto& d : *list)
      if (!d.levels.empty()) out.push_back(std::move(d));
  return out;
}

AccuracyOutcome run_to_target(const Kernel& kernel, const Scene& scene, const AccuracyOptions& options) {
  if (!scene.accuracy) throw InputError("the scene asks for no target error");
  const AccuracyRequest& a = *scene.accuracy;
  if (scene.analysis.type != "linear_static")
    throw InputError(a.where,
                     "accuracy: the target error is judged on probe displacements of a linear_static analysis; "
                     "the scene's analysis is " +
                         scene.analysis.type);
  auto dims = accuracy_dimensions(scene);
  if (dims.empty()) throw InputError(a.where, "accuracy: the scene has no cuf_beam body whose model could be refined");
  prepare_output_dir(options.out_dir);
  Walk walk(kernel, scene, options, std::move(dims));
  return walk.run();
}

}  // namespace peribeam
