ember_test(test_cfd_verification
           SOURCES scalar_tests.cpp flow_tests.cpp cavity_tests.cpp turbulence_tests.cpp
                   energy_tests.cpp cylinder_tests.cpp
           LIBS ember_cfd)
