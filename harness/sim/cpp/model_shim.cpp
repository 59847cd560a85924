// model_shim.cpp: the model side of model_abi.h, compiled into every
// Verilated model's shared object (harness/sim/src/cache.rs).
//
// The build writes `ports_gen.h` beside this file after verilating; it
// includes the model header and defines IVM_TOP (the class) and
// IVM_NAME (the top's name as a string literal) and IVM_PORTS(X), one
// X(name, bits, input) per port.

// ----- declarations -----
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "model_abi.h"
#include "ports_gen.h"
#include "verilated.h"
#if VM_TRACE
#include "verilated_fst_c.h"
#endif
#if VM_COVERAGE
#include "verilated_cov.h"
#endif

#define IVM_EXPORT extern "C" __attribute__((visibility("default")))

struct ivm {
    std::unique_ptr<VerilatedContext> ctx;
    std::unique_ptr<IVM_TOP> top;
    std::vector<ivm_port> ports;
#if VM_TRACE
    std::unique_ptr<VerilatedFstC> tfp;
#endif
    uint64_t ncycles = 0;
    // the clock level of the last half cycle (the harness starts the clock
    // low): a half to 1 after one to 0 is a rising edge, whatever else
    // wrote the clock port in between
    uint8_t level = 0;
    std::string err;
};

