#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace forcesync::hardware::can {

/// Which transport a CAN URI names.
enum class CanScheme { kSocketCan, kSlcan, kCannelloni };

/// A parsed CAN URI (see OpenCanTransport). Grammar:
///
///     socketcan:IFACE                                  IFACE: 1..15 characters, no '/', ':', '?'
///     slcan:DEVICE[?bitrate=N][&tty_baud=B]            N: 10000 20000 50000 100000 125000
///                                                         250000 500000 800000 1000000 (S0..S8),
///                                                         default 1000000; B: tty line speed,
///                                                         default: leave it as it is
///     cannelloni:HOST:PORT[?local=L][&batch=on|off][&accept=peer|host]
///                                                      HOST: numeric IPv4; PORT: 1..65535;
///                                                         L: local UDP port, 0..65535 (0: any
///                                                         free one), default PORT; batch:
///                                                         pack frames until Flush() (default
///                                                         off); accept: take datagrams from
///                                                         HOST:PORT only (peer, the default) or
///                                                         from HOST on any source port (host)
///
/// Query keys are `key=value` pairs joined by '&'; a key may appear once.
struct CanUri {
  CanScheme scheme = CanScheme::kSocketCan;
  std::string text;                 ///< the URI as given
  std::string device;               ///< socketcan: interface name; slcan: tty path
  std::uint32_t bitrate = 1000000;  ///< slcan: CAN bitrate [bit/s]
  std::uint32_t tty_baud = 0;       ///< slcan: tty line speed [baud], 0 = unchanged
  std::string host;                 ///< cannelloni: remote IPv4 address, dotted decimal
  std::uint16_t port = 0;           ///< cannelloni: remote UDP port
  std::uint16_t local_port = 0;     ///< cannelloni: local UDP port (0: chosen by the kernel)
  bool batch = false;               ///< cannelloni: pack frames into one datagram until Flush()
  /// cannelloni: accept=host — datagrams from `host` on any source port, not only from `port`.
  bool accept_any_source_port = false;
};

/// Parses `uri`. Throws std::invalid_argument naming the URI, what is wrong and what is allowed
/// (unknown scheme, missing device/interface/host/port, bad port, unknown or repeated query key,
/// bitrate not one of S0..S8, host not a numeric IPv4 address).
CanUri ParseCanUri(std::string_view uri);

/// The slcan setup command digit for `bitrate` ('0'..'8' for S0..S8), or 0 if it has none.
char SlcanBitrateCode(std::uint32_t bitrate);
/// The bitrate of setup command digit `code` ('0'..'8'), or 0.
std::uint32_t SlcanBitrateOfCode(char code);
/// "10000 (S0), 20000 (S1), …, 1000000 (S8)", for error messages.
const char* SlcanBitrates();

}  // namespace forcesync::hardware::can
