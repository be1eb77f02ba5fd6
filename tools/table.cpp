#include "tools/table.hpp"

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/results.hpp"

namespace peribeam {

namespace {

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  if (!in) throw InputError("cannot read '" + p.string() + "'");
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw InputError(p.string() + ": not valid JSON (" + e.what() + ")");
  }
}

std::string fmt(double v, int digits = 4) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

std::string make_table(const TableOptions& o) {
  nlohmann::json ref = o.reference.empty() ? nlohmann::json::object() : read_json(o.reference);
  struct Row {
    std::string model, key;
    long fe = 0, pd = 0;
    double a = 0, b = 0, seconds = 0;
    bool has_ref = false;
    double ra = 0, rb = 0;
  };
  std::vector<Row> rows;
  for (const auto& run : o.runs) {
    const auto file = std::filesystem::is_directory(run) ? run / "results.json" : run;
    const Results r = read_results(file);
    Row row;
    row.key = std::filesystem::path(r.scene).stem().string();
    row.model = r.title.empty() ? row.key : r.title;
    for (const auto& [name, b] : r.bodies) (b.discretization == "particles" ? row.pd : row.fe) += static_cast<long>(b.dofs);
    for (const auto& [probe, value] : {std::pair{o.probe_a, &row.a}, std::pair{o.probe_b, &row.b}}) {
      auto it = r.probes.find(probe);
      if (it == r.probes.end()) throw InputError(file.string() + ": no probe '" + probe + "'");
      *value = -it->second.displacement[2];
    }
    row.seconds = r.stage_seconds("total");
    if (ref.contains("rows") && ref["rows"].contains(row.key)) {
      const auto& s = ref["rows"][row.key];
      row.has_ref = true;
      row.ra = s["A"].get<double>();
      row.rb = s["B"].get<double>();
      row.model = s.value("model", row.model);
    }
    rows.push_back(row);
  }
  std::ostringstream md, csv;
  md << "| model | FE DOFs | PD DOFs | −u_z(" << o.probe_a << ") [mm] | −u_z(" << o.probe_b
     << ") [mm] | seed −u_z(A) | seed −u_z(B) | wall time [s] |\n|---|---:|---:|---:|---:|---:|---:|---:|\n";
  csv << "model,scene,fe_dofs,pd_dofs,minus_uz_a,minus_uz_b,seed_minus_uz_a,seed_minus_uz_b,seconds\n";
  for (const auto& r : rows) {
    md << "| " << r.model << " | " << r.fe << " | " << (r.pd ? std::to_string(r.pd) : "-") << " | " << fmt(r.a) << " | "
       << fmt(r.b) << " | " << (r.has_ref ? fmt(r.ra, 3) : "-") << " | " << (r.has_ref ? fmt(r.rb, 3) : "-") << " | "
       << fmt(r.seconds, 2) << " |\n";
    csv << '"' << r.model << "\"," << r.key << ',' << r.fe << ',' << r.pd << ',' << fmt(r.a, 6) << ',' << fmt(r.b, 6) << ','
        << (r.has_ref ? fmt(r.ra, 3) : "") << ',' << (r.has_ref ? fmt(r.rb, 3) : "") << ',' << fmt(r.seconds, 3) << "\n";
  }
  if (ref.contains("source")) md << "\nSeed values: " << ref["source"].get<std::string>() << "\n";
  if (!o.csv.empty()) write_file_atomic(o.csv, csv.str());
  return md.str();
}

}  // namespace peribeam
