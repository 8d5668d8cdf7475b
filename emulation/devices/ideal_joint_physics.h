#pragma once

#include "emulation/devices/drive_physics.h"

namespace forcesync::emulation::devices {

/// A simple joint for tests of the drive protocol, no simulator needed:
/// - position demand: the angle follows through a first-order lag, τ q̇ = q_d − q;
/// - velocity demand: the velocity follows through the same lag, τ ω̇ = ω_d − ω;
/// - current demand: a pure inertia, J ω̇ = (k_t · ratio · η) · I;
/// - power off: the joint stands still (a gearhead's friction holds it).
/// In the position and velocity cases the current is the one that inertia needs,
/// I = J ω̇ / (k_t · ratio · η). The lag is integrated exactly, so any step size is stable.
/// Parameters: time_constant_s τ > 0, inertia_kg_m2 J > 0 (joint side), torque_per_amp_nm =
/// k_t · ratio · η > 0. State: angle, velocity, current.
class IdealJointPhysics final : public DrivePhysics {
 public:
  struct Params {
    double time_constant_s = 0.005;
    double inertia_kg_m2 = 0.01;
    double torque_per_amp_nm = 1.0;
    double initial_position_rad = 0;
  };
  /// std::invalid_argument naming a non-positive parameter.
  explicit IdealJointPhysics(const Params& params);
  void Step(const DriveDemand& demand, double dt_s) override;
  DriveMeasurement Measure() const override { return state_; }
  /// The last demand (for tests).
  const DriveDemand& last_demand() const { return demand_; }

 private:
  Params params_;
  DriveMeasurement state_;
  DriveDemand demand_;
};

}  // namespace forcesync::emulation::devices
