# Physics against closed forms and independent solvers; one line per suite.
peribeam_test(verification_core verification core/test_spring_chain.cpp)
