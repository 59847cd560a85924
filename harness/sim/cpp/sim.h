// sim.h: the C++ side of the cxx bridge, the loader of Verilated models.
//
// Every RTL top is a shared object built on demand (harness/sim/src/cache.rs)
// that exports the C table of model_abi.h. SimModel opens one instance of
// one such object and forwards to it; port values are read and written
// straight through the pointers of the model's port table, so a port access
// costs what it did when the models were linked in statically.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ivisnav-sim/cpp/model_abi.h"
#include "rust/cxx.h"

namespace ivisnav {

class SimModel {
  public:
    SimModel(const ivm_api* api, ivm* inst, std::string name);
    ~SimModel();
    SimModel(const SimModel&) = delete;
    SimModel& operator=(const SimModel&) = delete;

    size_t port_count() const;
    rust::String port_name(size_t idx) const;
    uint32_t port_bits(size_t idx) const;
    bool port_is_input(size_t idx) const;
    // the address of the port's value in the model (model_abi.h's `ptr`),
    // valid as long as this instance lives
    size_t port_addr(size_t idx) const;
    // 32-bit word w of a port (ports wider than 64 bits; word 0 = LSBs)
    void set_word(size_t idx, size_t w, uint32_t value);
    uint32_t get_word(size_t idx, size_t w) const;

    // Evaluate combinational settling; throws on $stop / assertion / error.
    void eval();
    // n full clock cycles on port clk_idx: falling edge, then rising edge.
    void tick(size_t clk_idx, uint32_t n);
    // Half a cycle: the clock to `level`, one evaluation (model_abi.h).
    void edge(size_t clk_idx, bool level);
    uint64_t cycles() const;
    void open_trace(rust::Str path);
    void close_trace();
    // Writes the context's coverage points (a --coverage build; the format
    // line alone otherwise); throws if the file cannot be created.
    void write_coverage(rust::Str path);

  private:
    const ivm_port& port(size_t idx) const;
    [[noreturn]] void raise() const;
    const ivm_api* api;
    ivm* inst;
    std::string name;
    std::vector<ivm_port> ports;
};

// Opens the shared object at `lib` (once per process) and creates an
// instance of the top `name` in it.
// Writes the profile counters of the loaded library `lib`, built for
// profile generation (its pgo_dump.cpp export), to its .gcda files.
void dump_profile(rust::Str lib);

std::unique_ptr<SimModel> new_model(rust::Str lib, rust::Str name, int32_t rand_reset,
                                    uint32_t seed);

}  // namespace ivisnav
