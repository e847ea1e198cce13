ember_test(test_coupling_verification SOURCES coupled_tests.cpp LIBS ember_coupling ember_mesh
           ember_dem)
