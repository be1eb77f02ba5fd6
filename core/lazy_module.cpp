#include "core/lazy_module.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "core/error.hpp"

#ifndef PERIBEAM_BUILD_MODULE_DIR
#define PERIBEAM_BUILD_MODULE_DIR ""
#endif

namespace peribeam {

std::vector<std::string> modules_search_path() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("PERIBEAM_MODULE_DIR"); env && *env) dirs.emplace_back(env);
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    dirs.push_back((exe.parent_path().parent_path() / "lib" / "peribeam").string());
    dirs.push_back(exe.parent_path().string());
  }
  if (*PERIBEAM_BUILD_MODULE_DIR) dirs.emplace_back(PERIBEAM_BUILD_MODULE_DIR);
  return dirs;
}

LazyModule::LazyModule(std::string file, std::string what) : file_(std::move(file)), what_(std::move(what)) {}

void* LazyModule::symbol(const char* name) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!handle_) {
    std::string searched, last_error;
    for (const auto& dir : modules_search_path()) {
      const std::filesystem::path path = std::filesystem::path(dir) / file_;
      searched += (searched.empty() ? "" : ", ") + dir;
      std::error_code ec;
      if (!std::filesystem::exists(path, ec)) continue;
      // RTLD_LOCAL: the module's own copies of core code stay private to it; RTLD_NOW: a broken
      // installation fails here, with dlopen's message, not in the middle of a run.
      handle_ = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (handle_) break;
      last_error = dlerror();
    }
    if (!handle_)
      throw InputError(
          "cannot load " + file_ + ", which provides " + what_ +
          (last_error.empty() ? " (not found in: " + searched + "; set PERIBEAM_MODULE_DIR)" : ": " + last_error));
  }
  dlerror();
  void* address = dlsym(handle_, name);
  if (!address) throw InputError(file_ + " has no symbol " + name + " (a module of another build?)");
  return address;
}

bool LazyModule::loaded() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return handle_ != nullptr;
}

}  // namespace peribeam
