#include "core/process_ranks.hpp"

#include <cstdlib>
#include <string>
#include <utility>

namespace peribeam {

namespace {

/// The integer an environment variable holds, or −1 when it is unset or not a whole number.
int env_int(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return -1;
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  return (*end == '\0' && x >= 0 && x < (1L << 30)) ? static_cast<int>(x) : -1;
}

LaunchRanks read_launch() {
  for (const auto& [rank, size] :
       {std::pair{"OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE"}, std::pair{"PMI_RANK", "PMI_SIZE"}}) {
    const int r = env_int(rank), s = env_int(size);
    if (r >= 0 && s >= 1 && r < s) return {r, s};
  }
  return {};
}

}  // namespace

const LaunchRanks& launch_ranks() {
  static const LaunchRanks ranks = read_launch();
  return ranks;
}

}  // namespace peribeam
