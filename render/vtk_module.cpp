// Entry point of libperibeam_vtk.so: the table of VTK implementations that render_backend.cpp
// opens on first use.
#include "render/render_backend.hpp"
#include "render/vtk_render.hpp"

extern "C" __attribute__((visibility("default"))) const peribeam::RenderBackend* peribeam_render_backend() {
  static const peribeam::RenderBackend table = [] {
    peribeam::RenderBackend t;
    t.write_vtu = &peribeam::vtk::write_vtu;
    t.read_vtu = &peribeam::vtk::read_vtu;
    t.render_deformed = &peribeam::vtk::render_deformed;
    t.render_section = &peribeam::vtk::render_section;
    t.render_line_plot = &peribeam::vtk::render_line_plot;
    t.read_png = &peribeam::vtk::read_png;
    return t;
  }();
  return &table;
}
