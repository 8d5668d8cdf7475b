#pragma once

#include "systems/framework/abstract_value.h"
#include "systems/framework/context.h"
#include "systems/framework/output_port.h"

namespace forcesync::analysis {

/// Reads the value of an output port of the simulated diagram from a Context, for monitors that run
/// after every step. The port is looked up (through the nested diagrams) once per context; later
/// reads are a pointer dereference: no allocation, no map look-up. Call Unbind() before using it
/// with a different context that might live at the address of a destroyed one.
///
/// T is the port's value type (double, an Eigen vector, a PortTraits struct).
template <typename T>
class PortReader {
 public:
  PortReader() = default;
  explicit PortReader(const systems::OutputPort<T>& port) : port_(port) {}

  const systems::OutputPort<T>& port() const { return port_; }
  bool valid() const { return port_.valid(); }

  /// The port's value as last evaluated in `context` (the Simulator evaluates all outputs before it
  /// calls monitors). Throws systems::DiagramError if the port is not in the context's diagram.
  const T& Read(const systems::Context& context) {
    if (&context != context_) {
      value_ = &static_cast<const systems::Value<T>&>(context.OutputValue(port_.base())).value;
      context_ = &context;
    }
    return *value_;
  }
  void Unbind() {
    context_ = nullptr;
    value_ = nullptr;
  }

 private:
  systems::OutputPort<T> port_;
  const systems::Context* context_ = nullptr;
  const T* value_ = nullptr;
};

}  // namespace forcesync::analysis
