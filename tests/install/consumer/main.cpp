// Uses the installed agp package: a random number stream and a model built in code.
#include <agp/core/random.hpp>
#include <agp/core/version.hpp>
#include <agp/model/model.hpp>
#include <iostream>

int main() {
  agp::Rng rng(7);
  agp::Model::Builder b("two_links");
  const int root = b.add_root("base");
  agp::Joint j;
  j.name = "j1";
  j.type = agp::JointType::kRevolute;
  j.lower = -1.0;
  j.upper = 1.0;
  b.add_link("tip", root, j);
  const agp::Model m = std::move(b).finalize();
  if (m.nq() != 1 || rng.uniform01() >= 1.0) return 1;
  std::cout << "agp " << agp::kVersion << " ok\n";
  return 0;
}
