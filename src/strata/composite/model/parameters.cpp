#include "strata/composite/model/parameters.hpp"

namespace strata::model {

PixelCosts development_machine_costs() {
  PixelCosts c;
  // The median of three calibrations (load average 4 to 6 on the 2 cores), 18 December 2026. A
  // received message is read in place, so decoding costs per run, not per pixel: too little to time.
  c.blend_dense = 2.96e-9;
  c.blend_active = 3.09e-9;
  c.encode_scan = 6.95e-9;
  c.encode_active = 1.11e-9;
  c.decode_active = 0.0;
  c.copy = 2.51e-9;
  return c;
}

Network infiniband_100g() { return {"100 Gb/s InfiniBand", 1e-6, 12.5e9, 12.5e9, 4, 0}; }

Network ethernet_10g() { return {"10 GbE", 20e-6, 1.25e9, 1.25e9, 4, 0}; }

Network this_machine(int ranks, bool in_process) {
  if (in_process) return {"in-process threads", 10e-6, 1e15, 1e15, ranks, 2};
  return {"Open MPI shared memory", 5e-6, 3e9, 3e9, ranks, 2};
}

// `strata bench composite-model --partials DIR`: shares 1/64, 1/32, ..., 1 of 64 bricks' partials.
Coverage ml256_coverage() {
  return {"ml256",
          {{1.0 / 64, 0.024, 0.042}, {1.0 / 32, 0.041, 0.070}, {1.0 / 16, 0.066, 0.111}, {1.0 / 8, 0.097, 0.164},
           {1.0 / 4, 0.157, 0.262}, {1.0 / 2, 0.270, 0.470}, {1.0, 0.388, 0.668}},
          false};
}

Coverage sparse_coverage() {
  return {"sparse",
          {{1.0 / 64, 0.001, 0.034}, {1.0 / 32, 0.001, 0.053}, {1.0 / 16, 0.003, 0.083}, {1.0 / 8, 0.006, 0.130},
           {1.0 / 4, 0.009, 0.209}, {1.0 / 2, 0.012, 0.332}, {1.0, 0.017, 0.525}},
          false};
}

Coverage full_coverage() { return {"full", {{1.0, 1.0, 1.0}}, false}; }

}  // namespace strata::model
