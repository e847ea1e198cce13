ember_test(test_cfd SOURCES gradient_tests.cpp linear_solver_tests.cpp boundary_tests.cpp
                  turbulence_tests.cpp
           LIBS ember_cfd)
