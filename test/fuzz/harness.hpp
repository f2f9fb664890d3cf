// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Fuzz harnesses: each runs one input through an entry point and checks its contract.
#ifndef FISHEYETRI_TEST_FUZZ_HARNESS_HPP
#define FISHEYETRI_TEST_FUZZ_HARNESS_HPP

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

namespace fisheyetri_fuzz {

/** A broken contract (a crash-free wrong outcome): a libFuzzer finding, a failed replay test. */
struct Violation : std::logic_error {
    using std::logic_error::logic_error;
};

using Harness = void (*)(const uint8_t* data, size_t size);

#define FISHEYETRI_FUZZ_TARGET(name, function) void function(const uint8_t* data, size_t size);
#include "targets.def"
#undef FISHEYETRI_FUZZ_TARGET

struct Target {
    const char* name;
    Harness run;
};

/** Every line of targets.def, in order. */
extern const Target kTargets[];
extern const size_t kNumTargets;

/** Reads little-endian values from the input; zeros once it is exhausted (never fails). */
class Bytes {
public:
    Bytes(const uint8_t* data, size_t size) : p_(data), end_(data + size) {}
    uint8_t byte() { return p_ < end_ ? *p_++ : 0; }
    double real() {
        uint64_t bits = 0;
        for (int i = 0; i < 8; ++i) bits |= static_cast<uint64_t>(byte()) << (8 * i);
        double v;
        std::memcpy(&v, &bits, sizeof v);
        return v;
    }
    size_t left() const { return static_cast<size_t>(end_ - p_); }

private:
    const uint8_t* p_;
    const uint8_t* end_;
};

/** Appends v to out in the format Bytes::real() reads (for corpus generators). */
inline void putReal(std::string* out, double v) {
    uint64_t bits;
    std::memcpy(&bits, &v, sizeof v);
    for (int i = 0; i < 8; ++i) out->push_back(static_cast<char>((bits >> (8 * i)) & 0xff));
}

}  // namespace fisheyetri_fuzz

#endif
