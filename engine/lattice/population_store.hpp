// Storage of the distribution functions: 19 arrays, updated in place (AA pattern).
//
// All 19 arrays live in one block backed by transparent huge pages, and their starts are
// staggered by 576 bytes (9 cache lines) per array: 19 streams that all start on a common 2 MiB
// boundary fall into the same cache sets and DRAM banks and lose up to half the bandwidth here
// (measured, see shared/NOTES.md). The bandwidth ceiling of `settler bench lattice` is measured
// on these very arrays.
#pragma once

#include <array>
#include <cstddef>
#include <utility>

#include "lattice/d3q19.hpp"
#include "lattice/half.hpp"

namespace settler::lattice {

// One anonymous mmap region, huge-page advised, 2 MiB aligned, zero filled.
class HugeBlock {
 public:
  HugeBlock() = default;
  explicit HugeBlock(std::size_t bytes);
  ~HugeBlock();
  HugeBlock(HugeBlock&& o) noexcept { *this = std::move(o); }
  HugeBlock& operator=(HugeBlock&& o) noexcept;
  HugeBlock(const HugeBlock&) = delete;
  HugeBlock& operator=(const HugeBlock&) = delete;
  std::byte* data() const { return aligned_; }
  std::size_t size() const { return size_; }

 private:
  void* map_ = nullptr;
  std::size_t map_bytes_ = 0;
  std::byte* aligned_ = nullptr;
  std::size_t size_ = 0;
};

template <class T>
class PopulationStore {
 public:
  static constexpr std::size_t kStaggerBytes = 576;
  static constexpr std::size_t kGuardBytes = 64;

  explicit PopulationStore(std::size_t elems_per_array);

  T* array(int q) const { return arrays_[q]; }
  const std::array<T*, d3q19::kQ>& arrays() const { return arrays_; }
  std::size_t elems_per_array() const { return elems_; }
  std::size_t bytes_reserved() const { return block_.size(); }

 private:
  std::size_t elems_;
  HugeBlock block_;
  std::array<T*, d3q19::kQ> arrays_{};
};

}  // namespace settler::lattice
