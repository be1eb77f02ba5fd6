#pragma once
/// The VTK half of the render library, behind a table of plain functions. VTK's ~100 shared
/// libraries load only when a run first writes a .vtu or draws a figure: the functions of
/// vtu_writer.hpp and figures.hpp forward through render_backend(), which opens
/// libperibeam_vtk.so (LazyModule) on first use. The module fills the table in vtk_module.cpp.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "render/figures.hpp"
#include "render/vtu_writer.hpp"

namespace peribeam {

/// What the VTK module implements (the declarations in vtu_writer.hpp and figures.hpp say what
/// each does). `size` guards against a module of another build.
struct RenderBackend {
  std::size_t size = sizeof(RenderBackend);
  void (*write_vtu)(const std::filesystem::path&, const VtuGrid&) = nullptr;
  VtuGrid (*read_vtu)(const std::filesystem::path&) = nullptr;
  void (*render_deformed)(const std::vector<FigureBody>&, const DeformedView&, const FigureStyle&,
                          const std::filesystem::path&) = nullptr;
  void (*render_section)(const std::vector<FigureBody>&, const SectionView&, const FigureStyle&,
                         const std::filesystem::path&) = nullptr;
  void (*render_line_plot)(const LinePlot&, const FigureStyle&, const std::filesystem::path&) = nullptr;
  PngImage (*read_png)(const std::filesystem::path&) = nullptr;
};

/// Name of the module's entry point: `extern "C" const RenderBackend* peribeam_render_backend()`.
inline constexpr const char* kRenderBackendEntry = "peribeam_render_backend";
/// File name of the module.
inline constexpr const char* kRenderModuleFile = "libperibeam_vtk.so";

/// The module's table, opening libperibeam_vtk.so on the first call. Throws InputError when the
/// module cannot be loaded.
const RenderBackend& render_backend();
/// True once this process has loaded the VTK module (tests: a run without figures must not).
bool render_module_loaded();

}  // namespace peribeam
