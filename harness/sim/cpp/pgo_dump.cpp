// pgo_dump.cpp: compiled only into a model built for profile generation
// (harness/sim/src/cache.rs, ensure_pgo). It exports the one call the
// harness needs after a training run: write the profile counters of this
// shared object to its .gcda files now, then zero them, so that the
// process's exit (which dumps again) adds nothing to them.
extern "C" {
void __gcov_dump(void);
void __gcov_reset(void);
__attribute__((visibility("default"))) void ivisnav_profile_dump(void) {
    __gcov_dump();
    __gcov_reset();
}
}
