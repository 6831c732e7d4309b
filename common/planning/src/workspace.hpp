#pragma once
// Storage helpers of the planners' per-thread workspaces. Not part of the public API.

#include <cstddef>
#include <vector>

namespace vantage::detail {

/// Resizes only upwards (no re-initialisation of storage that is overwritten anyway).
template <typename V>
void grow_to(V& v, std::size_t size) {
  if (v.size() < size) v.resize(size);
}

/// Workspace vectors are kept between plans (no allocation per plan) unless they grew large.
template <typename V>
void release_if_large(V& v) {
  if (v.capacity() * sizeof(typename V::value_type) > (std::size_t{8} << 20)) V().swap(v);
}

}  // namespace vantage::detail
