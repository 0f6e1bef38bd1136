// Loads a spec with an installed lfgen and prints the LF target's arena width.
#include <iostream>

#include <lfgen/lf_gen.h>
#include <oomdp/spec.h>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const auto spec = lfgen::oomdp::load_spec(argv[1]);
  const auto result = lfgen::lf_gen(spec);
  std::cout << "arena.width=" << result.lf_target.value("arena", "width") << "\n";
  return 0;
}
