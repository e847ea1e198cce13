ember_test(test_config SOURCES test_load_case.cpp test_schema.cpp LIBS ember_config)
