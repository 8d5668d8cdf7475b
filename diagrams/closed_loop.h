#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

#include "control/intention_estimate.h"
#include "systems/framework/context.h"
#include "systems/framework/diagram.h"
#include "systems/framework/output_port.h"

namespace forcesync::diagrams {

/// The port names a controller built with the paper's outer loop exports besides its command, for
/// loggers, monitors and analysis (ExportOuterLoopOutputs), whatever the rig.
namespace controller_ports {
inline constexpr const char* kFilteredForce = "f_filtered";    ///< f' of (12) [position unit]
inline constexpr const char* kRestPosition = "x0";             ///< rest position (15)
inline constexpr const char* kCommand = "x_d";                 ///< x_d = x0 − f' (11)
inline constexpr const char* kEstimate = "estimate";           ///< IntentionEstimate (with a law)
inline constexpr const char* kSampledForce = "sampled_force";  ///< f_k the laws read
inline constexpr const char* kSampledX = "sampled_x";          ///< x_k
inline constexpr const char* kSampledXdot = "sampled_xdot";    ///< ẋ_k
}  // namespace controller_ports

/// A scalar signal of a loop: a double port, or one component of a Vector2d port (the arm's tip x
/// of its tip position).
struct ScalarSignal {
  systems::OutputPort<double> scalar;
  systems::OutputPort<Eigen::Vector2d> planar;
  int component = 0;

  static ScalarSignal Of(const systems::OutputPort<double>& port) { return {port, {}, 0}; }
  static ScalarSignal Of(const systems::OutputPort<Eigen::Vector2d>& port, int component) {
    return {{}, port, component};
  }
  bool valid() const { return scalar.valid() || planar.valid(); }
};

/// Reads a ScalarSignal from a Context, as analysis::PortReader does (the port looked up once per
/// context, then a dereference: no allocation).
class ScalarSignalReader {
 public:
  ScalarSignalReader() = default;
  explicit ScalarSignalReader(ScalarSignal signal) : signal_(std::move(signal)) {}
  double Read(const systems::Context& context);
  void Unbind() { context_ = nullptr; }

 private:
  ScalarSignal signal_;
  const systems::Context* context_ = nullptr;
  const double* value_ = nullptr;
};

/// The signals of a closed loop that the trajectory, the metrics and the monitors read, by role in
/// the interaction space of the rig (x along the axis the human acts on, f the interaction force
/// or torque, in the paper's sign). The world's are filled by the rig (its ports have its names),
/// the controller's by CloseLoop from controller_ports. Invalid ports: the world does not have
/// them (a robot knows no true force and no intention).
struct LoopSignals {
  /// The theorems' f: the limb's true force where the world has one, else what is measured.
  systems::OutputPort<double> force;
  systems::OutputPort<double> measured_force;                ///< what the controller samples
  ScalarSignal position;                                     ///< x
  systems::OutputPort<double> intention;                     ///< x_h
  systems::OutputPort<double> filtered_force;                ///< controller's f'
  systems::OutputPort<double> rest_position;                 ///< controller's x0
  systems::OutputPort<double> command;                       ///< controller's x_d
  systems::OutputPort<control::IntentionEstimate> estimate;  ///< invalid without a law
  /// The controller's estimator block (a subsystem named "estimator"), or null.
  const systems::System* estimator = nullptr;
  systems::OutputPort<double> sampled_force, sampled_x, sampled_xdot;
  /// f, x and x_d are piecewise constant between ticks (an idealised loop): integrate the supply
  /// rates as held over each interval instead of by the trapezoid rule.
  bool held_signals = false;
};

/// A rig's closed loop: its controller and a world (simulated or the robot's) as two diagrams
/// closed by port name (systems::BuildFeedbackLoop), and the signals of its roles.
struct ClosedLoop {
  std::unique_ptr<systems::Diagram> diagram;
  const systems::Diagram* controller = nullptr;  ///< subsystem "controller"
  const systems::Diagram* world = nullptr;       ///< subsystem "world"
  LoopSignals signals;
};

/// Closes `controller` and `world` into a diagram called `name` and fills the controller's
/// signals (controller_ports, the "estimator" subsystem). Throws systems::DiagramError when the
/// boundaries do not fit (naming the ports) and if the controller lacks f_filtered, x0 or x_d.
ClosedLoop CloseLoop(std::string name, std::unique_ptr<systems::Diagram> controller,
                     std::unique_ptr<systems::Diagram> world);

/// The output `name` of `system` if it has one (else an invalid port).
systems::OutputPort<double> OptionalOutput(const systems::System& system, const std::string& name);
bool HasOutput(const systems::System& system, const std::string& name);

}  // namespace forcesync::diagrams
