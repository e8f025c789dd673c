a3syn_add_test(a3syn_optim_tests
  SOURCES gradient_test.cpp fit_test.cpp asset_fit_test.cpp
  LIBS a3syn_optim a3syn_asset)
