#pragma once

#include <functional>
#include <memory>
#include <string>
#include <typeindex>

#include "systems/framework/abstract_value.h"
#include "systems/framework/feedthrough.h"

namespace forcesync::systems {

class System;
class Context;

/// The untyped description of an output port. For a leaf block it carries the calc function and
/// its feedthrough; for a diagram it forwards an inner output port (see Diagram).
class OutputPortBase {
 public:
  using CalcFunction = std::function<void(const Context&, AbstractValue&)>;

  OutputPortBase(const System* system, int index, std::string name,
                 std::unique_ptr<AbstractValue> model, CalcFunction calc, Feedthrough feedthrough)
      : system_(system),
        index_(index),
        name_(std::move(name)),
        model_(std::move(model)),
        calc_(std::move(calc)),
        feedthrough_(std::move(feedthrough)) {}
  const System& system() const { return *system_; }
  int index() const { return index_; }
  const std::string& name() const { return name_; }
  std::type_index type() const { return model_->type(); }
  int size() const { return model_->size(); }
  const AbstractValue& model_value() const { return *model_; }
  const CalcFunction& calc() const { return calc_; }
  const Feedthrough& feedthrough() const { return feedthrough_; }
  /// "path/block.port", for messages and CSV headers.
  std::string FullName() const;

 private:
  const System* system_;
  int index_;
  std::string name_;
  std::unique_ptr<AbstractValue> model_;
  CalcFunction calc_;
  Feedthrough feedthrough_;
};

/// A typed handle to an output port (see InputPort).
template <typename T>
class OutputPort {
 public:
  OutputPort() = default;
  explicit OutputPort(const OutputPortBase* base) : base_(base) {}
  const OutputPortBase& base() const { return *base_; }
  const System& system() const { return base_->system(); }
  int index() const { return base_->index(); }
  const std::string& name() const { return base_->name(); }
  bool valid() const { return base_ != nullptr; }

 private:
  const OutputPortBase* base_ = nullptr;
};

}  // namespace forcesync::systems
