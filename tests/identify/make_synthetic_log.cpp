// Writes a log CSV of the simulated FR3 (MuJoCo, FR3 friction, noise) for benchmarks:
//   make_synthetic_log OUT.csv SECONDS [SEED]
// 1,000,000 rows: make_synthetic_log big.csv 1000 (about 200 MB).
#include <cstdlib>
#include <iostream>

#include "synthetic_log.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: make_synthetic_log OUT.csv SECONDS [SEED]\n";
    return 2;
  }
  crisp::test::SyntheticLogOptions options;
  options.duration = std::atof(argv[2]);
  if (argc > 3) options.seed = static_cast<unsigned>(std::atoi(argv[3]));
  const crisp::test::SyntheticLog log = crisp::test::simulateLog(options);
  crisp::test::writeLogCsv(argv[1], log.log);
  std::cout << argv[1] << ": " << log.log.samples() << " samples (plus repeated rows)\n";
  return 0;
}
