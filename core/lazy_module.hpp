#pragma once
/// A shared module (a CMake MODULE library such as libperibeam_vtk.so) opened with dlopen the first
/// time one of its functions is needed, so that a run pays for heavy libraries (VTK, gmsh) only
/// when its scene uses them (docs/architecture.md, "Modules").
#include <mutex>
#include <string>
#include <vector>

namespace peribeam {

/// One module file, found in modules_search_path() and opened once (never closed: objects and
/// exceptions made by its code may outlive any caller). Thread-safe.
class LazyModule {
 public:
  /// `file` is the module's file name ("libperibeam_vtk.so"); `what` says what it provides, for
  /// the error message ("figures and .vtu files").
  LazyModule(std::string file, std::string what);
  LazyModule(const LazyModule&) = delete;
  LazyModule& operator=(const LazyModule&) = delete;

  /// The address of the C symbol `name` of the module, opening the module on the first call.
  /// Throws InputError naming the folders searched when the module or the symbol is missing.
  void* symbol(const char* name);
  /// True once the module has been opened by this process (tests, --verbose).
  bool loaded() const;

 private:
  std::string file_, what_;
  mutable std::mutex mutex_;
  void* handle_ = nullptr;
};

/// Folders searched for modules, in order: $PERIBEAM_MODULE_DIR (when set), the executable's folder
/// joined with ../lib/peribeam (an installed tree: bin/peribeam, lib/peribeam/*.so), the executable's
/// own folder, and the build tree's module folder (for the test programs of a build).
std::vector<std::string> modules_search_path();

}  // namespace peribeam
