#pragma once
/// The VTK implementations behind RenderBackend (render_backend.hpp), compiled into
/// libperibeam_vtk.so only: vtu_writer.cpp and figures.cpp define them, vtk_module.cpp hands them
/// out. Callers use the forwarding functions of vtu_writer.hpp and figures.hpp instead.
#include <filesystem>
#include <vector>

#include "render/figures.hpp"
#include "render/vtu_writer.hpp"

namespace peribeam::vtk {

/// write_vtu (vtu_writer.hpp) through vtkXMLUnstructuredGridWriter.
void write_vtu(const std::filesystem::path& path, const VtuGrid& grid);
/// read_vtu (vtu_writer.hpp) through vtkXMLUnstructuredGridReader.
VtuGrid read_vtu(const std::filesystem::path& path);
/// render_deformed (figures.hpp); the caller has made a display available (ensure_display).
void render_deformed(const std::vector<FigureBody>& bodies, const DeformedView& view, const FigureStyle& style,
                     const std::filesystem::path& png);
/// render_section (figures.hpp); the caller has made a display available.
void render_section(const std::vector<FigureBody>& bodies, const SectionView& view, const FigureStyle& style,
                    const std::filesystem::path& png);
/// render_line_plot (figures.hpp); the caller has made a display available.
void render_line_plot(const LinePlot& plot, const FigureStyle& style, const std::filesystem::path& png);
/// read_png (figures.hpp) through vtkPNGReader.
PngImage read_png(const std::filesystem::path& png);

}  // namespace peribeam::vtk
