ember_test(test_dem_verification SOURCES contact_tests.cpp heat_tests.cpp neighbour_tests.cpp
           LIBS ember_dem)
