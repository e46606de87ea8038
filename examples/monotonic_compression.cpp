// Monotonic compression of a concrete cylinder: the calibration test
// (MODEL.md 6), loaded past the peak. See --help and examples/configs/.
// The same program as cyclic_compression.cpp (read it there, section by
// section), with the monotonic protocol and monotonic_default.json as its
// defaults.
#define BDEM_MONOTONIC 1
#include "cyclic_compression.cpp"
