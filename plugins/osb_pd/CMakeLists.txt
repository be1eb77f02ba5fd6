# Peridynamic bodies: kernels (pd_kernels) apart from the Body class (pd_body) and the registration.
add_library(peribeam_osb_pd STATIC pd_kernels.cpp pd_body.cpp osb_pd.cpp)
target_link_libraries(peribeam_osb_pd PUBLIC peribeam_core peribeam_geometry PRIVATE OpenMP::OpenMP_CXX)
