// sim.cpp: SimModel, the loader side of model_abi.h.
#include "ivisnav-sim/cpp/sim.h"

#include <dlfcn.h>

#include <map>
#include <mutex>
#include <stdexcept>

namespace ivisnav {

// ----- shared objects, opened once per process and never closed -----
// (a Verilator runtime holds static state that must outlive every model)
static const ivm_api* open_api(const std::string& lib) {
    static std::mutex lock;
    static std::map<std::string, const ivm_api*> opened;
    std::lock_guard<std::mutex> guard(lock);
    auto it = opened.find(lib);
    if (it != opened.end()) return it->second;
    // RTLD_LOCAL: each model keeps its own copy of the Verilator runtime
    void* h = dlopen(lib.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) throw std::runtime_error("cannot load model " + lib + ": " + dlerror());
    auto fn = reinterpret_cast<ivm_api_fn>(dlsym(h, "ivisnav_model_api"));
    if (!fn) throw std::runtime_error(lib + " exports no ivisnav_model_api");
    const ivm_api* api = fn();
    if (!api || api->abi != IVM_ABI_VERSION)
        throw std::runtime_error(lib + ": model ABI " + std::to_string(api ? api->abi : 0) +
                                 ", this harness needs " + std::to_string(IVM_ABI_VERSION));
    opened.emplace(lib, api);
    return api;
}

// ----- one instance -----
SimModel::SimModel(const ivm_api* a, ivm* i, std::string n) : api(a), inst(i), name(std::move(n)) {
    const size_t count = api->port_count(inst);
    for (size_t k = 0; k < count; ++k) ports.push_back(*api->port(inst, k));
}

SimModel::~SimModel() { api->destroy(inst); }

const ivm_port& SimModel::port(size_t idx) const { return ports.at(idx); }
void SimModel::raise() const { throw std::runtime_error(api->error(inst)); }

size_t SimModel::port_count() const { return ports.size(); }
rust::String SimModel::port_name(size_t idx) const { return rust::String(port(idx).name); }
uint32_t SimModel::port_bits(size_t idx) const { return port(idx).bits; }
bool SimModel::port_is_input(size_t idx) const { return port(idx).input != 0; }

void SimModel::set_word(size_t idx, size_t w, uint32_t value) {
    const ivm_port& p = port(idx);
    if (!p.input) throw std::runtime_error(std::string("port ") + p.name + " is an output");
    const size_t words = (p.bits + 31) / 32;
    if (p.bits <= 64 || w >= words)
        throw std::runtime_error(std::string("port ") + p.name + " has no word " +
                                 std::to_string(w));
    const uint32_t top = p.bits % 32;
    if (w + 1 == words && top != 0) value &= (1u << top) - 1;
    static_cast<uint32_t*>(p.ptr)[w] = value;
}

uint32_t SimModel::get_word(size_t idx, size_t w) const {
    const ivm_port& p = port(idx);
    const size_t words = (p.bits + 31) / 32;
    if (p.bits <= 64 || w >= words)
        throw std::runtime_error(std::string("port ") + p.name + " has no word " +
                                 std::to_string(w));
    return static_cast<const uint32_t*>(p.ptr)[w];
}

size_t SimModel::port_addr(size_t idx) const { return reinterpret_cast<size_t>(port(idx).ptr); }

void SimModel::eval() {
    if (api->eval(inst) != 0) raise();
}

void SimModel::tick(size_t clk_idx, uint32_t n) {
    if (api->tick(inst, clk_idx, n) != 0) raise();
}

void SimModel::edge(size_t clk_idx, bool level) {
    if (api->edge(inst, clk_idx, level ? 1 : 0) != 0) raise();
}

uint64_t SimModel::cycles() const { return api->cycles(inst); }

void SimModel::open_trace(rust::Str path) {
    if (api->open_trace(inst, std::string(path).c_str()) != 0) raise();
}

void SimModel::close_trace() { api->close_trace(inst); }

void SimModel::write_coverage(rust::Str path) {
    if (api->write_coverage(inst, std::string(path).c_str()) != 0) raise();
}

void dump_profile(rust::Str lib) {
    const std::string path(lib);
    // the library is already open (RTLD_NOLOAD opens nothing new); the
    // close balances this open's reference only
    void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NOLOAD);
    if (!h) throw std::runtime_error(path + " is not loaded");
    auto fn = reinterpret_cast<void (*)()>(dlsym(h, "ivisnav_profile_dump"));
    if (!fn) {
        dlclose(h);
        throw std::runtime_error(path + " was not built for profile generation");
    }
    fn();
    dlclose(h);
}

std::unique_ptr<SimModel> new_model(rust::Str lib, rust::Str name, int32_t rand_reset,
                                    uint32_t seed) {
    const ivm_api* api = open_api(std::string(lib));
    char err[512] = {0};
    ivm* inst = api->create(rand_reset, seed, err, sizeof err);
    if (!inst) throw std::runtime_error(std::string(err));
    return std::make_unique<SimModel>(api, inst, std::string(name));
}

}  // namespace ivisnav
