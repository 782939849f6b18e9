// Huge-page backed, staggered storage of the populations (see population_store.hpp).
#include "lattice/population_store.hpp"

#include <sys/mman.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <new>
#include <stdexcept>
#include <string>

namespace settler::lattice {

namespace {
constexpr std::size_t kHuge = std::size_t{2} << 20;
std::size_t round_up(std::size_t v, std::size_t m) {
  return (v + m - 1) / m * m;
}
}  // namespace

HugeBlock::HugeBlock(std::size_t bytes) : size_(bytes) {
  map_bytes_ = round_up(bytes, kHuge) + kHuge;  // slack to align the start to 2 MiB
  map_ = mmap(nullptr, map_bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (map_ == MAP_FAILED) {
    map_ = nullptr;
    throw std::runtime_error("cannot reserve " + std::to_string(map_bytes_ >> 20) +
                             " MiB for the lattice: " + std::strerror(errno) +
                             " (reduce the resolution or use single precision)");
  }
  auto addr = reinterpret_cast<std::uintptr_t>(map_);
  aligned_ = reinterpret_cast<std::byte*>(round_up(addr, kHuge));
  // Advisory only: without THP the code is still correct, just slower.
  madvise(aligned_, round_up(bytes, kHuge), MADV_HUGEPAGE);
}

HugeBlock& HugeBlock::operator=(HugeBlock&& o) noexcept {
  if (this != &o) {
    if (map_) munmap(map_, map_bytes_);
    map_ = std::exchange(o.map_, nullptr);
    map_bytes_ = std::exchange(o.map_bytes_, 0);
    aligned_ = std::exchange(o.aligned_, nullptr);
    size_ = std::exchange(o.size_, 0);
  }
  return *this;
}

HugeBlock::~HugeBlock() {
  if (map_) munmap(map_, map_bytes_);
}

template <class T>
PopulationStore<T>::PopulationStore(std::size_t elems_per_array) : elems_(elems_per_array) {
  if (elems_per_array == 0) throw std::invalid_argument("population store needs cells");
  const std::size_t data_bytes = elems_per_array * sizeof(T) + 2 * kGuardBytes;
  const std::size_t slot = round_up(data_bytes, kHuge) + kStaggerBytes;
  block_ = HugeBlock(slot * d3q19::kQ + kHuge);
  for (int q = 0; q < d3q19::kQ; ++q)
    arrays_[q] = reinterpret_cast<T*>(block_.data() + slot * q + kGuardBytes);
}

template class PopulationStore<float>;
template class PopulationStore<double>;
template class PopulationStore<Fp16s>;

}  // namespace settler::lattice
