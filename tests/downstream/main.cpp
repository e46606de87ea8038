// A downstream program: two bonded particles through the installed package.
#include <bdem/bdem.hpp>
#include <cstdio>

int main() {
  bdem::ParticleStore<double> particles;
  particles.add({0.0, 0.0, 0.0}, 1e-3, 2400.0, 0);
  particles.add({2e-3, 0.0, 0.0}, 1e-3, 2400.0, 0);
  std::printf("downstream: %zu particles\n", particles.size());
  return particles.size() == 2 ? 0 : 1;
}
