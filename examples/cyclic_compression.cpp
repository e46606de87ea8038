// Cyclic compression of a concrete cylinder (the main job): loaded to
// increasing envelope strains, unloaded to sigma_min, reloaded, well past
// the peak (MODEL.md 4). See --help and examples/configs/.
// A stopped or killed run continues with --resume DIR (docs/RELIABILITY.md).
#include "compression_driver.hpp"

int main(int argc, char** argv) { return driver::main_guarded(argc, argv, true); }
