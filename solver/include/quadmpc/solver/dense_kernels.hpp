#pragma once
// Small dense kernels of the backward pass (ndx = 36, nu = 12 for a quadruped), on column-major
// storage. At these sizes Eigen's GEMM spends much of its time packing and in set-up, and its
// triangular products are slower still; these are single sweeps down contiguous columns with a
// block of the target held in registers, built for the baseline x86-64 and for x86-64-v3
// (AVX2, FMA) with the CPU choosing at load time (see src/simd_clones.hpp).
//
// None allocates; none accepts aliasing between the target and a source.
#include "quadmpc/solver/types.hpp"

namespace quadmpc::solver::kernels {

// Which entries of the target a product writes.
enum class Part { kFull, kLower };

// C += A·B (A: rows × k, B: k × cols). With Part::kLower only the entries on and below the
// diagonal of C are written (C(i, j), i ≥ j); the others are left untouched.
void addProduct(MatrixRef C, ConstMatrixRef A, ConstMatrixRef B, Part part = Part::kFull);
// C −= A·B, the same way.
void subtractProduct(MatrixRef C, ConstMatrixRef A, ConstMatrixRef B, Part part = Part::kFull);

// In-place Cholesky factorization A = L·Lᵀ of a symmetric positive-definite A of which the lower
// triangle is read; L overwrites it (the strict upper triangle is left untouched). Returns false,
// with A partly overwritten, when a pivot is not positive (or not a number).
bool choleskyInPlace(MatrixRef A);

// X ← X·(L·Lᵀ)⁻¹ for the lower-triangular factor L (n × n) of choleskyInPlace: solves on the
// columns of X (rows × n), which are contiguous, rather than on its rows.
void solveRightCholesky(ConstMatrixRef L, MatrixRef X);

// x ← (L·Lᵀ)⁻¹·x.
void solveCholesky(ConstMatrixRef L, VectorRef x);

}  // namespace quadmpc::solver::kernels
