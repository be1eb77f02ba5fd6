// Benchmark: shipped I-beam scenes from scene file to results.json, through the same
// Kernel the `peribeam` command uses. Prints the median of several runs per stage, the assembly
// time per element and the DOFs. Usage: bench_cuf_beam [repeats] [scene...]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/kernel.hpp"
#include "plugins/builtin.hpp"

using namespace peribeam;

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
  std::vector<std::string> scenes;
  for (int i = 2; i < argc; ++i) scenes.push_back(argv[i]);
  const std::filesystem::path share = std::filesystem::path(PERIBEAM_SOURCE_DIR) / "share/scenes";
  if (scenes.empty())
    for (const char* s : {"ibeam_te1.yaml", "ibeam_te2.yaml", "ibeam_te3.yaml", "ibeam_te4.yaml", "ibeam_l9.yaml"})
      scenes.push_back((share / s).string());
  Kernel kernel;
  register_builtin_plugins(kernel.registry());
  const auto out = std::filesystem::temp_directory_path() / "peribeam_bench_cuf";
  std::printf("%-16s %7s %9s %9s %9s %9s %9s %9s %9s %11s\n", "scene", "dofs", "total[s]", "parse", "geometry", "build",
              "assemble", "solve", "output", "asm/elem[us]");
  for (const auto& file : scenes) {
    std::map<std::string, std::vector<double>> t;
    long dofs = 0;
    for (int r = 0; r < repeats; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      auto scene = kernel.load(file, {});
      const double parse = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      RunOptions o;
      o.out_dir = out;
      o.verbosity = 0;
      auto res = kernel.run(scene, o, parse).results;
      for (const auto& [k, v] : res.stages_seconds) t[k].push_back(v);
      t["per_element"].push_back(res.assembly.fill_seconds / std::max<double>(1, double(res.assembly.elements)));
      dofs = static_cast<long>(res.dofs.total);
    }
    auto med = [&](const char* k) {
      auto v = t[k];
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    std::printf("%-16s %7ld %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f %11.2f\n", std::filesystem::path(file).stem().c_str(),
                dofs, med("total"), med("parse"), med("geometry"), med("build"), med("constrain") + med("assemble"),
                med("solve"), med("output"), 1e6 * med("per_element"));
  }
  std::filesystem::remove_all(out);
  return 0;
}
