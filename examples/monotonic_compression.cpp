// Monotonic compression of a concrete cylinder: the calibration test
// (MODEL.md 6). See --help and examples/configs/.
// A stopped or killed run continues with --resume DIR (docs/RELIABILITY.md).
#include "compression_driver.hpp"

int main(int argc, char** argv) { return driver::main_guarded(argc, argv, false); }
