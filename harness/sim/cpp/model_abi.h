// model_abi.h: the C interface between the harness and one Verilated model.
//
// Each RTL top is built on demand into a shared object of its own
// (harness/sim/src/cache.rs) from its Verilated C++, the Verilator runtime
// of the release that verilated it, and model_shim.cpp. The shared object
// exports one symbol, `ivisnav_model_api`, returning the table below; the
// loader (sim.cpp) reaches the model only through it. Plain C types only:
// no C++ object or exception crosses this boundary, so a model built by any
// Verilator release loads into the same harness.
#pragma once

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

// Bumped whenever the table below changes; the loader refuses a mismatch.
#define IVM_ABI_VERSION 2u

// One port of the top: `ptr` points into the model (CData/SData/IData/QData,
// or an array of 32-bit EData words above 64 bits).
typedef struct ivm_port {
    const char* name;
    void* ptr;
    uint32_t bits;
    int32_t input;  // 1 for inputs
} ivm_port;

typedef struct ivm ivm;  // one instance: a VerilatedContext and its top

typedef struct ivm_api {
    uint32_t abi;        // IVM_ABI_VERSION of the shim that built this table
    const char* prefix;  // the model's C++ class, V<name>
    int32_t traced;      // 1 when built with --trace-fst
    int32_t coverage;    // 1 when built with --coverage-*
    // rand_reset: 0 zeros, 1 ones, 2 random from seed. NULL on failure,
    // with a message in err.
    ivm* (*create)(int32_t rand_reset, uint32_t seed, char* err, size_t errlen);
    void (*destroy)(ivm*);
    size_t (*port_count)(const ivm*);
    const ivm_port* (*port)(const ivm*, size_t idx);
    // 0 on success; otherwise a message is left for `error`.
    int32_t (*eval)(ivm*);
    // n cycles on port clk_idx, each a falling edge, then a rising edge
    // (the clock rests high between cycles); a trace, if open, gets both.
    int32_t (*tick)(ivm*, size_t clk_idx, uint32_t n);
    // Half a cycle: the clock set to `level` (0 or 1), one evaluation,
    // half a period of time, a trace sample. A level of 1 after 0 is a
    // rising edge and counts a cycle. Inputs set before a falling half
    // settle in its evaluation, so a caller that samples outputs between
    // the halves needs no evaluation of its own (the AXI master does).
    int32_t (*edge)(ivm*, size_t clk_idx, int32_t level);
    uint64_t (*cycles)(const ivm*);
    int32_t (*open_trace)(ivm*, const char* path);
    void (*close_trace)(ivm*);
    int32_t (*write_coverage)(ivm*, const char* path);
    const char* (*error)(const ivm*);
} ivm_api;

typedef const ivm_api* (*ivm_api_fn)(void);

#ifdef __cplusplus
}
#endif
