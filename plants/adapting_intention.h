#pragma once

#include <string>

#include "systems/framework/leaf_system.h"

namespace forcesync::plants {

/// A human who adapts (the paper's open question at the end of Section 5.2: "the human partner may
/// change his motion intention according to robot trajectory"): the intention x_h follows the
/// scenario's nominal intention x_h0(t) and is pulled towards the robot's position x at `rate`
/// (time constant 1/rate),
///
///     x_h = x_h0(t) + a,     da/dt = rate · (x − x_h),
///
/// so dx_h/dt = dx_h0/dt + rate (x − x_h): with rate = 0 the intention is the nominal one (the
/// paper), as rate → ∞ the human gives up their own plan and follows the robot (x_h → x, f → the
/// limb's damping and δ only). Between the two, robot and human meet half-way: a point-to-point
/// run settles where the robot stops, not at the nominal target, and a periodic intention is no
/// longer exactly periodic (the learning law's assumption).
///
///              ┌────────────────────┐
///   nominal ──▶│ AdaptingIntention  │──▶ x_h   double [m or rad]
///   position ─▶│                    │
///              └────────────────────┘
///
/// Inputs: nominal double (x_h0(t), an intention source), position double (the robot's position
/// along the axis the human acts on: the arm's tip x, a joint's angle), both in the rig's unit.
/// Output x_h: direct feedthrough from `nominal`, reads the continuous state (not from `position`:
/// no algebraic loop through the limb). State: a (continuous, initially 0). Parameters: numeric
/// "rate" [1/s] in [0, 1e12].
class AdaptingIntention final : public systems::LeafSystem {
 public:
  AdaptingIntention(std::string name, double rate);

  const systems::InputPort<double>& get_nominal_input() const { return nominal_; }
  const systems::InputPort<double>& get_position_input() const { return position_; }
  const systems::OutputPort<double>& get_intention_output() const { return x_h_; }

  void DoCalcTimeDerivatives(const systems::Context& context,
                             std::span<double> derivatives) const override;

 private:
  void CalcIntention(const systems::Context& context, double* x_h) const;

  int rate_;
  systems::InputPort<double> nominal_;
  systems::InputPort<double> position_;
  systems::OutputPort<double> x_h_;
};

}  // namespace forcesync::plants
