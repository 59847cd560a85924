// sim.cpp: SimModel implementation (Verilator runtime glue).
#include "ivisnav-sim/cpp/sim.h"

#include <fstream>
#include <stdexcept>

#include "verilated.h"
#include "verilated_cov.h"
#include "verilated_fst_c.h"

namespace ivisnav {

SimModel::SimModel() = default;

// Verilator 5 keeps a per-thread "current context" that scope destruction
// and some runtime calls use. With several models in one thread (or a model
// moved between threads) it must point at this model's context whenever we
// call into the model, or destruction touches a freed context.
static inline void bind(VerilatedContext* ctx) { Verilated::threadContextp(ctx); }

SimModel::~SimModel() {
    if (ctx) bind(ctx.get());
    if (tfp) {
        tfp->close();
        tfp.reset();
    }
    if (final_fn) final_fn();
    top.reset();
    ctx.reset();
}

size_t SimModel::port_count() const { return ports.size(); }
rust::String SimModel::port_name(size_t idx) const { return rust::String(ports.at(idx).name); }
uint32_t SimModel::port_bits(size_t idx) const { return ports.at(idx).bits; }
bool SimModel::port_is_input(size_t idx) const { return ports.at(idx).input; }
rust::String SimModel::top_name() const { return rust::String(name); }

void SimModel::set_word(size_t idx, size_t w, uint32_t value) {
    const PortEntry& p = ports.at(idx);
    if (!p.input) throw std::runtime_error("port " + p.name + " is an output");
    const size_t words = (p.bits + 31) / 32;
    if (p.bits <= 64 || w >= words)
        throw std::runtime_error("port " + p.name + " has no word " + std::to_string(w));
    const uint32_t top = p.bits % 32;
    if (w + 1 == words && top != 0) value &= (1u << top) - 1;
    static_cast<EData*>(p.ptr)[w] = value;
}

uint32_t SimModel::get_word(size_t idx, size_t w) const {
    const PortEntry& p = ports.at(idx);
    const size_t words = (p.bits + 31) / 32;
    if (p.bits <= 64 || w >= words)
        throw std::runtime_error("port " + p.name + " has no word " + std::to_string(w));
    return static_cast<const EData*>(p.ptr)[w];
}

void SimModel::set(size_t idx, uint64_t value) {
    const PortEntry& p = ports.at(idx);
    if (!p.input) throw std::runtime_error("port " + p.name + " is an output");
    if (p.bits > 64) throw std::runtime_error("port " + p.name + " is wide: use set_word");
    const uint64_t mask = p.bits >= 64 ? ~0ULL : ((1ULL << p.bits) - 1);
    value &= mask;
    if (p.bits <= 8)
        *static_cast<CData*>(p.ptr) = static_cast<CData>(value);
    else if (p.bits <= 16)
        *static_cast<SData*>(p.ptr) = static_cast<SData>(value);
    else if (p.bits <= 32)
        *static_cast<IData*>(p.ptr) = static_cast<IData>(value);
    else
        *static_cast<QData*>(p.ptr) = static_cast<QData>(value);
}

uint64_t SimModel::get(size_t idx) const {
    const PortEntry& p = ports.at(idx);
    if (p.bits > 64) return static_cast<const EData*>(p.ptr)[0];
    if (p.bits <= 8) return *static_cast<const CData*>(p.ptr);
    if (p.bits <= 16) return *static_cast<const SData*>(p.ptr);
    if (p.bits <= 32) return *static_cast<const IData*>(p.ptr);
    return *static_cast<const QData*>(p.ptr);
}

void SimModel::check() const {
    if (ctx->gotError())
        throw std::runtime_error("simulation error ($stop, assertion or fatal) in " + name +
                                 " at time " + std::to_string(ctx->time()));
}

void SimModel::dump() {
    if (tfp) tfp->dump(ctx->time());
}

void SimModel::eval() {
    bind(ctx.get());
    eval_fn();
    check();
}

void SimModel::tick(size_t clk_idx, uint32_t n) {
    bind(ctx.get());
    for (uint32_t i = 0; i < n; ++i) {
        set(clk_idx, 1);
        eval_fn();
        ctx->timeInc(5);
        dump();
        set(clk_idx, 0);
        eval_fn();
        ctx->timeInc(5);
        dump();
        ++ncycles;
        check();
    }
}

uint64_t SimModel::cycles() const { return ncycles; }

void SimModel::open_trace(rust::Str path) {
    if (!trace_enabled)
        throw std::runtime_error("model " + name + " was created without tracing enabled");
    bind(ctx.get());
    if (tfp) tfp->close();
    tfp = std::make_unique<VerilatedFstC>();
    trace_fn(tfp.get());
    tfp->open(std::string(path).c_str());
    if (!tfp->isOpen()) {
        tfp.reset();
        throw std::runtime_error("cannot open FST file " + std::string(path));
    }
    dump();
}

void SimModel::close_trace() {
    if (tfp) {
        tfp->close();
        tfp.reset();
    }
}

void SimModel::write_coverage(rust::Str path) {
    const std::string p(path);
    // VerilatedCovContext::write aborts the process when it cannot open the
    // file: try first, so that the failure is an error instead.
    {
        std::ofstream probe(p);
        if (!probe) throw std::runtime_error("cannot write coverage file " + p);
    }
    bind(ctx.get());
    ctx->coveragep()->write(p.c_str());
}

std::unique_ptr<SimModel> new_model(rust::Str top, int32_t rand_reset, uint32_t seed,
                                    bool trace_enabled) {
    auto ctx = std::make_unique<VerilatedContext>();
    ctx->fatalOnError(false);
    ctx->randReset(rand_reset);
    ctx->randSeed(static_cast<int>(seed));
    if (trace_enabled) ctx->traceEverOn(true);
    VerilatedContext* raw = ctx.get();
    bind(raw);
    std::unique_ptr<SimModel> m = make_generated(std::string(top), raw);
    if (!m) throw std::runtime_error("unknown Verilated top '" + std::string(top) + "'");
    m->ctx = std::move(ctx);
    m->trace_enabled = trace_enabled;
    m->eval_fn();
    m->check();
    return m;
}

rust::Vec<rust::String> model_names() {
    rust::Vec<rust::String> out;
    for (const auto& n : generated_names()) out.push_back(rust::String(n));
    return out;
}

}  // namespace ivisnav
