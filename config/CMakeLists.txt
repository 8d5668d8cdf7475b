# config/: the key system — keys declared once (their parsers, ranges, help and when they apply),
# the one parser of numbers, booleans, durations and enumerations, the YAML reader every command
# reads its files with, and the resolution of a command's --config/--set/flags. Depends on nothing
# of forcesync's, so that the drivers' rig file, the emulator and the controller share it.
forcesync_library(forcesync_config PRIVATE_DEPS yaml-cpp)
