# hardware/netft: ATI Net F/T over UDP (the RDT protocol): the client (the box emulator is
# emulation/devices/). C++ standard library and POSIX only.
forcesync_library(forcesync_hardware_netft)
