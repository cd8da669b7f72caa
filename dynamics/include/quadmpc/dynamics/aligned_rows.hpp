#pragma once
// A row-major matrix whose storage starts on a cache line (64 bytes).
//
// The derivative solves sweep rows of these matrices with 32-byte vector loads and stores.
// Eigen's heap storage is only 16-byte aligned in a portable build, so where a matrix landed
// decided whether every other access straddled two cache lines: the same call ran about 4 %
// slower or faster depending on the heap layout. With the start on a cache line and rows of a
// multiple of four doubles (2·nv for the derivative matrices), no access straddles one.
//
// It behaves as an Eigen::Map of a RowMatrixX over its own storage: any expression reads it
// and writes into it at its size; copies are deep.
#include <cstddef>
#include <memory>

#include <Eigen/Core>

namespace quadmpc::dynamics {

using RowMatrixX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

namespace detail {

// Owns rows·cols doubles on a cache line. A separate base, so that it is built before the Map
// that points into it.
class CacheLineBuffer {
 public:
  explicit CacheLineBuffer(Eigen::Index size);
  CacheLineBuffer(const CacheLineBuffer& other);
  CacheLineBuffer& operator=(const CacheLineBuffer&) = delete;

 protected:
  double* buffer() const { return storage_.get(); }
  void reallocate(Eigen::Index size);

 private:
  struct Free {
    void operator()(double* p) const noexcept;
  };
  std::unique_ptr<double[], Free> storage_;
  Eigen::Index size_ = 0;
};

}  // namespace detail

class AlignedRowMatrix : private detail::CacheLineBuffer,
                         public Eigen::Map<RowMatrixX, Eigen::Aligned64> {
  using Map = Eigen::Map<RowMatrixX, Eigen::Aligned64>;

 public:
  AlignedRowMatrix() : AlignedRowMatrix(0, 0) {}
  // rows x cols of zeros.
  AlignedRowMatrix(Eigen::Index rows, Eigen::Index cols);
  AlignedRowMatrix(const AlignedRowMatrix& other);
  // Takes the other's size (reallocating when it differs) and values.
  AlignedRowMatrix& operator=(const AlignedRowMatrix& other);
  // Expressions of the same size, as into any Map.
  using Map::operator=;
};

}  // namespace quadmpc::dynamics
