ember_test(test_cfd_verification
           SOURCES scalar_tests.cpp flow_tests.cpp cavity_tests.cpp
           LIBS ember_cfd)
