// Replays every file of tests/fuzz/corpus/<target>/ and tests/fuzz/regressions/<target>/ through the fuzz
// targets built without libFuzzer (fuzz_entry.h): the crashes libFuzzer found stay CTest cases in the normal
// build (CTest entry fuzz_regressions). A finding aborts, which fails the test; the file is printed first.
//   fuzz_replay ROOT      (ROOT = tests/fuzz)
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <vector>

#include "fuzz_entry.h"

namespace fs = std::filesystem;

int main(int argc, char **argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_replay TESTS_FUZZ_DIR\n";
    return 2;
  }
  const fs::path root = argv[1];
  int total = 0;
  for (const auto &[name, entry] : dspile_fuzz::targets()) {
    std::vector<fs::path> files;
    for (const char *kind : {"corpus", "regressions"})
      if (fs::is_directory(root / kind / name))
        for (const auto &e : fs::directory_iterator(root / kind / name))
          if (e.is_regular_file() && e.path().filename() != "README") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (files.empty()) {
      std::cerr << "fuzz_replay: no corpus for target " << name << "\n";
      return 1;
    }
    for (const auto &f : files) {
      std::ifstream in(f, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      std::cerr << "fuzz_replay: " << name << " " << f.lexically_relative(root).string() << "\n";
      entry(reinterpret_cast<const std::uint8_t *>(bytes.data()), bytes.size());
      ++total;
    }
    std::cout << name << ": " << files.size() << " file(s) passed\n";
  }
  std::cout << "fuzz_replay: " << total << " file(s), " << dspile_fuzz::targets().size() << " targets\n";
  return 0;
}
