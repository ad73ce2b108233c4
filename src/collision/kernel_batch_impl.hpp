#pragma once
// The eight-lane entry points of kernel_batch.hpp for the instruction set the including
// translation unit compiles the lane code for (AGP_SIMD_NS).

#include <memory>

#include "kernel.hpp"
#include "kernel_batch.hpp"

namespace agp::collision_detail {
inline namespace AGP_SIMD_NS {
namespace {

struct Scratch8 final : BatchScratch {
  Workspace<F8> ws;
  std::unique_ptr<BatchScratch> clone() const override { return std::make_unique<Scratch8>(*this); }
  void resize(int bodies, int spheres, int links, int chunks, int nq) override {
    ws.resize(bodies, spheres, links, chunks, nq);
  }
};

std::unique_ptr<BatchScratch> make_scratch8() {
  return std::make_unique<Scratch8>();
}

void load_q(const KernelInput& in, Workspace<F8>& ws, float* lanes, int count) {
  for (int c = 0; c < in.nq; ++c) {
    float* row = lanes + static_cast<std::ptrdiff_t>(c) * kLanes;
    for (int l = count; l < kLanes; ++l) row[l] = row[0];  // idle lanes repeat lane 0
    ws.q[static_cast<std::size_t>(c)] = load8(row);
  }
}

unsigned check8(const KernelInput& in, BatchScratch& scratch, float* lanes, int count,
                bool any_exit, KernelCounts& counts) {
  Workspace<F8>& ws = static_cast<Scratch8&>(scratch).ws;
  load_q(in, ws, lanes, count);
  const M8 active = mask_first8(count);
  const M8 hit = any_exit ? run_kernel<F8, true>(in, ws, active, counts)
                          : run_kernel<F8, false>(in, ws, active, counts);
  return bits(hit & active);
}

float kinematics8(const KernelInput& in, BatchScratch& scratch, float* lanes, int count,
                  int sphere) {
  Workspace<F8>& ws = static_cast<Scratch8&>(scratch).ws;
  load_q(in, ws, lanes, count);
  sphere_kinematics(in, ws);
  return lane(ws.wx[static_cast<std::size_t>(sphere)], 0);
}

}  // namespace
}  // namespace AGP_SIMD_NS
}  // namespace agp::collision_detail
