# Spectra (Debian libspectra-dev) is header-only: its Lanczos solver sits in modal.cpp alone.
find_path(SPECTRA_INCLUDE_DIR Spectra/SymGEigsShiftSolver.h REQUIRED)
add_library(peribeam_modal STATIC modal.cpp)
target_include_directories(peribeam_modal PRIVATE ${SPECTRA_INCLUDE_DIR})
target_link_libraries(peribeam_modal PUBLIC peribeam_core)
