#pragma once

#include <memory>
#include <string>

#include "systems/framework/diagram.h"

namespace forcesync::systems {

/// Assembles a Diagram: add systems, connect typed ports, export ports, Build().
///
///     DiagramBuilder builder("loop");
///     auto* gain = builder.AddSystem<primitives::Gain<Eigen::Vector2d>>("gain", 3.0);
///     builder.Connect(source->get_output(), gain->get_input());   // types must match to compile
///     builder.ExportOutput(gain->get_output(), "y");
///     std::unique_ptr<Diagram> diagram = builder.Build();
///
/// Build() refuses, with DiagramError naming blocks and ports: a subsystem input that is neither
/// connected nor exported, two subsystems or two exported ports with the same name, an input
/// connected twice, ports of different sizes, and algebraic loops (listed as block.port names).
class DiagramBuilder {
 public:
  explicit DiagramBuilder(std::string name = "diagram");
  ~DiagramBuilder();

  template <class S>
  S* AddSystem(std::unique_ptr<S> system) {
    S* raw = system.get();
    AddSystemBase(std::unique_ptr<System>(std::move(system)));
    return raw;
  }
  template <class S, class... Args>
  S* AddSystem(Args&&... args) {
    return AddSystem(std::make_unique<S>(std::forward<Args>(args)...));
  }

  template <typename T>
  void Connect(const OutputPort<T>& source, const InputPort<T>& destination) {
    ConnectBase(source.base(), destination.base());
  }
  /// Makes `inner` reachable as a new input port `name` of the diagram.
  template <typename T>
  InputPort<T> ExportInput(const InputPort<T>& inner, std::string name) {
    return InputPort<T>(&ExportInputBase(inner.base(), std::move(name)));
  }
  /// Feeds a further inner input from an already exported diagram input (fan-out).
  template <typename T>
  void ConnectInput(const InputPort<T>& diagram_input, const InputPort<T>& inner) {
    ConnectInputBase(diagram_input.base(), inner.base());
  }
  template <typename T>
  OutputPort<T> ExportOutput(const OutputPort<T>& inner, std::string name) {
    return OutputPort<T>(&ExportOutputBase(inner.base(), std::move(name)));
  }

  /// Validates and returns the diagram; the builder is empty afterwards.
  std::unique_ptr<Diagram> Build();

  // Untyped forms, for generic code (sizes and types are checked at run time).
  void AddSystemBase(std::unique_ptr<System> system);
  void ConnectBase(const OutputPortBase& source, const InputPortBase& destination);
  const InputPortBase& ExportInputBase(const InputPortBase& inner, std::string name);
  void ConnectInputBase(const InputPortBase& diagram_input, const InputPortBase& inner);
  const OutputPortBase& ExportOutputBase(const OutputPortBase& inner, std::string name);

 private:
  void CheckOwned(const System& system, const std::string& what) const;
  void CheckUnconnected(const InputPortBase& inner) const;
  std::unique_ptr<Diagram> diagram_;
};

}  // namespace forcesync::systems
