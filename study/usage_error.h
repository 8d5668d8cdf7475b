#pragma once

#include "config/usage_error.h"

namespace forcesync::study {

/// The study layer reports bad requests with the key system's UsageError (config/usage_error.h):
/// one error type for every command, the rig file and the emulator's keys included.
using config::UsageError;

}  // namespace forcesync::study
