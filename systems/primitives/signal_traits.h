#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace forcesync::primitives {

/// The value types the primitives are templated on ("signals"): `double`, or a fixed-size Eigen
/// matrix of doubles, usually a column vector `Eigen::Matrix<double, N, 1>` (Eigen::Vector2d, …).
/// Every primitive works elementwise on the kSize doubles of a signal, in Eigen's storage order
/// (the order in which ports are logged). Dynamic-size Eigen types are not signals: the hot path
/// stays allocation-free.
template <typename T>
struct SignalTraits;

template <>
struct SignalTraits<double> {
  static constexpr int kSize = 1;
  static double Constant(double v) { return v; }
  static double Load(const double* p) { return *p; }
  static void Store(double v, double* p) { *p = v; }
  static double Component(const double& v, int) { return v; }
  static double& Component(double& v, int) { return v; }
};

template <int R, int C, int O, int MR, int MC>
requires(R > 0 && C > 0) struct SignalTraits<Eigen::Matrix<double, R, C, O, MR, MC>> {
  using Type = Eigen::Matrix<double, R, C, O, MR, MC>;
  static constexpr int kSize = R * C;
  static Type Constant(double v) { return Type::Constant(v); }
  static Type Load(const double* p) { return Eigen::Map<const Type>(p); }
  static void Store(const Type& v, double* p) { Eigen::Map<Type>{p} = v; }
  static double Component(const Type& v, int i) { return v.data()[i]; }
  static double& Component(Type& v, int i) { return v.data()[i]; }
};

/// A type the primitives accept: double or a fixed-size Eigen matrix of doubles.
template <typename T>
concept Signal = requires {
  SignalTraits<T>::kSize;
};

/// Number of doubles in a signal of type T.
template <Signal T>
inline constexpr int kSignalSize = SignalTraits<T>::kSize;

/// A signal with every component equal to v.
template <Signal T>
T SignalConstant(double v) {
  return SignalTraits<T>::Constant(v);
}
/// Reads kSignalSize<T> doubles starting at p.
template <Signal T>
T LoadSignal(const double* p) {
  return SignalTraits<T>::Load(p);
}
/// Writes kSignalSize<T> doubles starting at p.
template <Signal T>
void StoreSignal(const T& v, double* p) {
  SignalTraits<T>::Store(v, p);
}
template <Signal T>
double Component(const T& v, int i) {
  return SignalTraits<T>::Component(v, i);
}
template <Signal T>
double& Component(T& v, int i) {
  return SignalTraits<T>::Component(v, i);
}
/// The components of v as a dynamic vector (for declaring state; construction time only).
template <Signal T>
Eigen::VectorXd SignalToVectorXd(const T& v) {
  Eigen::VectorXd out(kSignalSize<T>);
  StoreSignal(v, out.data());
  return out;
}

// --- construction-time helpers for messages (not for the hot path) -----------------------------
namespace internal {

/// "Saturation 'sat'": the block kind and its name, the start of every ParameterError message.
std::string BlockLabel(std::string_view kind, const std::string& name);
/// A number as printed in messages (10 significant digits).
std::string FormatNumber(double v);
/// "memory[3]".
std::string Indexed(std::string_view base, int i);
/// "u3".
std::string Numbered(std::string_view base, int i);
/// "lower" for a one-component signal, "lower[i]" otherwise.
std::string ComponentLabel(std::string_view parameter, int i, int size);
/// Names of the components of a signal: {"x"} or {"x[0]", "x[1]", …}.
std::vector<std::string> ComponentLabels(std::string_view base, int size);
/// Throws systems::ParameterError unless `value` is finite:
/// "<block>: <parameter>[i] = nan is not allowed; it must be finite".
void CheckFiniteComponent(const std::string& block, std::string_view parameter, int i, int size,
                          double value);
/// Throws systems::ParameterError with `message`.
[[noreturn]] void ThrowParameterError(const std::string& message);

template <Signal T>
void CheckFiniteSignal(const std::string& block, std::string_view parameter, const T& value) {
  for (int i = 0; i < kSignalSize<T>; ++i)
    CheckFiniteComponent(block, parameter, i, kSignalSize<T>, Component(value, i));
}

}  // namespace internal
}  // namespace forcesync::primitives
