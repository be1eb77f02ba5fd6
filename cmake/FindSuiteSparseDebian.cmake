# Debian 12 ships SuiteSparse 5.12 without CMake package files: locate CHOLMOD and UMFPACK
# (and what they link) and expose them as the imported target SuiteSparse::SuiteSparse.
find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
foreach(lib cholmod umfpack amd colamd camd ccolamd suitesparseconfig)
  find_library(SUITESPARSE_${lib}_LIBRARY ${lib})
  list(APPEND SUITESPARSE_LIBRARIES_FOUND SUITESPARSE_${lib}_LIBRARY)
endforeach()
find_package(BLAS REQUIRED)
find_package(LAPACK REQUIRED)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SuiteSparseDebian REQUIRED_VARS SUITESPARSE_INCLUDE_DIR
  SUITESPARSE_cholmod_LIBRARY SUITESPARSE_umfpack_LIBRARY SUITESPARSE_suitesparseconfig_LIBRARY)
if(SuiteSparseDebian_FOUND AND NOT TARGET SuiteSparse::SuiteSparse)
  add_library(SuiteSparse::SuiteSparse INTERFACE IMPORTED)
  set_target_properties(SuiteSparse::SuiteSparse PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${SUITESPARSE_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${SUITESPARSE_umfpack_LIBRARY};${SUITESPARSE_cholmod_LIBRARY};${SUITESPARSE_amd_LIBRARY};${SUITESPARSE_colamd_LIBRARY};${SUITESPARSE_camd_LIBRARY};${SUITESPARSE_ccolamd_LIBRARY};${SUITESPARSE_suitesparseconfig_LIBRARY};${LAPACK_LIBRARIES};${BLAS_LIBRARIES}")
endif()
