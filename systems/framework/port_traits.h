#pragma once

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

namespace forcesync::systems {

/// How the framework sees a value that travels on a port: as a fixed number of doubles, so that it
/// can check it for NaN/Inf, log it and fix it from numbers. Specialise for your own port structs:
///
///     template <> struct PortTraits<Wrench> {
///       static int Size(const Wrench&) { return 6; }
///       static void Flatten(const Wrench& w, double* out);   // writes Size() doubles
///       static std::string ComponentName(int i);             // "fx", "fy", ... for CSV headers
///     };
///
/// Provided: double, and every Eigen::Matrix (fixed or dynamic size; column-major order).
template <typename T, typename Enable = void>
struct PortTraits;

template <>
struct PortTraits<double> {
  static int Size(const double&) { return 1; }
  static void Flatten(const double& v, double* out) { *out = v; }
  static std::string ComponentName(int) { return ""; }
};

template <typename Scalar, int R, int C, int O, int MR, int MC>
struct PortTraits<Eigen::Matrix<Scalar, R, C, O, MR, MC>,
                  std::enable_if_t<std::is_same_v<Scalar, double>>> {
  using Type = Eigen::Matrix<Scalar, R, C, O, MR, MC>;
  static int Size(const Type& v) { return static_cast<int>(v.size()); }
  static void Flatten(const Type& v, double* out) {
    for (Eigen::Index i = 0; i < v.size(); ++i) out[i] = v.data()[i];
  }
  static std::string ComponentName(int i) { return std::to_string(i); }
};

/// The value a port of type T starts with: zero for numbers and fixed-size Eigen types (whose
/// default constructor leaves them uninitialised), T{} otherwise.
template <typename T>
T DefaultPortValue() {
  if constexpr (std::is_arithmetic_v<T>) {
    return T(0);
  } else if constexpr (std::is_base_of_v<Eigen::DenseBase<T>, T>) {
    if constexpr (T::SizeAtCompileTime != Eigen::Dynamic)
      return T::Zero();
    else
      return T();
  } else {
    return T{};
  }
}

/// True if every double of `value` is finite.
template <typename T>
bool PortValueIsFinite(const T& value) {
  if constexpr (std::is_same_v<T, double>) {
    return std::isfinite(value);
  } else if constexpr (std::is_base_of_v<Eigen::DenseBase<T>, T>) {
    return value.allFinite();
  } else {
    const int n = PortTraits<T>::Size(value);
    double small[64];
    // A large custom struct is flattened into a buffer that grows once (per thread) to its size.
    thread_local std::vector<double> large;
    double* buffer = small;
    if (n > 64) {
      if (static_cast<int>(large.size()) < n) large.resize(n);
      buffer = large.data();
    }
    PortTraits<T>::Flatten(value, buffer);
    for (int i = 0; i < n; ++i)
      if (!std::isfinite(buffer[i])) return false;
    return true;
  }
}

}  // namespace forcesync::systems
