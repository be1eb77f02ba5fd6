#pragma once
/// The gmsh half of section meshing, behind a table of plain functions. gmsh and OpenCASCADE
/// (~80 shared libraries, ~0.15 s to load) load only when a scene first meshes a section: the
/// meshing functions of section_gmsh.hpp forward through gmsh_backend(), which opens
/// libperibeam_gmsh.so (LazyModule) on first use. The module, gmsh_mesher.cpp, fills the table.
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "geometry/section_gmsh.hpp"

namespace peribeam {

/// What the gmsh module implements (section_gmsh.hpp says what each does). `size` guards against
/// a module of another build.
struct GmshBackend {
  std::size_t size = sizeof(GmshBackend);
  SectionMesh (*mesh_blocks)(const BlockLayout&, int order, bool verbose) = nullptr;
  SectionMesh (*mesh_outlines)(const std::vector<OutlinePart>&, const std::map<std::string, std::vector<std::string>>&,
                               double element_size, int order, bool verbose) = nullptr;
  SectionMesh (*import_section)(const std::filesystem::path&, const ImportOptions&) = nullptr;
};

/// Name of the module's entry point: `extern "C" const GmshBackend* peribeam_gmsh_backend()`.
inline constexpr const char* kGmshBackendEntry = "peribeam_gmsh_backend";
/// File name of the module.
inline constexpr const char* kGmshModuleFile = "libperibeam_gmsh.so";

/// The module's table, opening libperibeam_gmsh.so on the first call. Throws InputError when the
/// module cannot be loaded.
const GmshBackend& gmsh_backend();
/// True once this process has loaded the gmsh module.
bool gmsh_module_loaded();

}  // namespace peribeam
