// sim.h: the C++ side of the Verilator bridge.
//
// SimModel owns one Verilated model (any top listed in build.rs), its
// VerilatedContext and an optional FST trace. Ports are reached through a
// table built at construction (generated from the Verilated header), so the
// Rust side addresses them by index after one name lookup.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rust/cxx.h"

class VerilatedContext;
class VerilatedFstC;

namespace ivisnav {

struct PortEntry {
    std::string name;
    void* ptr;      // CData/SData/IData/QData member of the model
    uint32_t bits;  // width in bits (above 64: a VlWide array of EData words)
    bool input;     // true for inputs
};

class SimModel {
  public:
    SimModel();
    ~SimModel();
    SimModel(const SimModel&) = delete;
    SimModel& operator=(const SimModel&) = delete;

    size_t port_count() const;
    rust::String port_name(size_t idx) const;
    uint32_t port_bits(size_t idx) const;
    bool port_is_input(size_t idx) const;
    void set(size_t idx, uint64_t value);
    uint64_t get(size_t idx) const;
    // 32-bit word w of a port (ports wider than 64 bits; word 0 = LSBs)
    void set_word(size_t idx, size_t w, uint32_t value);
    uint32_t get_word(size_t idx, size_t w) const;

    // Evaluate combinational settling; throws on $stop / assertion / error.
    void eval();
    // n full clock cycles on port clk_idx: rising edge, then falling edge.
    void tick(size_t clk_idx, uint32_t n);
    uint64_t cycles() const;
    void open_trace(rust::Str path);
    void close_trace();
    // Writes the context's coverage points (a --coverage build; empty
    // otherwise) in Verilator's coverage.dat format; throws if the file
    // cannot be created.
    void write_coverage(rust::Str path);
    rust::String top_name() const;

    // ----- filled in by the generated factories -----
    std::unique_ptr<VerilatedContext> ctx;
    std::shared_ptr<void> top;  // the V<top> object (destroyed before ctx)
    std::function<void()> eval_fn;
    std::function<void()> final_fn;
    std::function<void(VerilatedFstC*)> trace_fn;
    std::vector<PortEntry> ports;
    std::string name;
    bool trace_enabled = false;

    // throws std::runtime_error if the context saw an error
    void check() const;

  private:
    void dump();
    std::unique_ptr<VerilatedFstC> tfp;
    uint64_t ncycles = 0;
};

std::unique_ptr<SimModel> new_model(rust::Str top, int32_t rand_reset, uint32_t seed,
                                    bool trace_enabled);
rust::Vec<rust::String> model_names();

// Implemented in the generated file: returns nullptr for an unknown top.
std::unique_ptr<SimModel> make_generated(const std::string& top, VerilatedContext* ctx);
std::vector<std::string> generated_names();

}  // namespace ivisnav
