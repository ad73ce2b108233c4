#pragma once
// A search tree as a flat arena (VAMP's layout): node i's configuration is the nq doubles at
// configs()[i*nq], its parent an index (kNoParent for the root). Nodes are only appended, so a
// parent's index is always smaller than its children's; no node is a heap object and storage
// grows geometrically, so a query allocates O(log n) times at most (none once a reused
// workspace has grown to the query's size).
//
// Nodes can be pruned (marked dead with all their descendants) when an edge that the checker
// accepted fails the finer re-validation of a candidate path (agp/planning/path.hpp); dead nodes
// stay in the arena but nearest-neighbour queries skip them.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "agp/core/error.hpp"
#include "agp/core/types.hpp"

namespace agp {

using NodeIndex = std::uint32_t;
inline constexpr NodeIndex kNoParent = std::numeric_limits<NodeIndex>::max();

class Tree {
 public:
  Tree() = default;

  // Empties the tree and makes `root` its only node; keeps the capacity and reserves room for
  // `expected_nodes` nodes.
  void reset(ConfigView root, std::size_t expected_nodes = 0) {
    nq_ = root.size();
    configs_.clear();
    parents_.clear();
    alive_.clear();
    num_alive_ = 0;
    if (expected_nodes > 0) reserve(expected_nodes);
    add(root, kNoParent);
  }

  void reserve(std::size_t nodes) {
    configs_.reserve(nodes * nq_);
    parents_.reserve(nodes);
    alive_.reserve(nodes);
  }

  NodeIndex add(ConfigView q, NodeIndex parent) {
    AGP_DEBUG_ASSERT(q.size() == nq_,
                     "configuration of " << q.size() << " values, tree has " << nq_);
    AGP_DEBUG_ASSERT(parent == kNoParent || parent < parents_.size(), "bad parent " << parent);
    AGP_DEBUG_ASSERT(parent == kNoParent || alive_[parent] != 0,
                     "parent " << parent << " is pruned");
    const auto index = static_cast<NodeIndex>(parents_.size());
    configs_.insert(configs_.end(), q.begin(), q.end());
    parents_.push_back(parent);
    alive_.push_back(1);
    ++num_alive_;
    return index;
  }

  std::size_t size() const { return parents_.size(); }
  std::size_t num_alive() const { return num_alive_; }
  std::size_t nq() const { return nq_; }
  bool empty() const { return parents_.empty(); }

  ConfigView config(NodeIndex i) const {
    return ConfigView(configs_.data() + static_cast<std::size_t>(i) * nq_, nq_);
  }
  NodeIndex parent(NodeIndex i) const { return parents_[i]; }
  bool alive(NodeIndex i) const { return alive_[i] != 0; }
  NodeIndex root() const { return 0; }

  // Flat storage, for nearest-neighbour scans.
  const double* configs() const { return configs_.data(); }
  const std::uint8_t* alive_flags() const { return alive_.data(); }

  // Marks node i and all its descendants dead. Children have larger indices than their parent,
  // so one forward sweep from i finds every descendant. The root cannot be pruned.
  void prune(NodeIndex i) {
    AGP_ASSERT(i != 0 && i < size(), "cannot prune node " << i << " of a tree of " << size());
    if (!alive(i)) return;
    alive_[i] = 0;
    --num_alive_;
    for (std::size_t k = static_cast<std::size_t>(i) + 1; k < parents_.size(); ++k) {
      if (alive_[k] != 0 && alive_[parents_[k]] == 0) {
        alive_[k] = 0;
        --num_alive_;
      }
    }
  }

  // Number of nodes on the branch from the root to i (both included).
  std::size_t depth(NodeIndex i) const {
    std::size_t d = 1;
    for (NodeIndex k = i; parents_[k] != kNoParent; k = parents_[k]) ++d;
    return d;
  }

 private:
  std::size_t nq_ = 0;
  std::vector<double> configs_;
  std::vector<NodeIndex> parents_;
  std::vector<std::uint8_t> alive_;
  std::size_t num_alive_ = 0;
};

}  // namespace agp
