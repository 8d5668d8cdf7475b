#pragma once

#include <memory>
#include <string>
#include <typeindex>

#include "systems/framework/abstract_value.h"

namespace forcesync::systems {

class System;

/// The untyped description of an input port: its owner, index, name, value type and size (number
/// of doubles). Owned by its System; user code holds the typed handle InputPort<T>.
class InputPortBase {
 public:
  InputPortBase(const System* system, int index, std::string name,
                std::unique_ptr<AbstractValue> model)
      : system_(system), index_(index), name_(std::move(name)), model_(std::move(model)) {}
  const System& system() const { return *system_; }
  int index() const { return index_; }
  const std::string& name() const { return name_; }
  std::type_index type() const { return model_->type(); }
  int size() const { return model_->size(); }
  /// A value of the right type and size (used for fixed inputs).
  const AbstractValue& model_value() const { return *model_; }
  /// "path/block.port", for messages.
  std::string FullName() const;

 private:
  const System* system_;
  int index_;
  std::string name_;
  std::unique_ptr<AbstractValue> model_;
};

/// A typed handle to an input port. DiagramBuilder::Connect takes an OutputPort<T> and an
/// InputPort<T> of the same T, so wiring ports of different types does not compile.
template <typename T>
class InputPort {
 public:
  InputPort() = default;
  explicit InputPort(const InputPortBase* base)
      : base_(base), index_(base != nullptr ? base->index() : -1) {}
  const InputPortBase& base() const { return *base_; }
  const System& system() const { return base_->system(); }
  /// The port's index in its block (held here: blocks read their inputs by it in every
  /// evaluation, and a copy saves following the pointer).
  int index() const { return index_; }
  const std::string& name() const { return base_->name(); }
  bool valid() const { return base_ != nullptr; }

 private:
  const InputPortBase* base_ = nullptr;
  int index_ = -1;
};

}  // namespace forcesync::systems
