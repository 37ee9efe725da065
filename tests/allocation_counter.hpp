#pragma once
// Counts the heap allocations made by this thread while a scope is alive: every global operator
// new (replaced in main.cpp) and every Eigen allocation (reported through eigen_checks.hpp).

#include <Eigen/Core>

#include <cstddef>

namespace partrace::test {

/// Heap allocations made by the current thread since it started (maintained by main.cpp).
std::size_t& thread_allocation_count();

/// Forbids Eigen heap allocation and counts every allocation of this thread during its lifetime.
class AllocationCounter {
 public:
  AllocationCounter() : start_(thread_allocation_count()) { Eigen::internal::set_is_malloc_allowed(false); }
  ~AllocationCounter() { Eigen::internal::set_is_malloc_allowed(true); }
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;

  /// Allocations since construction.
  std::size_t count() const { return thread_allocation_count() - start_; }

 private:
  std::size_t start_;
};

}  // namespace partrace::test
