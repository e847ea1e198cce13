ember_test(test_coupling SOURCES cell_locator_tests.cpp void_fraction_tests.cpp
           particle_gas_tests.cpp tube_bins_tests.cpp smoothing_tests.cpp LIBS ember_coupling ember_mesh)
