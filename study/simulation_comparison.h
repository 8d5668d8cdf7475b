#pragma once

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace forcesync::study {

/// How late a hardware run's samples and commands can be against the simulation of the same
/// configuration, from what the run measured [s]. `forcesync simulate --rig wrist` samples the
/// angle and the torque exactly at each tick and applies the command at once; on the rig:
/// - the angle is the drive's TPDO, sampled at the previous SYNC: one control period;
/// - a sample is at most `max_sample_age_s` old when the tick reads it (the larger of the rig's
///   max_drive_feedback_age and max_sensor_age: the network and the sender's scheduling);
/// - the command leaves at most `max_command_latency_s` after the tick's deadline (the
///   runner's wake-up jitter + compute + send, its record's maximum);
/// - the emulator may itself be held back `emulator_stall_s` before it takes up the command and
///   steps its world (its longest loop gap; 0 on the robot, where the world is physics);
/// - the emulator's world (its scripted human) starts when the drive is first enabled, the
///   controller's t = 0 `start_offset_s` later (the control loop's first deadline,
///   summary.json's hardware.control_start_mono, against the emulator's world "start" line; 0
///   on the robot, whose human is not scripted).
struct HardwareTimingDifferences {
  double period_s = 0.0;
  double max_sample_age_s = 0.0;
  double max_command_latency_s = 0.0;
  double emulator_stall_s = 0.0;
  double start_offset_s = 0.0;
  /// The simulation ran with the hardware run's own timing (`timing.angle_delay=1`,
  /// `timing.from=` its latency.csv): the one-tick age of the angle and each tick's command
  /// latency are in the model, so they leave δ — but for the part of a latency beyond the tick
  /// (a missed deadline), which the model clamps to the tick (primitives::CommandLatency).
  bool modelled = false;
  /// δ, the bound on how far any signal of the loop is shifted in time: the sum of the parts,
  /// less those the simulation models.
  double Total() const {
    const double command =
        modelled ? std::max(0.0, max_command_latency_s - period_s) : max_command_latency_s;
    return (modelled ? 0.0 : period_s) + max_sample_age_s + command + emulator_stall_s +
           start_offset_s;
  }
};

/// Reads the timing differences from a `forcesync hardware` summary.json (hardware.counters,
/// hardware.latency.command) and, if given, the emulator's stop line ("longest_pass_gap_us")
/// and world start line ("mono", against hardware.control_start_mono). The period is left to
/// the caller (the trajectory's). Throws std::runtime_error naming the missing entry.
HardwareTimingDifferences TimingDifferencesOf(const nlohmann::json& hardware_summary,
                                              const nlohmann::json* emulator_stop_line,
                                              const nlohmann::json* emulator_world_start_line);

/// One signal of the comparison: the largest |hardware − simulation| over the common ticks, when
/// it happened, and the tolerance it is held to.
struct SignalAgreement {
  double max_error = 0.0;
  double at_s = 0.0;
  double tolerance = 0.0;
  double max_rate = 0.0;    ///< max |d/dt| of the simulated signal's mean (per second)
  double resolution = 0.0;  ///< what one count of the measurement is worth
  bool pass() const { return max_error <= tolerance; }
};

/// The two signals a comparison holds the runs to: the rig's position and interaction force, by
/// their trajectory.csv columns (the rig's TrajectoryRoles::position and ::force: the wrist's
/// `theta` [rad] and `tau` [N m], the arm's `x` [m] and `f` [N]), each with what one count of its
/// measurement is worth (the wrist: one encoder count, one Net F/T torque count; the arm: the tip's
/// move for one count of each joint, one Net F/T force count).
struct ComparedSignals {
  std::string position = "theta", force = "tau";
  std::string position_unit = "rad", force_unit = "N m";
  double position_resolution = 0.0, force_resolution = 0.0;
};

/// A hardware run (on the robot or against `forcesync emulate`) compared with
/// `forcesync simulate` of the same rig and configuration, tick by tick, in the rig's position
/// and interaction force (ComparedSignals: the wrist's angle θ [rad] and external torque τ [N m],
/// the arm's tip x [m] and force f [N]).
///
/// The tolerance (docs/running_on_the_robot.md, "Comparing with the simulation"): the two runs
/// are the same controller against the same world model whose signals are shifted in time by at
/// most δ = HardwareTimingDifferences::Total(). A signal s shifted by ≤ δ differs by
/// ≤ max|ṡ|·δ; the loop carries the difference on with a gain G, so the runs differ by at most
///   tolerance(s) = G·(max|ṡ|·δ + one count of s),
/// one count being 2π/(4·lines·gear) for θ and one Net F/T count for τ (for the arm's x the tip's
/// move for one count of each joint, (2 l1 + … ) bounded by Σ|∂x/∂q_j|, and one count for f). G = 2
/// for a loop without memory (the shift enters twice, through the angle and through the torque
/// feedback, and the loop is stable); the learning law (20) adds each period's difference to the
/// next one's with the contraction ρ = 1/(1 + γ k_h) per period, so G = 2/(1 − ρ) = 2(1 + γ k_h)/(γ
/// k_h) for it (4.78 for the wrist's γ = 0.36, k_h = 2). Both signals are compared as trailing
/// means over `averaging_window_s` (the shift argument holds for the means as for the samples): on
/// the rig the drive's position loop takes each setpoint up at a phase of its own cycle and acts on
/// one-count steps of its encoder, which makes the joint dither by a few counts at the drive's rate
/// and the human's damping turn that into torque ripple the simulation, ticked in phase, does not
/// have. A window of the impedance model's time constant M_d/C_d (12.5 ms for the wrist) keeps
/// everything the controller can respond to; the comparison starts at the first full window. It is
/// not a fit: nothing of the hardware run enters the tolerance except its measured timing.
struct SimulationComparison {
  HardwareTimingDifferences timing;
  ComparedSignals signals;
  SignalAgreement position, force;
  double hardware_duration_s = 0.0;  ///< the hardware trajectory's last t
  double simulated_duration_s = 0.0;
  long ticks_compared = 0;
  int window_ticks = 1;  ///< the trailing mean's length
  double loop_gain = 2;  ///< G
  /// Both signals within tolerance over the whole simulated length.
  bool pass() const {
    return position.pass() && force.pass() && hardware_duration_s >= simulated_duration_s - 1e-9;
  }
  /// One paragraph: the figures, the tolerances, δ and its parts.
  std::string Describe() const;
  nlohmann::json ToJson() const;
};

/// Compares `hardware_dir` (trajectory.csv + summary.json of `forcesync hardware`) with
/// `simulation_dir` (trajectory.csv of `forcesync simulate --rig wrist`). `emulator_log`, if not
/// empty, is `forcesync emulate`'s JSON-lines log (its "stop" and world "start" lines).
/// `signals` names the columns and one count of each measurement (resolutions ≥ 0);
/// `averaging_window_s` ≥ 0 (0 or less than a period: sample by sample); `loop_gain` G ≥ 1 (2,
/// or the learning law's 2(1 + γ k_h)/(γ k_h)). `timing_modelled`: the simulation ran with the
/// hardware run's timing (HardwareTimingDifferences::modelled; δ without the parts it models).
/// Throws std::runtime_error naming the file and
/// what is wrong (missing, no such column, a different period), std::invalid_argument for a
/// negative or non-finite window or resolution, or a gain below 1.
SimulationComparison CompareWithSimulation(const std::filesystem::path& hardware_dir,
                                           const std::filesystem::path& simulation_dir,
                                           const std::filesystem::path& emulator_log,
                                           const ComparedSignals& signals,
                                           double averaging_window_s, double loop_gain,
                                           bool timing_modelled = false);
/// The wrist's signals (theta, tau) with these resolutions.
SimulationComparison CompareWithSimulation(const std::filesystem::path& hardware_dir,
                                           const std::filesystem::path& simulation_dir,
                                           const std::filesystem::path& emulator_log,
                                           double angle_resolution, double torque_resolution,
                                           double averaging_window_s, double loop_gain,
                                           bool timing_modelled = false);

}  // namespace forcesync::study
