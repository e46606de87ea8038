// Monotonic compression of a concrete cylinder: the calibration test
// (MODEL.md 6). See --help and examples/configs/.
#include "compression_driver.hpp"

int main(int argc, char** argv) { return driver::main_guarded(argc, argv, false); }
