forcesync_test(apps_tests DEPS forcesync_diagrams LABELS cli)
