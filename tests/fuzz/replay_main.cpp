// The driver of a fuzz target outside libFuzzer (the ordinary gcc build):
// runs LLVMFuzzerTestOneInput once on each file given, or on each file of
// each folder given, and prints how many it ran. A crash or abort fails
// the CTest that runs it over the target's seed corpus and its found
// inputs (tests/fuzz/corpus/TARGET), so every input a campaign found is a
// regression test of the unit suite.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

bool run_file(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) {
    std::fprintf(stderr, "replay: cannot read %s\n", p.c_str());
    return false;
  }
  const std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s FILE|FOLDER...  (runs the fuzz target on each input)\n", argv[0]);
    return 2;
  }
  int ran = 0;
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path arg(argv[i]);
    std::error_code ec;
    if (std::filesystem::is_directory(arg, ec)) {
      for (const auto& e : std::filesystem::directory_iterator(arg))
        if (e.is_regular_file()) ran += run_file(e.path()) ? 1 : 0;
    } else if (run_file(arg)) {
      ++ran;
    } else {
      return 2;
    }
  }
  std::printf("replay: %d inputs ran without a crash\n", ran);
  return ran > 0 ? 0 : 1;
}
