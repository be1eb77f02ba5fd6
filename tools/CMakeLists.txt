# VTK stays in this folder's .cpp files (vtu_writer.cpp; the renderer later).
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
add_library(peribeam_vtk STATIC vtu_writer.cpp)
target_include_directories(peribeam_vtk PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(peribeam_vtk PUBLIC peribeam_core PRIVATE ${VTK_LIBRARIES})

add_executable(peribeam main.cpp table.cpp)
target_link_libraries(peribeam PRIVATE peribeam_plugins peribeam_vtk peribeam_core)
