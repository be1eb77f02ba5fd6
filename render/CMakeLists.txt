# Rendering in two halves. peribeam_render (static, linked by everything that writes files or
# figures) holds the plain half: the forwarding functions of vtu_writer.hpp and figures.hpp, .pvd
# files and the private Xvfb. peribeam_vtk is a module (libperibeam_vtk.so) holding every VTK call;
# render_backend.cpp opens it on first use, so a run without figures or .vtu never loads VTK.
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOImage FiltersCore FiltersGeneral
             FiltersGeometry FiltersModeling RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation
             InteractionStyle ChartsCore ViewsContext2D RenderingContext2D RenderingContextOpenGL2)
peribeam_module(peribeam_vtk vtu_writer.cpp figures.cpp vtk_module.cpp)
target_link_libraries(peribeam_vtk PRIVATE peribeam_core ${VTK_LIBRARIES})
# Object factories (OpenGL2 render window, FreeType text, context 2D) must be registered.
vtk_module_autoinit(TARGETS peribeam_vtk MODULES ${VTK_LIBRARIES})

add_library(peribeam_render STATIC render_backend.cpp offscreen_display.cpp)
target_include_directories(peribeam_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(peribeam_render PUBLIC peribeam_core)
add_dependencies(peribeam_render peribeam_vtk)
