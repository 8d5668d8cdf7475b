find_package(PNG REQUIRED)  # the tests decode the PNGs the renderer writes
forcesync_test(analysis_tests DEPS forcesync_analysis forcesync_test_support forcesync_test_directory
  PNG::PNG)
