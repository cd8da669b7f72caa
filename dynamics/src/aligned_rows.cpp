#include "quadmpc/dynamics/aligned_rows.hpp"

#include <algorithm>
#include <new>

namespace quadmpc::dynamics {
namespace detail {
namespace {

constexpr std::align_val_t kCacheLine{64};

double* allocateLines(Eigen::Index size) {
  if (size == 0) return nullptr;
  return static_cast<double*>(
      ::operator new(static_cast<std::size_t>(size) * sizeof(double), kCacheLine));
}

}  // namespace

void CacheLineBuffer::Free::operator()(double* p) const noexcept {
  ::operator delete(p, kCacheLine);
}

CacheLineBuffer::CacheLineBuffer(Eigen::Index size) : storage_(allocateLines(size)), size_(size) {
  std::fill_n(storage_.get(), size_, 0.0);
}

CacheLineBuffer::CacheLineBuffer(const CacheLineBuffer& other)
    : storage_(allocateLines(other.size_)), size_(other.size_) {
  std::copy_n(other.storage_.get(), size_, storage_.get());
}

void CacheLineBuffer::reallocate(Eigen::Index size) {
  storage_.reset(allocateLines(size));
  size_ = size;
}

}  // namespace detail

AlignedRowMatrix::AlignedRowMatrix(Eigen::Index rows, Eigen::Index cols)
    : CacheLineBuffer(rows * cols), Map(buffer(), rows, cols) {}

AlignedRowMatrix::AlignedRowMatrix(const AlignedRowMatrix& other)
    : CacheLineBuffer(other), Map(buffer(), other.rows(), other.cols()) {}

AlignedRowMatrix& AlignedRowMatrix::operator=(const AlignedRowMatrix& other) {
  if (this == &other) return *this;
  if (rows() != other.rows() || cols() != other.cols()) {
    reallocate(other.rows() * other.cols());
    // Re-seating a Map is done by constructing it again in place (Eigen's documented way).
    new (static_cast<Map*>(this)) Map(buffer(), other.rows(), other.cols());
  }
  Map::operator=(other);
  return *this;
}

}  // namespace quadmpc::dynamics
