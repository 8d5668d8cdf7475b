#include "systems/framework/flat_system.h"

#include <algorithm>
#include <functional>
#include <queue>
#include <set>

#include "systems/framework/diagram.h"
#include "systems/framework/framework_error.h"
#include "systems/framework/leaf_system.h"

namespace forcesync::systems {

FlatSystem::FlatSystem(const System& root, bool assign_indices) : root_(&root) {
  CollectLeaves(root);
  for (Leaf& leaf : leaves_) {
    const LeafSystem& s = *leaf.system;
    for (int i = 0; i < s.num_input_ports(); ++i) {
      const InputPortBase& in = s.input_port(i);
      const Source src = ResolveInput(in);
      const int want = in.size();
      const int have = src >= 0 ? outputs_[src]->size() : root.input_port(-1 - src).size();
      if (want != have)
        throw DiagramError(
            "size mismatch: input port " + in.FullName() + " has size " + std::to_string(want) +
            " but its source " +
            (src >= 0 ? outputs_[src]->FullName() : root.input_port(-1 - src).FullName()) +
            " has size " + std::to_string(have));
      leaf.input_sources.push_back(src);
    }
  }
  for (int i = 0; i < root.num_output_ports(); ++i)
    root_output_sources_.push_back(FlatOutputIndex(root.output_port(i)));
  SortOutputs();
  ScheduleUpdates();
  // Only DiagramBuilder::Build() asks for this, on systems it owns and is still assembling.
  if (assign_indices)
    for (size_t l = 0; l < leaves_.size(); ++l) {
      const Leaf& leaf = leaves_[l];
      const_cast<LeafSystem*>(leaf.system)->layout_ = {static_cast<int>(l), leaf.xc_begin,
                                                       leaf.xd_begin,       leaf.cache_begin,
                                                       leaf.p_begin,        leaf.input_begin};
    }
}

void FlatSystem::CollectLeaves(const System& system) {
  if (system.is_diagram()) {
    const auto& d = static_cast<const Diagram&>(system);
    for (int i = 0; i < d.num_subsystems(); ++i) CollectLeaves(d.subsystem(i));
    return;
  }
  const auto& s = static_cast<const LeafSystem&>(system);
  Leaf leaf{&s,
            num_xc_,
            s.continuous_state_size(),
            num_xd_,
            s.discrete_state_size(),
            num_cache_,
            s.cache_size(),
            num_p_,
            static_cast<int>(s.numeric_parameters().size()),
            static_cast<int>(outputs_.size()),
            num_inputs_,
            {}};
  num_inputs_ += s.num_input_ports();
  num_xc_ += leaf.xc_size;
  num_xd_ += leaf.xd_size;
  num_cache_ += leaf.cache_size;
  num_p_ += leaf.p_size;
  const int index = static_cast<int>(leaves_.size());
  leaf_index_[&s] = index;
  if (leaf.xc_size > 0) continuous_leaves_.push_back(index);
  for (int k = 0; k < s.num_output_ports(); ++k) {
    outputs_.push_back(&s.output_port(k));
    output_leaf_.push_back(index);
  }
  leaves_.push_back(std::move(leaf));
}

int FlatSystem::LeafIndexOf(const System& system) const {
  auto it = leaf_index_.find(&system);
  return it == leaf_index_.end() ? -1 : it->second;
}

const OutputPortBase& FlatSystem::ResolveOutput(const OutputPortBase& port) const {
  const OutputPortBase* p = &port;
  while (p->system().is_diagram())
    p = &static_cast<const Diagram&>(p->system()).ExportedOutputSource(p->index());
  return *p;
}

int FlatSystem::FlatOutputIndex(const OutputPortBase& port) const {
  const OutputPortBase& leaf_port = ResolveOutput(port);
  const int leaf = LeafIndexOf(leaf_port.system());
  return leaf < 0 ? -1 : leaves_[leaf].output_begin + leaf_port.index();
}

FlatSystem::Source FlatSystem::ResolveInput(const InputPortBase& port) const {
  const InputPortBase* p = &port;
  while (true) {
    const System& owner = p->system();
    if (&owner == root_) return -1 - p->index();
    const Diagram* d = owner.parent();
    if (d == nullptr)
      throw DiagramError("input port " + p->FullName() + " is outside the diagram '" +
                         root_->name() + "'");
    if (const OutputPortBase* src = d->SourceOf(*p)) {
      const int index = FlatOutputIndex(*src);
      if (index < 0)
        throw DiagramError("input port " + p->FullName() + " is connected to " + src->FullName() +
                           ", which is outside the diagram '" + root_->name() + "'");
      return index;
    }
    const int exported = d->ExportedInputOf(*p);
    if (exported < 0) throw DiagramError("input port " + p->FullName() + " is not connected");
    p = &d->input_port(exported);
  }
}

void FlatSystem::SortOutputs() {
  const int n = static_cast<int>(outputs_.size());
  // Edge s → o when o reads (feedthrough) an input whose source is leaf output s.
  std::vector<std::vector<int>> successors(n);
  std::vector<std::vector<std::pair<int, int>>> predecessors(n);  // (source, input index)
  std::vector<int> pending(n, 0);
  for (int o = 0; o < n; ++o) {
    const Leaf& leaf = leaves_[output_leaf_[o]];
    const Feedthrough& ft = outputs_[o]->feedthrough();
    for (size_t i = 0; i < leaf.input_sources.size(); ++i) {
      const Source s = leaf.input_sources[i];
      if (s < 0 || !ft.Reads(static_cast<int>(i))) continue;
      successors[s].push_back(o);
      predecessors[o].push_back({s, static_cast<int>(i)});
      ++pending[o];
    }
  }
  std::priority_queue<int, std::vector<int>, std::greater<int>> ready;
  for (int o = 0; o < n; ++o)
    if (pending[o] == 0) ready.push(o);
  while (!ready.empty()) {
    const int o = ready.top();
    ready.pop();
    eval_order_.push_back(o);
    for (int next : successors[o])
      if (--pending[next] == 0) ready.push(next);
  }
  if (static_cast<int>(eval_order_.size()) == n) {
    eval_rank_.assign(n, 0);
    for (int r = 0; r < n; ++r) eval_rank_[eval_order_[r]] = r;
    std::vector<char> varies(n, 0);
    for (int o : eval_order_) {
      varies[o] = !outputs_[o]->feedthrough().time_invariant();
      for (const auto& [s, input] : predecessors[o]) varies[o] |= varies[s];
      if (varies[o]) continuous_eval_order_.push_back(o);
    }
    // Outputs read by derivative functions: the sources of continuous leaves' inputs, and what
    // those read through feedthrough.
    std::vector<char> needed(n, 0);
    for (int l : continuous_leaves_)
      for (Source s : leaves_[l].input_sources)
        if (s >= 0) needed[s] = 1;
    for (auto it = eval_order_.rbegin(); it != eval_order_.rend(); ++it)
      if (needed[*it])
        for (const auto& [s, input] : predecessors[*it]) needed[s] = 1;
    for (int o : continuous_eval_order_)
      if (needed[o]) derivative_eval_order_.push_back(o);
    return;
  }
  // A loop: walk back along unresolved predecessors from a blocked output until one repeats.
  int start = 0;
  while (pending[start] == 0) ++start;
  std::vector<int> visit_step(n, -1);
  std::vector<std::pair<int, int>> walk;  // (output, input index by which it reads the next one)
  int o = start;
  while (visit_step[o] < 0) {
    visit_step[o] = static_cast<int>(walk.size());
    for (const auto& [s, input] : predecessors[o]) {
      if (pending[s] > 0) {
        walk.push_back({o, input});
        o = s;
        break;
      }
    }
  }
  // walk[visit_step[o]..] is the loop, listed against the data flow; print it along the flow.
  std::string message = "algebraic loop: ";
  std::vector<std::pair<int, int>> loop(walk.begin() + visit_step[o], walk.end());
  std::reverse(loop.begin(), loop.end());
  message += outputs_[o]->FullName();
  for (const auto& [out, input] : loop) {
    const LeafSystem& s = *leaves_[output_leaf_[out]].system;
    message += " -> " + s.input_port(input).FullName() + " -> " + outputs_[out]->FullName();
  }
  throw DiagramError(message +
                     " (every port in it has direct feedthrough; break it with a block whose "
                     "output depends on state only, e.g. a delay or a zero-order hold)");
}

void FlatSystem::ScheduleUpdates() {
  const int n = static_cast<int>(outputs_.size());
  std::vector<std::vector<int>> successors(n);
  for (int o = 0; o < n; ++o) {
    const Leaf& leaf = leaves_[output_leaf_[o]];
    const Feedthrough& ft = outputs_[o]->feedthrough();
    for (size_t i = 0; i < leaf.input_sources.size(); ++i)
      if (leaf.input_sources[i] >= 0 && ft.Reads(static_cast<int>(i)))
        successors[leaf.input_sources[i]].push_back(o);
  }
  // For each leaf with updates: the outputs that change when its discrete state changes.
  std::vector<int> updating;
  std::vector<std::vector<int>> affected(leaves_.size());
  for (size_t l = 0; l < leaves_.size(); ++l) {
    if (leaves_[l].system->periodic_updates().empty()) continue;
    updating.push_back(static_cast<int>(l));
    std::vector<char> mark(n, 0);
    std::vector<int> stack;
    for (int k = 0; k < leaves_[l].system->num_output_ports(); ++k) {
      mark[leaves_[l].output_begin + k] = 1;
      stack.push_back(leaves_[l].output_begin + k);
    }
    while (!stack.empty()) {
      const int o = stack.back();
      stack.pop_back();
      for (int next : successors[o])
        if (!mark[next]) {
          mark[next] = 1;
          stack.push_back(next);
        }
    }
    for (int o = 0; o < n; ++o)
      if (mark[o]) affected[l].push_back(o);
    std::sort(affected[l].begin(), affected[l].end(),
              [&](int a, int b) { return eval_rank_[a] < eval_rank_[b]; });
  }
  // Update order: M after L when an input that an update of M reads carries an output that L's
  // update changes. Ties and loops are broken by leaf index (the order in which blocks were added).
  auto update_reads = [&](int m, int input) {
    for (const auto& u : leaves_[m].system->periodic_updates())
      if (u.reads.Reads(input)) return true;
    return false;
  };
  std::set<int> remaining(updating.begin(), updating.end());
  auto depends_on = [&](int m, int l) {
    if (m == l) return false;
    const auto& sources = leaves_[m].input_sources;
    for (size_t i = 0; i < sources.size(); ++i) {
      const Source s = sources[i];
      if (s >= 0 && update_reads(m, static_cast<int>(i)) &&
          std::binary_search(affected[l].begin(), affected[l].end(), s,
                             [&](int a, int b) { return eval_rank_[a] < eval_rank_[b]; }))
        return true;
    }
    return false;
  };
  std::vector<int> order;
  while (!remaining.empty()) {
    int pick = -1;
    for (int m : remaining) {
      bool blocked = false;
      for (int l : remaining)
        if (depends_on(m, l)) {
          blocked = true;
          break;
        }
      if (!blocked) {
        pick = m;
        break;
      }
    }
    if (pick < 0) pick = *remaining.begin();
    order.push_back(pick);
    remaining.erase(pick);
  }
  auto group_of = [&](double period, double offset) -> EventGroup& {
    auto group = std::find_if(groups_.begin(), groups_.end(), [&](const EventGroup& g) {
      return g.period == period && g.offset == offset;
    });
    if (group != groups_.end()) return *group;
    groups_.push_back({period, offset, {}, {}});
    return groups_.back();
  };
  for (int l : order) {
    const auto& events = leaves_[l].system->periodic_updates();
    for (size_t e = 0; e < events.size(); ++e) {
      const int index = static_cast<int>(updates_.size());
      updates_.push_back(
          {l, static_cast<int>(e), events[e].period, events[e].offset, affected[l], {}});
      group_of(events[e].period, events[e].offset).updates.push_back(index);
    }
  }
  // What must be fresh right after each update: what the updates after it read (through
  // feedthrough chains), and its own outputs (checked for NaN/Inf at once).
  std::vector<std::vector<int>> feeds(n);  // o → the outputs o reads through feedthrough
  for (int o = 0; o < n; ++o) {
    const Leaf& leaf = leaves_[output_leaf_[o]];
    const Feedthrough& ft = outputs_[o]->feedthrough();
    for (size_t i = 0; i < leaf.input_sources.size(); ++i)
      if (leaf.input_sources[i] >= 0 && ft.Reads(static_cast<int>(i)))
        feeds[o].push_back(leaf.input_sources[i]);
  }
  std::vector<char> needed(n, 0);
  for (int u = static_cast<int>(updates_.size()) - 1; u >= 0; --u) {
    Update& update = updates_[u];
    const Leaf& leaf = leaves_[update.leaf];
    for (int o : update.affected)
      if (needed[o] || output_leaf_[o] == update.leaf) update.recompute.push_back(o);
    // From here back, this update's inputs are needed too.
    const auto& reads = leaf.system->periodic_updates()[update.event].reads;
    std::vector<int> stack;
    for (size_t i = 0; i < leaf.input_sources.size(); ++i)
      if (leaf.input_sources[i] >= 0 && reads.Reads(static_cast<int>(i)))
        stack.push_back(leaf.input_sources[i]);
    while (!stack.empty()) {
      const int o = stack.back();
      stack.pop_back();
      if (needed[o]) continue;
      needed[o] = 1;
      for (int p : feeds[o]) stack.push_back(p);
    }
  }
  // Publishes: blocks in update order, then the blocks without updates in insertion order.
  std::vector<int> publish_order = order;
  for (size_t l = 0; l < leaves_.size(); ++l)
    if (leaves_[l].system->periodic_updates().empty()) publish_order.push_back(static_cast<int>(l));
  for (int l : publish_order) {
    const auto& events = leaves_[l].system->periodic_publishes();
    for (size_t e = 0; e < events.size(); ++e) {
      const int index = static_cast<int>(publishes_.size());
      publishes_.push_back({l, static_cast<int>(e), events[e].period, events[e].offset});
      group_of(events[e].period, events[e].offset).publishes.push_back(index);
    }
  }
}

}  // namespace forcesync::systems
