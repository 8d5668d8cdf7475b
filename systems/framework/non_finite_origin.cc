#include "systems/framework/non_finite_origin.h"

#include <cmath>

#include "systems/framework/context.h"
#include "systems/framework/flat_system.h"
#include "systems/framework/leaf_system.h"

namespace forcesync::systems {
namespace {

bool SliceIsFinite(const Eigen::VectorXd& v, int begin, int size) {
  for (int i = begin; i < begin + size; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

}  // namespace

int FindNonFiniteOrigin(const Context& context) {
  const FlatSystem& flat = context.flat();
  int first = -1;
  for (int i : flat.eval_order()) {
    if (context.output_value(i).AllFinite()) continue;
    if (first < 0) first = i;
    const OutputPortBase& port = *flat.outputs()[i];
    const int leaf_index = flat.LeafIndexOf(port.system());
    const FlatSystem::Leaf& leaf = flat.leaves()[leaf_index];
    bool origin = SliceIsFinite(context.continuous_state(), leaf.xc_begin, leaf.xc_size) &&
                  SliceIsFinite(context.discrete_state(), leaf.xd_begin, leaf.xd_size);
    const Context::LeafData& data = context.leaf_data(leaf_index);
    for (int k = 0; origin && k < data.input_size; ++k)
      if (port.feedthrough().Reads(k) && !context.input_source(data.input_begin + k)->AllFinite())
        origin = false;
    if (origin) return i;
  }
  return first;
}

}  // namespace forcesync::systems
