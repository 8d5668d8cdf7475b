forcesync_test(diagrams_tests DEPS forcesync_rigs forcesync_fused_reference forcesync_test_support
               forcesync_test_directory)