namespace {

// Verilator 5 keeps a per-thread "current context"; it must be this
// model's whenever the model runs, or scope destruction touches another.
inline void bind(ivm* m) { Verilated::threadContextp(m->ctx.get()); }

// ----- port table -----
// a scalar port is its member; a wide one (VlWide) is its word array
template <typename T>
void* port_ptr(T& member) { return static_cast<void*>(&member); }
template <std::size_t N>
void* port_ptr(VlWide<N>& member) { return static_cast<void*>(member.data()); }

void fill_ports(ivm* m) {
    IVM_TOP* t = m->top.get();
#define IVM_ADD(NAME, BITS, INPUT) m->ports.push_back(ivm_port{#NAME, port_ptr(t->NAME), BITS, INPUT});
    IVM_PORTS(IVM_ADD)
#undef IVM_ADD
}

int32_t fail(ivm* m, const std::string& msg) {
    m->err = msg;
    return 1;
}

int32_t check(ivm* m) {
    if (m->ctx->gotError())
        return fail(m, "simulation error ($stop, assertion or fatal) in " IVM_NAME " at time " +
                           std::to_string(m->ctx->time()));
    return 0;
}

void dump(ivm* m) {
#if VM_TRACE
    if (m->tfp) m->tfp->dump(m->ctx->time());
#else
    (void)m;
#endif
}

void set_bit(const ivm_port& p, uint8_t v) { *static_cast<CData*>(p.ptr) = v; }

// ----- the table's functions -----
ivm* create(int32_t rand_reset, uint32_t seed, char* err, size_t errlen) {
    try {
        auto m = std::make_unique<ivm>();
        m->ctx = std::make_unique<VerilatedContext>();
        m->ctx->fatalOnError(false);
        m->ctx->randReset(rand_reset);
        m->ctx->randSeed(static_cast<int>(seed));
#if VM_TRACE
        m->ctx->traceEverOn(true);
#endif
        bind(m.get());
        m->top = std::make_unique<IVM_TOP>(m->ctx.get(), "TOP");
        fill_ports(m.get());
        m->top->eval();
        if (check(m.get()) != 0) {
            std::snprintf(err, errlen, "%s", m->err.c_str());
            return nullptr;
        }
        return m.release();
    } catch (const std::exception& e) {
        std::snprintf(err, errlen, "%s", e.what());
    } catch (...) {
        std::snprintf(err, errlen, "unknown C++ exception creating " IVM_NAME);
    }
    return nullptr;
}

void destroy(ivm* m) {
    if (!m) return;
    bind(m);
#if VM_TRACE
    if (m->tfp) {
        m->tfp->close();
        m->tfp.reset();
    }
#endif
    m->top->final();
    m->top.reset();
    m->ctx.reset();
    delete m;
}

size_t port_count(const ivm* m) { return m->ports.size(); }
const ivm_port* port(const ivm* m, size_t idx) {
    return idx < m->ports.size() ? &m->ports[idx] : nullptr;
}

int32_t eval(ivm* m) {
    bind(m);
    m->top->eval();
    return check(m);
}

// half a cycle: the clock to `level`, an evaluation, half a period, a
// sample; a rise from low counts a cycle
inline int32_t half(ivm* m, const ivm_port& clk, uint8_t level) {
    const bool rise = level != 0 && m->level == 0;
    m->level = level;
    set_bit(clk, level);
    m->top->eval();
    m->ctx->timeInc(5);
    dump(m);
    if (rise) ++m->ncycles;
    return check(m);
}

int32_t clock_port(ivm* m, size_t clk_idx) {
    if (clk_idx >= m->ports.size() || m->ports[clk_idx].bits > 8)
        return fail(m, "clock port index out of range or wider than 8 bits");
    return 0;
}

int32_t tick(ivm* m, size_t clk_idx, uint32_t n) {
    if (clock_port(m, clk_idx) != 0) return 1;
    bind(m);
    const ivm_port& clk = m->ports[clk_idx];
    for (uint32_t i = 0; i < n; ++i) {
        if (half(m, clk, 0) != 0) return 1;
        if (half(m, clk, 1) != 0) return 1;
    }
    return 0;
}

int32_t edge(ivm* m, size_t clk_idx, int32_t level) {
    if (clock_port(m, clk_idx) != 0) return 1;
    bind(m);
    return half(m, m->ports[clk_idx], level != 0 ? 1 : 0);
}

uint64_t cycles(const ivm* m) { return m->ncycles; }

int32_t open_trace(ivm* m, const char* path) {
#if VM_TRACE
    bind(m);
    if (m->tfp) m->tfp->close();
    // the file must be writable: 5.048's FST writer reports isOpen() for a
    // path it cannot create, so the shim tries it first, on every release
    if (std::FILE* probe = std::fopen(path, "wb")) {
        std::fclose(probe);
    } else {
        return fail(m, std::string("cannot open FST file ") + path);
    }
    m->tfp = std::make_unique<VerilatedFstC>();
    m->top->trace(m->tfp.get(), 99);
    m->tfp->open(path);
    if (!m->tfp->isOpen()) {
        m->tfp.reset();
        return fail(m, std::string("cannot open FST file ") + path);
    }
    dump(m);
    return 0;
#else
    (void)path;
    return fail(m, "model " IVM_NAME " was built without tracing");
#endif
}

void close_trace(ivm* m) {
#if VM_TRACE
    if (m->tfp) {
        bind(m);
        m->tfp->close();
        m->tfp.reset();
    }
#else
    (void)m;
#endif
}

int32_t write_coverage(ivm* m, const char* path) {
    // VerilatedCovContext::write aborts the process when it cannot open the
    // file: try first, so that the failure is an error instead.
    std::FILE* probe = std::fopen(path, "w");
    if (!probe) return fail(m, std::string("cannot write coverage file ") + path);
#if VM_COVERAGE
    std::fclose(probe);
    bind(m);
    m->ctx->coveragep()->write(path);
#else
    // no coverage points in this build: the format line alone
    std::fputs("# SystemC::Coverage-3\n", probe);
    std::fclose(probe);
#endif
    return 0;
}

const char* error(const ivm* m) { return m->err.c_str(); }

const ivm_api API = {
    IVM_ABI_VERSION, IVM_NAME, VM_TRACE, VM_COVERAGE, create, destroy, port_count, port,
    eval, tick, edge, cycles, open_trace, close_trace, write_coverage, error,
};

}  // namespace

IVM_EXPORT const ivm_api* ivisnav_model_api(void) { return &API; }
