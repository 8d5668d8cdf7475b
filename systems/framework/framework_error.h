#pragma once

#include <stdexcept>
#include <string>
#include <typeindex>
#include <typeinfo>

namespace forcesync::systems {

/// A diagram that cannot be built or a context that cannot be used: unconnected input, duplicate
/// name, algebraic loop, size mismatch, wrong port type. The message names the block and port.
class DiagramError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// A parameter outside its allowed range, refused when the block is made or the value is set.
/// The message names the block, the parameter, the value and the allowed range.
class ParameterError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A readable C++ type name ("Eigen::Matrix<double, 2, 1, 0, 2, 1>", not its mangled form), for
/// messages about port types.
std::string TypeName(const std::type_info& type);
std::string TypeName(std::type_index type);

/// Throws ParameterError unless lower ≤ value ≤ upper (and value is finite). `what` names the block
/// and parameter, e.g. "ImpedanceFilter 'filter': damping c_d".
void CheckParameterRange(const std::string& what, double value, double lower, double upper);
/// Throws ParameterError unless value > 0 (and finite).
void CheckPositive(const std::string& what, double value);
/// Throws ParameterError unless value ≥ 0 (and finite).
void CheckNonNegative(const std::string& what, double value);

}  // namespace forcesync::systems
