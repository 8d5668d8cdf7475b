#include "emulation/devices/ideal_joint_physics.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace forcesync::emulation::devices {

IdealJointPhysics::IdealJointPhysics(const Params& p) : params_(p) {
  if (!(p.time_constant_s > 0))
    throw std::invalid_argument(
        "IdealJointPhysics: time_constant_s = " + std::to_string(p.time_constant_s) +
        " is not allowed; it must be > 0");
  if (!(p.inertia_kg_m2 > 0))
    throw std::invalid_argument(
        "IdealJointPhysics: inertia_kg_m2 = " + std::to_string(p.inertia_kg_m2) +
        " is not allowed; it must be > 0");
  if (!(p.torque_per_amp_nm > 0))
    throw std::invalid_argument(
        "IdealJointPhysics: torque_per_amp_nm = " + std::to_string(p.torque_per_amp_nm) +
        " is not allowed; it must be > 0");
  state_.position_rad = p.initial_position_rad;
}

void IdealJointPhysics::Step(const DriveDemand& d, double dt) {
  if (!(dt > 0)) return;
  demand_ = d;
  const double tau = params_.time_constant_s;
  const double decay = std::exp(-dt / tau);
  const double v0 = state_.velocity_rad_s;
  switch (d.kind) {
    case DriveDemand::Kind::kPowerOff:
      state_.velocity_rad_s = 0;
      state_.current_a = 0;
      return;
    case DriveDemand::Kind::kPosition: {
      const double q = d.value + (state_.position_rad - d.value) * decay;
      state_.velocity_rad_s = (d.value - q) / tau;  // q̇ of the lag at the end of the step
      state_.position_rad = q;
      break;
    }
    case DriveDemand::Kind::kVelocity: {
      const double w = d.value + (v0 - d.value) * decay;
      // ∫ω dt over the step, exactly: ω_d·dt + (ω0 − ω_d)·τ·(1 − e^{−dt/τ})
      state_.position_rad += d.value * dt + (v0 - d.value) * tau * (1 - decay);
      state_.velocity_rad_s = w;
      break;
    }
    case DriveDemand::Kind::kCurrent: {
      const double accel = params_.torque_per_amp_nm * d.value / params_.inertia_kg_m2;
      state_.position_rad += v0 * dt + 0.5 * accel * dt * dt;
      state_.velocity_rad_s = v0 + accel * dt;
      state_.current_a = d.value;
      return;
    }
  }
  const double accel = (state_.velocity_rad_s - v0) / dt;
  state_.current_a = params_.inertia_kg_m2 * accel / params_.torque_per_amp_nm;
}

}  // namespace forcesync::emulation::devices
