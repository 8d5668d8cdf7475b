#pragma once

#include <stdexcept>

namespace forcesync::config {

/// A problem found before anything is written: a bad key or value, an unreadable or invalid config
/// file, an output directory that cannot be created or written. The forcesync tool exits with
/// status 2 on it; a C++ caller can catch it to tell a bad request from a failed run.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace forcesync::config
