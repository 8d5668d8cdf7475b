#include "hardware/can/can_uri.h"

#include <arpa/inet.h>

#include <stdexcept>
#include <vector>

#include "hardware/can/raw_tty.h"

namespace forcesync::hardware::can {
namespace {

constexpr std::uint32_t kSlcanRates[] = {10000,  20000,  50000,  100000, 125000,
                                         250000, 500000, 800000, 1000000};

constexpr const char* kGrammar =
    "allowed: socketcan:IFACE, slcan:DEVICE[?bitrate=N][&tty_baud=B], "
    "cannelloni:HOST:PORT[?local=PORT][&batch=on|off][&accept=peer|host]";

[[noreturn]] void Fail(std::string_view uri, const std::string& what) {
  throw std::invalid_argument("CAN URI \"" + std::string(uri) + "\": " + what);
}

struct QueryItem {
  std::string_view key;
  std::string_view value;
};

std::vector<QueryItem> SplitQuery(std::string_view uri, std::string_view query) {
  std::vector<QueryItem> items;
  if (query.empty()) return items;
  for (bool more = true; more;) {
    const std::size_t amp = query.find('&');
    const std::string_view item = query.substr(0, amp);
    more = amp != std::string_view::npos;
    if (more) query = query.substr(amp + 1);
    const std::size_t eq = item.find('=');
    if (item.empty() || eq == std::string_view::npos || eq == 0 || eq + 1 == item.size()) {
      Fail(uri, "query item \"" + std::string(item) + "\" is not key=value");
    }
    QueryItem parsed{item.substr(0, eq), item.substr(eq + 1)};
    for (const QueryItem& seen : items) {
      if (seen.key == parsed.key)
        Fail(uri, "query key \"" + std::string(parsed.key) + "\" repeated");
    }
    items.push_back(parsed);
  }
  return items;
}

// Decimal digits only, value ≤ max; false otherwise.
bool ParseUnsigned(std::string_view text, std::uint64_t max, std::uint64_t* value) {
  if (text.empty() || text.size() > 10) return false;
  std::uint64_t v = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + static_cast<std::uint64_t>(c - '0');
  }
  if (v > max) return false;
  *value = v;
  return true;
}

// A key with two values: true for `yes`, false for `no`; anything else names what is allowed.
bool ParseEither(std::string_view uri, const QueryItem& item, std::string_view yes,
                 std::string_view no, const char* allowed) {
  if (item.value == yes) return true;
  if (item.value != no)
    Fail(uri, std::string(item.key) + " \"" + std::string(item.value) + "\"; allowed: " + allowed);
  return false;
}

[[noreturn]] void UnknownKey(std::string_view uri, std::string_view key, const char* allowed) {
  Fail(uri, "unknown query key \"" + std::string(key) + "\"; allowed: " + allowed);
}

void ParseSocketCan(std::string_view uri, std::string_view rest, std::string_view query,
                    CanUri* out) {
  if (rest.empty()) Fail(uri, "missing interface name (socketcan:IFACE, e.g. socketcan:can0)");
  if (rest.size() > 15) Fail(uri, "interface name longer than 15 characters (IFNAMSIZ)");
  for (char c : rest) {
    if (c == '/' || c == ':' || c <= ' ') {
      Fail(uri, "interface name \"" + std::string(rest) + "\" has a '/', ':' or blank");
    }
  }
  for (const QueryItem& item : SplitQuery(uri, query)) {
    UnknownKey(uri, item.key, "none (socketcan: takes no options)");
  }
  out->device = std::string(rest);
}

void ParseSlcan(std::string_view uri, std::string_view rest, std::string_view query, CanUri* out) {
  if (rest.empty()) Fail(uri, "missing device (slcan:DEVICE, e.g. slcan:/dev/ttyACM0)");
  out->device = std::string(rest);
  for (const QueryItem& item : SplitQuery(uri, query)) {
    std::uint64_t value = 0;
    if (item.key == "bitrate") {
      if (!ParseUnsigned(item.value, 0xFFFFFFFFu, &value) ||
          SlcanBitrateCode(static_cast<std::uint32_t>(value)) == 0) {
        Fail(uri, "bitrate " + std::string(item.value) +
                      " is not an SLCAN bitrate; allowed: " + SlcanBitrates());
      }
      out->bitrate = static_cast<std::uint32_t>(value);
    } else if (item.key == "tty_baud") {
      if (!ParseUnsigned(item.value, 0xFFFFFFFFu, &value) ||
          !IsSupportedTtyBaud(static_cast<std::uint32_t>(value))) {
        Fail(uri, "tty_baud " + std::string(item.value) + " is not a supported line speed; " +
                      "allowed: " + SupportedTtyBauds());
      }
      out->tty_baud = static_cast<std::uint32_t>(value);
    } else {
      UnknownKey(uri, item.key, "bitrate, tty_baud");
    }
  }
}

void ParseCannelloni(std::string_view uri, std::string_view rest, std::string_view query,
                     CanUri* out) {
  const std::size_t colon = rest.rfind(':');
  if (rest.empty() || colon == std::string_view::npos || colon == 0) {
    Fail(uri, "expected HOST:PORT after cannelloni: (e.g. cannelloni:192.168.0.10:20000)");
  }
  const std::string host(rest.substr(0, colon));
  const std::string_view port_text = rest.substr(colon + 1);
  in_addr address{};
  if (::inet_pton(AF_INET, host.c_str(), &address) != 1) {
    Fail(uri, "host \"" + host + "\" is not a numeric IPv4 address (e.g. 192.168.0.10; names " +
                  "and IPv6 are not supported)");
  }
  std::uint64_t port = 0;
  if (port_text.empty()) Fail(uri, "missing port after \"" + host + ":\"");
  if (!ParseUnsigned(port_text, 65535, &port) || port == 0) {
    Fail(uri, "port \"" + std::string(port_text) + "\" is not a UDP port 1..65535");
  }
  out->host = host;
  out->port = static_cast<std::uint16_t>(port);
  out->local_port = out->port;
  for (const QueryItem& item : SplitQuery(uri, query)) {
    if (item.key == "local") {
      std::uint64_t local = 0;
      if (!ParseUnsigned(item.value, 65535, &local)) {
        Fail(uri, "local port \"" + std::string(item.value) +
                      "\" is not a UDP port 0..65535 (0: any free port)");
      }
      out->local_port = static_cast<std::uint16_t>(local);
    } else if (item.key == "batch") {
      out->batch = ParseEither(uri, item, "on", "off", "on, off");
    } else if (item.key == "accept") {
      out->accept_any_source_port =
          ParseEither(uri, item, "host", "peer",
                      "peer (datagrams from HOST:PORT only), host (from HOST on any source port)");
    } else {
      UnknownKey(uri, item.key, "local, batch, accept");
    }
  }
}

}  // namespace

