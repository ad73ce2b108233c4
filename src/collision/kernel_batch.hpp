#pragma once
// The batch kernel behind a small table of entry points (private to src/collision), so that
// it can be compiled for more than one instruction set and picked when the checker is built: the
// portable baseline (SSE2 on x86-64, 8 lanes, kernel_batch.cpp) and, on x86-64, AVX (8 lanes,
// kernel_batch_avx.cpp, compiled under `#pragma GCC target("avx")`) and AVX-512 (16 lanes, one
// 512-bit vector, kernel_batch_avx512.cpp), each used only when the CPU and the OS support it.
// The binary stays portable; no -march flag is involved. Both builds perform the same IEEE float
// operations (no contraction into multiply-adds: the library is compiled as ISO C++, where GCC
// does not contract), so they give the same answers as each other and as the scalar path.
// AGP_COLLISION_SIMD=base in the environment forces the baseline, AGP_COLLISION_SIMD=avx the AVX
// build (when supported).

#include <memory>

#include "kernel_data.hpp"

namespace agp::collision_detail {

// Scratch of one instruction set's kernel (its lane type's workspace).
struct BatchScratch {
  virtual ~BatchScratch() = default;
  virtual std::unique_ptr<BatchScratch> clone() const = 0;
  virtual void resize(int bodies, int spheres, int links, int chunks, int nq) = 0;
};

// The widest batch any build uses (AVX-512: 16 lanes).
constexpr int kMaxBatchLanes = 16;

struct BatchKernel {
  const char* name;
  int lanes;  // configurations per run: 8, or 16 for AVX-512
  std::unique_ptr<BatchScratch> (*make_scratch)();
  // Checks the first `count` (1..lanes) configurations of `lanes` (nq rows of `lanes` floats; the
  // idle lanes are overwritten with lane 0). any_exit: stop at the first collision (edges). Returns
  // one bit per configuration in collision.
  unsigned (*check)(const KernelInput& in, BatchScratch& scratch, float* lanes, int count,
                    bool any_exit, KernelCounts& counts);
  // Forward kinematics of the sphere model only; returns lane 0 of sphere `sphere`'s x.
  float (*kinematics)(const KernelInput& in, BatchScratch& scratch, float* lanes, int count,
                      int sphere);
};

const BatchKernel& batch_kernel();           // the one the checker uses
const BatchKernel& baseline_batch_kernel();  // the portable build
const BatchKernel* avx_batch_kernel();       // nullptr when not built or not supported here
const BatchKernel* avx512_batch_kernel();    // likewise (16 lanes)

}  // namespace agp::collision_detail
