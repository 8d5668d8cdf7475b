# The maxon EPOS2 drive (CiA 402 + EPOS2 firmware specification), master side only; its node
# emulator is emulation/devices/ (forcesync_emulation_devices).
forcesync_library(forcesync_hardware_epos2 DEPS forcesync_hardware_canopen)
