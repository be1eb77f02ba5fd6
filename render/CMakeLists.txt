# peribeam_render: .vtu/.pvd files, offscreen figures and the private Xvfb they need. VTK stays in
# these .cpp files; the headers speak std and Eigen only.
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOImage FiltersCore FiltersGeneral
             FiltersGeometry FiltersModeling RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation
             InteractionStyle ChartsCore ViewsContext2D RenderingContext2D RenderingContextOpenGL2)
add_library(peribeam_render STATIC vtu_writer.cpp figures.cpp offscreen_display.cpp)
target_include_directories(peribeam_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(peribeam_render PUBLIC peribeam_core PRIVATE ${VTK_LIBRARIES})
# Object factories (OpenGL2 render window, FreeType text, context 2D) must be registered.
vtk_module_autoinit(TARGETS peribeam_render MODULES ${VTK_LIBRARIES})