char SlcanBitrateCode(std::uint32_t bitrate) {
  for (int i = 0; i < 9; ++i) {
    if (kSlcanRates[i] == bitrate) return static_cast<char>('0' + i);
  }
  return 0;
}

std::uint32_t SlcanBitrateOfCode(char code) {
  if (code < '0' || code > '8') return 0;
  return kSlcanRates[code - '0'];
}

const char* SlcanBitrates() {
  return "10000 (S0), 20000 (S1), 50000 (S2), 100000 (S3), 125000 (S4), 250000 (S5), "
         "500000 (S6), 800000 (S7), 1000000 (S8)";
}

CanUri ParseCanUri(std::string_view uri) {
  const std::size_t colon = uri.find(':');
  if (colon == std::string_view::npos) {
    Fail(uri, std::string("no scheme; ") + kGrammar);
  }
  const std::string_view scheme = uri.substr(0, colon);
  std::string_view rest = uri.substr(colon + 1);
  std::string_view query;
  const std::size_t question = rest.find('?');
  if (question != std::string_view::npos) {
    query = rest.substr(question + 1);
    rest = rest.substr(0, question);
    if (query.empty()) Fail(uri, "empty query after '?'");
  }
  CanUri out;
  out.text = std::string(uri);
  if (scheme == "socketcan") {
    out.scheme = CanScheme::kSocketCan;
    ParseSocketCan(uri, rest, query, &out);
  } else if (scheme == "slcan") {
    out.scheme = CanScheme::kSlcan;
    ParseSlcan(uri, rest, query, &out);
  } else if (scheme == "cannelloni") {
    out.scheme = CanScheme::kCannelloni;
    ParseCannelloni(uri, rest, query, &out);
  } else {
    Fail(uri, "unknown scheme \"" + std::string(scheme) + "\"; " + kGrammar);
  }
  return out;
}

}  // namespace forcesync::hardware::can
