ember_test(test_core SOURCES batch_means_tests.cpp block_queue_tests.cpp LIBS ember_core)
