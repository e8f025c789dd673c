a3syn_add_test(a3syn_core_tests
  SOURCES math_test.cpp file_io_test.cpp serial_worker_test.cpp format_test.cpp median_test.cpp
  LIBS a3syn_core)
