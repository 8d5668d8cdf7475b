#pragma once

// A UDP port for tests that start a peer on loopback (tests/support/free_udp_port.cc).

#include <cstdint>

namespace forcesync::test {

/// A UDP port on 127.0.0.1 that was free a moment ago: bound to port 0, read back, released, so
/// that the code under test (an emulator, a master, a transport) binds it next. Throws
/// std::runtime_error naming the call and the reason if the socket cannot be made or bound.
std::uint16_t FreeUdpPort();

}  // namespace forcesync::test
