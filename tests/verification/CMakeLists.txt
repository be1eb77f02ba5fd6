# Physics against closed forms and independent solvers; one line per suite.
peribeam_test(verification_core verification core/test_spring_chain.cpp)
peribeam_test(verification_cuf_beam verification cuf_beam/test_beam_theory.cpp cuf_beam/test_ibeam.cpp cuf_beam/test_ibeam_ccx.cpp)
peribeam_test(verification_pd verification pd/test_pd_bar.cpp)
target_link_libraries(verification_pd PRIVATE peribeam_osb_pd)
peribeam_test(verification_pd_cantilever verification pd/test_pd_cantilever.cpp)
target_link_libraries(verification_pd_cantilever PRIVATE peribeam_osb_pd)
peribeam_test(verification_coupling verification coupling/test_patch.cpp)
