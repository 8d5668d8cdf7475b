#pragma once

namespace forcesync::emulation::devices {

/// What the drive's power stage asks of the joint during one step, in joint-side SI units: the
/// EPOS2 node emulator works out the demand from its mode, setpoints, profile and quick-stop ramp
/// (the firmware's job) and hands the physics only what the motor is made to follow.
struct DriveDemand {
  enum class Kind {
    kPowerOff,  ///< power stage off: no torque (switch on disabled, ready, switched on, fault)
    kPosition,  ///< follow `value` [rad] (position mode, profile position)
    kVelocity,  ///< follow `value` [rad/s] (velocity mode, quick-stop and fault-reaction ramps)
    kCurrent,   ///< drive motor current `value` [A] (current mode; joint sign convention)
  };
  Kind kind = Kind::kPowerOff;
  double value = 0;
};

/// The joint as the drive measures it, joint-side SI units.
struct DriveMeasurement {
  double position_rad = 0;
  double velocity_rad_s = 0;
  double current_a = 0;  ///< motor current, joint sign convention
};

/// The physical joint behind an emulated drive: the EPOS2 node emulator calls Step() with the
/// elapsed time and the demand of its power stage, and Measure() for what its encoder and current
/// sensor would read. Implementations: IdealJointPhysics (tests), emulation::SimulatedWristPhysics
/// (the rig emulator's simulated wrist). Called from the emulator's thread only.
class DrivePhysics {
 public:
  virtual ~DrivePhysics() = default;
  /// Advances the joint by dt_s > 0 seconds under `demand` (held constant over the step).
  virtual void Step(const DriveDemand& demand, double dt_s) = 0;
  virtual DriveMeasurement Measure() const = 0;
};

}  // namespace forcesync::emulation::devices
