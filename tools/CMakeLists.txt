# VTK stays in this folder's .cpp files: vtu_writer.cpp (files) and figures.cpp (the offscreen renderer).
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOImage FiltersCore FiltersGeneral
             FiltersGeometry FiltersModeling RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation
             InteractionStyle ChartsCore ViewsContext2D RenderingContext2D RenderingContextOpenGL2)
add_library(peribeam_vtk STATIC vtu_writer.cpp figures.cpp offscreen_display.cpp outputs.cpp)
target_include_directories(peribeam_vtk PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(peribeam_vtk PUBLIC peribeam_core PRIVATE ${VTK_LIBRARIES})
# Object factories (OpenGL2 render window, FreeType text, context 2D) must be registered.
vtk_module_autoinit(TARGETS peribeam_vtk MODULES ${VTK_LIBRARIES})

add_executable(peribeam main.cpp table.cpp bench.cpp)
target_link_libraries(peribeam PRIVATE peribeam_plugins peribeam_vtk peribeam_core yaml-cpp)
