#pragma once

#include <functional>
#include <memory>
#include <string>

#include "emulation/rig_emulator.h"
#include "study/live_run.h"

namespace forcesync::study {

/// `forcesync emulate --live [HOST:]PORT`: a live server (LiveRun, without parameters: the
/// emulated world is not tuned from outside; a controller's run is, through `hardware --live`)
/// publishing what the emulator has, the emulated world's state, on "/world/state" {theta [rad],
/// thetadot [rad/s], tau [N m] (as the sensor measures it), tau_true [N m], theta_h [rad],
/// current [A], voltage [V], setpoint (the drive's demand, in its mode's unit)}, stamped with the
/// world's time, at most every `period` of it [s], from the emulator's loop
/// (RigEmulator::SetWorldObserver). Started (its start message given to `say`); the caller keeps
/// it until the emulator's Run() returned, then Finish()es it. Throws UsageError for a bad
/// request (CheckLiveRequest), std::runtime_error if the address cannot be bound.
std::unique_ptr<LiveRun> ServeEmulatorLive(const LiveRequest& request,
                                           emulation::RigEmulator& emulator,
                                           const std::function<void(const std::string&)>& say,
                                           double period = 1e-3);

}  // namespace forcesync::study
